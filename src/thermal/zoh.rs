//! The exact zero-order-hold transition of one constant-load segment of the two-node network,
//! in closed form.
//!
//! *Method.* On a segment ẋ = A·x + b with A a real 2×2 matrix. The network's A has positive
//! off-diagonal entries (G_wh/C_w and G_wh/C_h, see the module doc of [`super`]), so it is
//! similar to a symmetric matrix and has two real, distinct eigenvalues λ₁ > λ₂. With the
//! spectral projector P = (A − λ₂·I)/(λ₁ − λ₂) (and I − P for λ₂), Sylvester's formula gives
//!
//! ```text
//! Φ(h) = e^{A·h}              = I + (e^{λ₁h} − 1)·P + (e^{λ₂h} − 1)·(I − P)
//! Γ(h) = ∫₀ʰ e^{A·τ} dτ · b   = φ(λ₁, h)·P·b + φ(λ₂, h)·(I − P)·b,  φ(λ, h) = (e^{λh} − 1)/λ
//! ```
//!
//! with `exp_m1` for every e^{x} − 1, so a short step keeps the digits of Φ − I and Γ. This is
//! two `exp_m1` per step instead of a 3×3 Padé exponential with scaling and squaring.
//!
//! *Accuracy.* The projectors have norm of order ‖A‖/(λ₁ − λ₂); when the eigenvalues are not
//! separated by [`MIN_SEPARATION`] of ‖A‖ (never for a physical network, but A is data) the
//! transition falls back to nalgebra's Padé exponential of the augmented matrix. Both are
//! compared in the tests.

use nalgebra::{Matrix2, Matrix3, Vector2};

/// Smallest eigenvalue separation, relative to the Frobenius norm of A, for the closed form.
const MIN_SEPARATION: f64 = 1e-4;

/// A segment's system ẋ = A·x + b, prepared for transitions over any length.
#[derive(Debug, Clone, Copy)]
pub(super) struct Segment {
    pub(super) a: Matrix2<f64>,
    pub(super) b: Vector2<f64>,
    /// λ₁ > λ₂ and the projector P onto λ₁'s eigenvector, with P·b; `None`: Padé fallback.
    spectral: Option<Spectral>,
}

#[derive(Debug, Clone, Copy)]
struct Spectral {
    lambda: [f64; 2],
    p: Matrix2<f64>,
    pb: Vector2<f64>,
}

impl Segment {
    /// The system with matrix `a` and input `b`.
    pub(super) fn new(a: Matrix2<f64>, b: Vector2<f64>) -> Segment {
        Segment {
            a,
            b,
            spectral: spectral(&a, &b),
        }
    }

    /// (Φ, Γ) over `h` ≥ 0: x(h) = Φ·x(0) + Γ.
    pub(super) fn transition(&self, h: f64) -> (Matrix2<f64>, Vector2<f64>) {
        match &self.spectral {
            Some(s) => {
                let [l1, l2] = s.lambda;
                let (m1, m2) = ((l1 * h).exp_m1(), (l2 * h).exp_m1());
                let q = Matrix2::identity() - s.p;
                let phi = Matrix2::identity() + s.p * m1 + q * m2;
                let gam = s.pb * phi_1(l1, h, m1) + (self.b - s.pb) * phi_1(l2, h, m2);
                (phi, gam)
            }
            None => pade(&self.a, &self.b, h),
        }
    }

    /// The state after `h` from `x0`.
    pub(super) fn state(&self, x0: &Vector2<f64>, h: f64) -> Vector2<f64> {
        let (phi, gam) = self.transition(h);
        phi * x0 + gam
    }

    /// ẋ at `x`.
    pub(super) fn slope(&self, x: &Vector2<f64>) -> Vector2<f64> {
        self.a * x + self.b
    }
}

/// The eigenvalues and the projector of `a`, if they are real and separated.
fn spectral(a: &Matrix2<f64>, b: &Vector2<f64>) -> Option<Spectral> {
    let half_tr = 0.5 * (a[(0, 0)] + a[(1, 1)]);
    let half_diff = 0.5 * (a[(0, 0)] - a[(1, 1)]);
    let disc = half_diff * half_diff + a[(0, 1)] * a[(1, 0)];
    let gap = 2.0 * disc.max(0.0).sqrt();
    if gap.is_nan() || gap <= MIN_SEPARATION * a.norm() {
        return None;
    }
    let l1 = half_tr + 0.5 * gap;
    let l2 = half_tr - 0.5 * gap;
    let p = (a - Matrix2::identity() * l2) / gap;
    Some(Spectral {
        lambda: [l1, l2],
        p,
        pb: p * b,
    })
}

/// φ(λ, h) = (e^{λh} − 1)/λ = ∫₀ʰ e^{λτ} dτ, given `m` = e^{λh} − 1 (h itself for λh = 0).
fn phi_1(lambda: f64, h: f64, m: f64) -> f64 {
    let x = lambda * h;
    if x == 0.0 { h } else { m / lambda }
}

