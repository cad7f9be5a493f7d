//! Optimisation adapters. Nothing outside this module names argmin or clarabel types.
//!
//! - [`scalar`]: one-dimensional root finding and bounded minimisation (argmin's Brent solvers).
//! - [`qp`]: convex quadratic (and exponential-cone) programs and non-negative least squares
//!   (clarabel).
//! - [`gp`]: geometric programs in log space, as exponential-cone programs (clarabel).
//! - [`pareto`]: two-objective Pareto fronts and the front of sums.

pub mod gp;
pub mod pareto;
pub mod qp;
pub mod scalar;
pub mod sets;

/// Failures of the optimisation layer: bad brackets, non-convergence, or an error raised by the
/// function being solved.
#[derive(Debug, thiserror::Error)]
pub enum OptimError {
    /// The interval does not bracket a root: f(lo) and f(hi) have the same sign.
    #[error("no root in [{lo}, {hi}]: f(lo) = {f_lo}, f(hi) = {f_hi} have the same sign")]
    NotBracketed {
        /// Lower end of the interval.
        lo: f64,
        /// Upper end of the interval.
        hi: f64,
        /// f(lo).
        f_lo: f64,
        /// f(hi).
        f_hi: f64,
    },
    /// The interval is empty, reversed or not finite.
    #[error("invalid interval [{lo}, {hi}]")]
    BadInterval {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// The solver stopped without converging.
    #[error("{solver} did not converge in {iterations} iterations")]
    NotConverged {
        /// Solver name.
        solver: &'static str,
        /// Iterations used.
        iterations: u64,
    },
    /// Any other failure reported by the solver crate.
    #[error("{0}")]
    Solver(String),
}
