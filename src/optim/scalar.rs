//! One-dimensional root finding and minimisation, as a thin adapter over argmin's
//! `BrentRoot` and `BrentOpt`.
//!
//! Callers pass a plain closure; argmin's `CostFunction`, `Executor` and `State` types stay in
//! this file.

use argmin::core::{CostFunction, Error as ArgminError, Executor, State, TerminationReason};
use argmin::solver::brent::{BrentOpt, BrentRoot};

use super::OptimError;

/// Iteration cap for every scalar solve (argmin's default is `u64::MAX`).
const MAX_ITERS: u64 = 500;

struct Closure<'a> {
    f: &'a dyn Fn(f64) -> f64,
}

impl CostFunction for Closure<'_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, x: &f64) -> Result<f64, ArgminError> {
        Ok((self.f)(*x))
    }
}

fn check_interval(lo: f64, hi: f64) -> Result<(), OptimError> {
    if lo.is_finite() && hi.is_finite() && lo < hi {
        Ok(())
    } else {
        Err(OptimError::BadInterval { lo, hi })
    }
}

/// Root of `f` in `[lo, hi]` by Brent's method.
///
/// `f(lo)` and `f(hi)` must differ in sign (an exact zero at an end is returned as is).
/// `tol` is argmin's relative tolerance on the root; the result is within about
/// `tol·|x| + 2·ε·|x|` of the true root.
pub fn find_root(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, tol: f64) -> Result<f64, OptimError> {
    check_interval(lo, hi)?;
    let (f_lo, f_hi) = (f(lo), f(hi));
    if f_lo == 0.0 {
        return Ok(lo);
    }
    if f_hi == 0.0 {
        return Ok(hi);
    }
    if !(f_lo.is_finite() && f_hi.is_finite()) || f_lo.signum() == f_hi.signum() {
        return Err(OptimError::NotBracketed { lo, hi, f_lo, f_hi });
    }
    let result = Executor::new(Closure { f }, BrentRoot::new(lo, hi, tol))
        .configure(|s| s.max_iters(MAX_ITERS))
        .run()
        .map_err(|e| OptimError::Solver(e.to_string()))?;
    let state = result.state();
    match state.get_termination_reason() {
        Some(TerminationReason::SolverConverged) => {}
        _ => {
            return Err(OptimError::NotConverged {
                solver: "BrentRoot",
                iterations: state.get_iter(),
            });
        }
    }
    state
        .get_best_param()
        .copied()
        .ok_or(OptimError::Solver("BrentRoot returned no parameter".into()))
}

/// Minimiser of `f` on `[lo, hi]` by Brent's method (golden section with parabolic steps).
///
/// The interval must bracket the minimum; Brent's method does not check it. Accuracy is about
/// `3·(√ε·|x| + abs_tol)`.
pub fn minimize(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, abs_tol: f64) -> Result<f64, OptimError> {
    check_interval(lo, hi)?;
    let solver = BrentOpt::new(lo, hi).set_tolerance(f64::EPSILON.sqrt(), abs_tol);
    let result = Executor::new(Closure { f }, solver)
        .configure(|s| s.max_iters(MAX_ITERS))
        .run()
        .map_err(|e| OptimError::Solver(e.to_string()))?;
    let state = result.state();
    match state.get_termination_reason() {
        Some(TerminationReason::SolverConverged) => {}
        _ => {
            return Err(OptimError::NotConverged {
                solver: "BrentOpt",
                iterations: state.get_iter(),
            });
        }
    }
    state
        .get_best_param()
        .copied()
        .ok_or(OptimError::Solver("BrentOpt returned no parameter".into()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn root_of_cubic_matches_reference() {
        // x³ − 2x − 5 = 0 has its real root at 2.094551481542327 (Newton's classic example).
        let x = find_root(&|x| x * x * x - 2.0 * x - 5.0, 2.0, 3.0, 1e-14).unwrap();
        assert!((x - 2.094_551_481_542_327).abs() < 1e-12, "{x}");
    }

    #[test]
    fn unbracketed_root_is_an_error() {
        let e = find_root(&|x| x * x + 1.0, -1.0, 1.0, 1e-12).unwrap_err();
        assert!(matches!(e, OptimError::NotBracketed { .. }), "{e}");
    }

    #[test]
    fn reversed_interval_is_an_error() {
        let e = find_root(&|x| x, 1.0, -1.0, 1e-12).unwrap_err();
        assert!(matches!(e, OptimError::BadInterval { .. }), "{e}");
    }

    #[test]
    fn minimum_of_parabola() {
        let x = minimize(&|x| (x - 0.7) * (x - 0.7) + 1.0, 0.0, 2.0, 1e-10).unwrap();
        assert!((x - 0.7).abs() < 1e-7, "{x}");
    }
}