/// (Φ, Γ) from the exponential of the augmented matrix [[A, b], [0, 0]]·h (Padé).
pub(super) fn pade(a: &Matrix2<f64>, b: &Vector2<f64>, h: f64) -> (Matrix2<f64>, Vector2<f64>) {
    let m = Matrix3::new(
        a[(0, 0)] * h,
        a[(0, 1)] * h,
        b[0] * h,
        a[(1, 0)] * h,
        a[(1, 1)] * h,
        b[1] * h,
        0.0,
        0.0,
        0.0,
    );
    let e = m.exp();
    (
        Matrix2::new(e[(0, 0)], e[(0, 1)], e[(1, 0)], e[(1, 1)]),
        Vector2::new(e[(0, 2)], e[(1, 2)]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A thermal network's A and b: capacities, conductances, a copper term that may exceed
    /// the conductance (runaway), and losses.
    fn network(cw: f64, ch: f64, gwh: f64, ghs: f64, cu1: f64, p: [f64; 2]) -> Segment {
        let a = Matrix2::new((-gwh + cu1) / cw, gwh / cw, gwh / ch, -(gwh + ghs) / ch);
        Segment::new(a, Vector2::new(p[0] / cw, p[1] / ch))
    }

    fn close(x: &Matrix2<f64>, y: &Matrix2<f64>, tol: f64) -> bool {
        (x - y).norm() <= tol * (1.0 + y.norm())
    }

    proptest! {
        /// The closed form equals the Padé exponential of the augmented matrix to 1e-12
        /// relative to the norms (more for long steps, below), from steps of a millisecond to
        /// days, runaway included.
        #[test]
        fn the_closed_form_equals_the_pade_exponential(
            cw in 100.0..1e5_f64, ch in 1e3..1e6_f64, gwh in 0.5..500.0_f64,
            ghs in 0.5..2000.0_f64, cu in 0.0..1.5_f64, pw in 0.0..5e4_f64, ph in 0.0..5e4_f64,
            log_h in -3.0..5.5_f64,
        ) {
            let s = network(cw, ch, gwh, ghs, cu * gwh, [pw, ph]);
            prop_assert!(s.spectral.is_some());
            let h = 10f64.powf(log_h);
            let (phi, gam) = s.transition(h);
            let (phi_p, gam_p) = pade(&s.a, &s.b, h);
            // A runaway over days overflows: not a temperature anyone reads.
            prop_assume!(phi_p.norm() < 1e100);
            // Scaling and squaring loses about one ulp per doubling: allow for ‖A‖·h.
            let tol = 1e-13 * (10.0 + s.a.norm() * h);
            prop_assert!(close(&phi, &phi_p, tol), "{phi} vs {phi_p}");
            prop_assert!((gam - gam_p).norm() <= tol * (h * s.b.norm() + gam_p.norm()));
        }
    }

    #[test]
    fn a_step_of_zero_is_the_identity_and_steps_compose() {
        let s = network(2000.0, 1e4, 20.0, 40.0, 0.3, [800.0, 300.0]);
        let (p0, g0) = s.transition(0.0);
        assert!(p0 == Matrix2::identity() && g0 == Vector2::zeros());
        let (p1, g1) = s.transition(37.0);
        let (p2, g2) = s.transition(74.0);
        assert!(close(&p2, &(p1 * p1), 1e-14));
        assert!((g2 - (p1 * g1 + g1)).norm() < 1e-13 * g2.norm());
    }

    #[test]
    fn a_short_step_keeps_its_digits() {
        // Over 1 µs, Γ ≈ h·b and Φ − I ≈ h·A: the closed form keeps them to 1e-9 relative
        // (the second-order terms are h²/2·A·b, ~1e-9 of the first here).
        let s = network(2000.0, 1e4, 20.0, 40.0, 0.0, [800.0, 300.0]);
        let h = 1e-6;
        let (phi, gam) = s.transition(h);
        assert!(((phi - Matrix2::identity()) / h - s.a).norm() <= 1e-8 * s.a.norm());
        assert!((gam / h - s.b).norm() <= 1e-8 * s.b.norm());
    }

    #[test]
    fn equal_eigenvalues_fall_back_to_pade() {
        // A = −I (no coupling): one double eigenvalue, no spectral split.
        let s = Segment::new(-Matrix2::identity(), Vector2::new(1.0, 2.0));
        assert!(s.spectral.is_none());
        let (phi, gam) = s.transition(2.0);
        let e = (-2.0_f64).exp();
        assert!((phi[(0, 0)] - e).abs() < 1e-15 && (gam[1] - 2.0 * (1.0 - e)).abs() < 1e-14);
    }
}
