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
    /// of the outputs; order 3 for [`Rk4`], 1 for [`Euler`], cubic Hermite for
    /// [`DormandPrince45`]).
    pub x_mid: [f64; N],
    /// Local error estimate of `x_end` (zeros for methods without an embedded estimate).
    pub x_err: [f64; N],
}

/// A one-step method. Implementations: [`Rk4`] (default, fixed step), [`Euler`] (test
/// reference) and [`DormandPrince45`] (embedded error estimate for adaptive steps).
pub trait Integrator {
    /// Global order of accuracy.
    const ORDER: u32;
    /// Whether `x_err` is a real error estimate, so the driver may adapt the step.
    const ADAPTIVE: bool = false;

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
        StepResult {
            x_end,
            x_mid,
            x_err: [0.0; N],
        }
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
            x_err: [0.0; N],
        }
    }
}

/// Dormand–Prince 5(4) (Dormand & Prince 1980; Hairer, Nørsett & Wanner, *Solving ODEs I*,
/// table 5.2): fifth-order solution, embedded fourth-order error estimate, 7 evaluations
/// per step (the last is f at the step end, used for the cubic Hermite midpoint
/// x_m = (x₀ + x₁)/2 + h·(f₀ − f₁)/8).
///
/// Used with an error tolerance ([`crate::sim::Tolerance`]) to take long steps where the
/// loop is at rest (e.g. between damper switches); with a fixed step it is simply a
/// fifth-order method.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DormandPrince45;

impl Integrator for DormandPrince45 {
    const ORDER: u32 = 5;
    const ADAPTIVE: bool = true;

    #[inline]
    fn step<const N: usize, F>(&self, f: &mut F, t_s: f64, x: &[f64; N], h_s: f64) -> StepResult<N>
    where
        F: FnMut(f64, &[f64; N]) -> [f64; N],
    {
        let h = h_s;
        // y = x + h·Σ aᵢ·kᵢ, written out per stage so the loops unroll over N.
        macro_rules! stage {
            ($($a:expr, $k:expr);+) => {{
                let mut y = *x;
                for i in 0..N {
                    y[i] += h * (0.0 $(+ $a * $k[i])+);
                }
                y
            }};
        }
        let k1 = f(t_s, x);
        let k2 = f(t_s + h / 5.0, &stage!(1.0 / 5.0, k1));
        let k3 = f(t_s + 0.3 * h, &stage!(3.0 / 40.0, k1; 9.0 / 40.0, k2));
        let k4 = f(
            t_s + 0.8 * h,
            &stage!(44.0 / 45.0, k1; -56.0 / 15.0, k2; 32.0 / 9.0, k3),
        );
        let k5 = f(
            t_s + 8.0 / 9.0 * h,
            &stage!(19372.0 / 6561.0, k1; -25360.0 / 2187.0, k2; 64448.0 / 6561.0, k3;
                -212.0 / 729.0, k4),
        );
        let k6 = f(
            t_s + h,
            &stage!(9017.0 / 3168.0, k1; -355.0 / 33.0, k2; 46732.0 / 5247.0, k3;
                49.0 / 176.0, k4; -5103.0 / 18656.0, k5),
        );
        let x_end = stage!(35.0 / 384.0, k1; 500.0 / 1113.0, k3; 125.0 / 192.0, k4;
            -2187.0 / 6784.0, k5; 11.0 / 84.0, k6);
        let k7 = f(t_s + h, &x_end);
        // e = (b − b*)·k, b* = (5179/57600, 0, 7571/16695, 393/640, −92097/339200,
        // 187/2100, 1/40).
        let e = [
            35.0 / 384.0 - 5179.0 / 57600.0,
            500.0 / 1113.0 - 7571.0 / 16695.0,
            125.0 / 192.0 - 393.0 / 640.0,
            -2187.0 / 6784.0 + 92097.0 / 339200.0,
            11.0 / 84.0 - 187.0 / 2100.0,
            -1.0 / 40.0,
        ];
        let mut x_err = [0.0; N];
        let mut x_mid = [0.0; N];
        for i in 0..N {
            x_err[i] = h
                * (e[0] * k1[i]
                    + e[1] * k3[i]
                    + e[2] * k4[i]
                    + e[3] * k5[i]
                    + e[4] * k6[i]
                    + e[5] * k7[i]);
            x_mid[i] = 0.5 * (x[i] + x_end[i]) + h / 8.0 * (k1[i] - k7[i]);
        }
        StepResult {
            x_end,
            x_mid,
            x_err,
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
