//! The error type of the physics layer (traction, fan, hydraulic, duty cycles).

use crate::optim::OptimError;

/// Why a physics computation could not give a number. A design that merely fails a
/// requirement is not an error (that is a verdict); these are inputs outside the model's domain.
#[derive(Debug, thiserror::Error)]
pub enum PhysicsError {
    /// A parameter is outside the range the model accepts.
    #[error("{quantity} = {value} is out of range: expected {accepted}")]
    Invalid {
        /// Which parameter (with its unit).
        quantity: String,
        /// The bad value.
        value: f64,
        /// What is accepted.
        accepted: &'static str,
    },
    /// The requested operating point cannot be reached (e.g. the force cannot move the
    /// vehicle, or the motor torque cannot overcome the fan load at the target speed).
    #[error("{0}")]
    Unreachable(String),
    /// A numeric solver failed.
    #[error("numeric solver: {0}")]
    Optim(#[from] OptimError),
}

impl PhysicsError {
    /// Shorthand for [`PhysicsError::Invalid`].
    pub fn invalid(quantity: impl Into<String>, value: f64, accepted: &'static str) -> Self {
        PhysicsError::Invalid {
            quantity: quantity.into(),
            value,
            accepted,
        }
    }
}
