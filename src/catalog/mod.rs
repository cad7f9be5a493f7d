//! The motor catalog: a CSV file, one row per motor variant, units in the header names.
//!
//! Reading is in two steps, so that no unvalidated value reaches the physics:
//! [`MotorRecord`] is one raw CSV row (plain serde data); `Motor::try_from(MotorRecord)`
//! checks every invariant and converts to SI. [`Catalog::load`] reads a whole file and reports
//! every bad row at once.

pub mod motor;
mod record;

pub use motor::{Cooling, Motor, Role};
pub use record::MotorRecord;

use std::path::Path;

/// A validated catalog.
#[derive(Debug, Clone)]
pub struct Catalog {
    motors: Vec<Motor>,
}

/// Errors of the catalog layer.
#[derive(Debug, thiserror::Error)]
pub enum CatalogError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// File path.
        path: String,
        /// Cause.
        source: std::io::Error,
    },
}

impl Catalog {
    /// Reads and validates the catalog at `path`.
    pub fn load(path: &Path) -> Result<Catalog, CatalogError> {
        let _ = path;
        unimplemented!("catalog loader")
    }

    /// All motors, in file order.
    pub fn motors(&self) -> &[Motor] {
        &self.motors
    }

    /// The motor with this id.
    pub fn get(&self, id: &str) -> Option<&Motor> {
        self.motors.iter().find(|m| m.id == id)
    }
}
