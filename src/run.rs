//! The study runner: a validated study and its catalog in, every result of the run out.
//! No I/O here; `output` writes the files and the binary prints.

use serde::Serialize;

use crate::catalog::{Catalog, Role};
use crate::reference::{
    self, FanReference, HydraulicReference, SizingError, TractionReference, motor_for,
};
use crate::screen::{self, Screening};
use crate::study::Study;

/// Everything one run computes.
#[derive(Debug, Clone, Serialize)]
pub struct RunResult {
    /// Section 2 for the reference traction motor, if the study names one.
    pub traction: Option<TractionReference>,
    /// Section 3 for the study's fan.
    pub fan: FanReference,
    /// Section 4 for the study's consumers.
    pub hydraulic: HydraulicReference,
    /// Every candidate motor of every drive, checked.
    pub screening: Screening,
}

/// Runs the reference calculation and the screening of `study` against `catalog`.
pub fn run(study: &Study, catalog: &Catalog) -> Result<RunResult, SizingError> {
    let traction = match &study.traction.reference_motor {
        Some(id) => {
            let m = motor_for(catalog, "traction.reference_motor", id, Role::Traction)?;
            Some(reference::traction_reference(study, m)?)
        }
        None => None,
    };
    Ok(RunResult {
        traction,
        fan: reference::fan_reference(&study.fan)?,
        hydraulic: reference::hydraulic_reference(study)?,
        screening: screen::screen(study, catalog)?,
    })
}
