//! Eq. (7)–(8): run-up time of the fan at constant motor torque.

use crate::PhysicsError;
use crate::valid;

fn check_accel_inputs(
    inertia_kgm2: f64,
    motor_torque_nm: f64,
    k: f64,
    omega1_rad_s: f64,
    omega2_rad_s: f64,
) -> Result<(), PhysicsError> {
    valid::positive("inertia_kgm2", inertia_kgm2)?;
    valid::positive("motor_torque_nm", motor_torque_nm)?;
    valid::non_negative("k, N m s^2/rad^2", k)?;
    valid::non_negative("omega1_rad_s", omega1_rad_s)?;
    if !(omega2_rad_s.is_finite() && omega2_rad_s >= omega1_rad_s) {
        return Err(PhysicsError::invalid(
            "omega2_rad_s",
            omega2_rad_s,
            "a finite number >= omega1_rad_s",
        ));
    }
    let load_nm = k * omega2_rad_s * omega2_rad_s;
    if motor_torque_nm <= load_nm {
        return Err(PhysicsError::Unreachable(format!(
            "motor torque {motor_torque_nm} N m does not exceed the fan load {load_nm} N m at \
             {omega2_rad_s} rad/s: the speed is never reached"
        )));
    }
    Ok(())
}

/// Eq. (8) of the paper: the time to accelerate from ω₁ to ω₂ at constant motor torque M
/// against the fan load k·ω²,
/// `Δt = J·∫ dω/(M − kω²) = J·[artanh(ω·√(k/M))/√(M·k)]_{ω₁}^{ω₂}`.
///
/// *Model.* Eq. (7), J·dω/dt = M − k·ω², integrated for t(ω).
/// *Assumptions.* Torque held constant by the current limit; damper open (k = k₁); no other
/// friction; 0 ≤ ω₁ ≤ ω₂. k = 0 gives the inertia-only limit J·(ω₂ − ω₁)/M.
/// *Errors.* [`PhysicsError::Unreachable`] when M ≤ k·ω₂² (ω₂ is approached only
/// asymptotically or never); [`PhysicsError::Invalid`] for bad inputs.
/// *Units.* kg·m², N·m, N·m·s²/rad², rad/s in; s out.
pub fn accel_time_s(
    inertia_kgm2: f64,
    motor_torque_nm: f64,
    k: f64,
    omega1_rad_s: f64,
    omega2_rad_s: f64,
) -> Result<f64, PhysicsError> {
    check_accel_inputs(inertia_kgm2, motor_torque_nm, k, omega1_rad_s, omega2_rad_s)?;
    if k > 0.0 {
        let a = (k / motor_torque_nm).sqrt();
        let primitive = |w: f64| (a * w).atanh();
        Ok(
            inertia_kgm2 * (primitive(omega2_rad_s) - primitive(omega1_rad_s))
                / (motor_torque_nm * k).sqrt(),
        )
    } else {
        Ok(inertia_kgm2 * (omega2_rad_s - omega1_rad_s) / motor_torque_nm)
    }
}

/// Numeric twin of eq. (8): the same run-up time by adaptive Simpson quadrature of
/// J/(M − k·ω²) over [ω₁, ω₂], to a relative tolerance of about 1e-12.
///
/// Same model, assumptions, errors and units as [`accel_time_s`]; the closed form is not used.
/// Very close to the limit M → k·ω₂⁺ the integrand is steep and the quadrature slows down; the
/// recursion depth is capped, and a non-converged integral is a [`PhysicsError::Unreachable`].
pub fn accel_time_numeric_s(
    inertia_kgm2: f64,
    motor_torque_nm: f64,
    k: f64,
    omega1_rad_s: f64,
    omega2_rad_s: f64,
) -> Result<f64, PhysicsError> {
    check_accel_inputs(inertia_kgm2, motor_torque_nm, k, omega1_rad_s, omega2_rad_s)?;
    let integrand = |w: f64| inertia_kgm2 / (motor_torque_nm - k * w * w);
    adaptive_simpson(&integrand, omega1_rad_s, omega2_rad_s, 1e-12).ok_or_else(|| {
        PhysicsError::Unreachable(format!(
            "run-up quadrature from {omega1_rad_s} to {omega2_rad_s} rad/s did not converge \
             (motor torque {motor_torque_nm} N m is too close to the load)"
        ))
    })
}

const MAX_DEPTH: u32 = 60;

/// ∫ₐᵇ f by adaptive Simpson with Richardson extrapolation; `None` if the depth cap is hit or
/// the result is not finite.
fn adaptive_simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, rel_tol: f64) -> Option<f64> {
    if b <= a {
        return Some(0.0);
    }
    let (fa, fm, fb) = (f(a), f(0.5 * (a + b)), f(b));
    let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    let abs_tol = rel_tol * whole.abs().max(f64::MIN_POSITIVE);
    let r = simpson_step(f, a, b, fa, fm, fb, whole, abs_tol, MAX_DEPTH)?;
    r.is_finite().then_some(r)
}

#[allow(clippy::too_many_arguments)]
fn simpson_step(
    f: &dyn Fn(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fm: f64,
    fb: f64,
    whole: f64,
    abs_tol: f64,
    depth: u32,
) -> Option<f64> {
    let m = 0.5 * (a + b);
    let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
    let (flm, frm) = (f(lm), f(rm));
    let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
    let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    let delta = left + right - whole;
    if delta.abs() <= 15.0 * abs_tol {
        return Some(left + right + delta / 15.0);
    }
    if depth == 0 || !delta.is_finite() {
        return None;
    }
    Some(
        simpson_step(f, a, m, fa, flm, fm, left, 0.5 * abs_tol, depth - 1)?
            + simpson_step(f, m, b, fm, frm, fb, right, 0.5 * abs_tol, depth - 1)?,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simpson_integrates_known_functions() {
        let r = adaptive_simpson(&|x: f64| x.cos(), 0.0, 1.0, 1e-12).unwrap();
        assert!((r - 1f64.sin()).abs() < 1e-12, "{r}");
        let r = adaptive_simpson(&|x: f64| 1.0 / x, 1.0, 10.0, 1e-12).unwrap();
        assert!((r - 10f64.ln()).abs() < 1e-11, "{r}");
    }

    #[test]
    fn no_load_is_linear_run_up() {
        // k = 0: J·Δω/M = 2·100/50 = 4 s.
        let t = accel_time_s(2.0, 50.0, 0.0, 0.0, 100.0).unwrap();
        assert!((t - 4.0).abs() < 1e-12);
        let t = accel_time_numeric_s(2.0, 50.0, 0.0, 0.0, 100.0).unwrap();
        assert!((t - 4.0).abs() < 1e-10);
    }

    #[test]
    fn unreachable_and_invalid() {
        // k·ω₂² = 1e-4·1e6 = 100 N m ≥ 100 N m.
        assert!(matches!(
            accel_time_s(1.0, 100.0, 1e-4, 0.0, 1000.0),
            Err(PhysicsError::Unreachable(_))
        ));
        assert!(matches!(
            accel_time_numeric_s(1.0, 100.0, 1e-4, 0.0, 1000.0),
            Err(PhysicsError::Unreachable(_))
        ));
        assert!(accel_time_s(0.0, 10.0, 1e-4, 0.0, 10.0).is_err());
        assert!(accel_time_s(1.0, 10.0, 1e-4, 20.0, 10.0).is_err());
        assert!(accel_time_s(1.0, 10.0, -1e-4, 0.0, 10.0).is_err());
        assert!(accel_time_s(1.0, f64::NAN, 1e-4, 0.0, 10.0).is_err());
    }
}
