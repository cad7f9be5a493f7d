//! One-step integrators over a fixed-size state `[f64; N]` (no heap allocation).
//!
//! *Model.* dx/dt = f(t, x). One call advances from t to t + h; the caller (the driver
//! [`crate::sim::integrate`]) guarantees that f is smooth on the open step interval, i.e. no
//! switching instant lies strictly inside a step.

/// The state at the end and at the middle of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepResult<const N: usize> {
    /// State at t + h.
    pub x_end: [f64; N],
    /// State at t + h/2 from the method's continuous extension (used for Simpson quadrature
    /// of the outputs; order 3 for [`Rk4`], 1 for [`Euler`]).
    pub x_mid: [f64; N],
}

/// A one-step method. Implementations: [`Rk4`] (default) and [`Euler`] (test reference).
pub trait Integrator {
    /// Global order of accuracy.
    const ORDER: u32;

    /// Advance `x` from `t_s` by `h_s`. `f(t, x)` is the derivative; it is called with times
    /// in `[t_s, t_s + h_s]` only.
    fn step<const N: usize, F>(&self, f: &mut F, t_s: f64, x: &[f64; N], h_s: f64) -> StepResult<N>
    where
        F: FnMut(f64, &[f64; N]) -> [f64; N];
}

#[inline(always)]
fn axpy<const N: usize>(x: &[f64; N], a: f64, k: &[f64; N]) -> [f64; N] {
    let mut y = *x;
    for i in 0..N {
        y[i] += a * k[i];
    }
    y
}

/// Classical fourth-order Runge–Kutta (4 derivative evaluations per step).
///
/// The midpoint state uses the classical continuous extension
/// x(t + h/2) ≈ x + h·(5k₁ + 4k₂ + 4k₃ − k₄)/24 (third order, no extra evaluation).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Rk4;

impl Integrator for Rk4 {
    const ORDER: u32 = 4;

    #[inline]
    fn step<const N: usize, F>(&self, f: &mut F, t_s: f64, x: &[f64; N], h_s: f64) -> StepResult<N>
    where
        F: FnMut(f64, &[f64; N]) -> [f64; N],
    {
        let h = h_s;
        let k1 = f(t_s, x);
        let k2 = f(t_s + 0.5 * h, &axpy(x, 0.5 * h, &k1));
        let k3 = f(t_s + 0.5 * h, &axpy(x, 0.5 * h, &k2));
        let k4 = f(t_s + h, &axpy(x, h, &k3));
        let mut x_end = *x;
        let mut x_mid = *x;
        for i in 0..N {
            x_end[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            x_mid[i] += h / 24.0 * (5.0 * k1[i] + 4.0 * k2[i] + 4.0 * k3[i] - k4[i]);
        }
        StepResult { x_end, x_mid }
    }
}

/// Explicit (forward) Euler, first order. Only a reference for convergence tests.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Euler;

impl Integrator for Euler {
    const ORDER: u32 = 1;

    #[inline]
    fn step<const N: usize, F>(&self, f: &mut F, t_s: f64, x: &[f64; N], h_s: f64) -> StepResult<N>
    where
        F: FnMut(f64, &[f64; N]) -> [f64; N],
    {
        let k1 = f(t_s, x);
        StepResult {
            x_end: axpy(x, h_s, &k1),
            x_mid: axpy(x, 0.5 * h_s, &k1),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_is_exact_on_a_cubic_in_time() {
        // dx/dt = 3t² + 2t + 1, x(0) = 0 → x(t) = t³ + t² + t (RK4 is exact up to cubics).
        let mut f = |t: f64, _x: &[f64; 1]| [3.0 * t * t + 2.0 * t + 1.0];
        let r = Rk4.step(&mut f, 0.5, &[0.875], 0.25);
        let exact = |t: f64| t * t * t + t * t + t;
        assert!((r.x_end[0] - exact(0.75)).abs() < 1e-14);
        // The continuous extension is third order: exact for quadratics in t.
        let mut g = |t: f64, _x: &[f64; 1]| [2.0 * t];
        let r = Rk4.step(&mut g, 1.0, &[1.0], 0.5);
        assert!((r.x_mid[0] - 1.25f64.powi(2)).abs() < 1e-14);
    }

    #[test]
    fn euler_step() {
        let mut f = |_t: f64, x: &[f64; 2]| [x[1], -x[0]];
        let r = Euler.step(&mut f, 0.0, &[1.0, 0.0], 0.1);
        assert!((r.x_end[0] - 1.0).abs() < 1e-15 && (r.x_end[1] + 0.1).abs() < 1e-15);
    }
}
