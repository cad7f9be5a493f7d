//! The errors of `motorsizer simulate` ([`motorsizer::job::simulate::run`], which
//! `simulate_into` calls with the arguments spelled as Python keywords) as Python exceptions.
//! The computation is the library's, so the files are the command line's, byte for byte (the
//! pytest suite checks them).

use motorsizer::job::simulate::SimulateJobError;
use pyo3::prelude::*;

/// The Python exception of `e`: an `InputError` for bad input, else a `MotorsizerError`.
pub fn py_err(py: Python<'_>, e: SimulateJobError) -> PyErr {
    if e.is_bad_input() {
        crate::input_error1(py, e)
    } else {
        crate::other_error(e)
    }
}
