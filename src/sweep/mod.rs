//! Parametric sweeps over motor × gear ratio × fan set-point × duty: the design space, the
//! parallel runner that streams results in design order, and the drive-set optimisation.

pub mod evaluate;
pub mod mission;
pub mod runner;
pub mod space;

pub use runner::{Progress, run_blocks};
pub use space::{DesignSpace, DesignSpec, Drive};
