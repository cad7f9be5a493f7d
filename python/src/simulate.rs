//! `motorsizer simulate` without the command line: [`motorsizer::job::simulate::run`] with the
//! arguments spelled as Python keywords in messages, its errors as Python exceptions. The
//! computation is the library's, so the files are the command line's, byte for byte (the
//! pytest suite checks them).

use std::path::PathBuf;

use motorsizer::catalog::Catalog;
use motorsizer::job::simulate::{ArgStyle, SimulateJobError, SimulateRequest};
use motorsizer::study::Study;
use pyo3::prelude::*;

/// The arguments of `motorsizer simulate`, the study's name in messages (`origin`) first.
pub struct Args {
    pub origin: String,
    pub drive: String,
    pub motor: Option<String>,
    pub ratio: Option<f64>,
    pub speed_rpm: Option<f64>,
    pub seed: Option<u64>,
    pub cycle: Option<PathBuf>,
    pub step_s: Option<f64>,
    pub out: PathBuf,
}

/// `motorsizer simulate` of `study` (validated, with its catalog) into `args.out`.
pub fn run(args: Args, study: &Study, catalog: &Catalog) -> Result<(), SimulateJobError> {
    let req = SimulateRequest {
        drive: args.drive,
        motor: args.motor,
        ratio: args.ratio,
        speed_rpm: args.speed_rpm,
        seed: args.seed,
        cycle: args.cycle,
        step_s: args.step_s,
        study_origin: args.origin,
        style: ArgStyle::Keywords,
    };
    motorsizer::job::simulate::run(study, catalog, &req, &args.out).map(|_| ())
}

/// The Python exception of `e`: an `InputError` for bad input, else a `MotorsizerError`.
pub fn py_err(py: Python<'_>, e: SimulateJobError) -> PyErr {
    if e.is_bad_input() {
        crate::input_error1(py, e)
    } else {
        crate::other_error(e)
    }
}
