//! Eq. (3): gradeability, the steepest road a given traction force holds at constant speed —
//! the paper's closed form corrected, a numeric cross-check and conveniences.
//!
//! *Derivation.* At constant speed eq. (1) reduces to
//! `F := F_t − F_ad = m·g·(c_rr·cos α + sin α)`. With `t = tan(α/2)`,
//! `cos α = (1 − t²)/(1 + t²)` and `sin α = 2t/(1 + t²)`, so
//! `(F + m·g·c_rr)·t² − 2·m·g·t + (F − m·g·c_rr) = 0`, whose roots are
//! `t = (m·g ∓ √(m²g²(1 + c_rr²) − F²)) / (F + m·g·c_rr)`.
//! The minus root is the physical one: it gives α = 0 for `F = m·g·c_rr` (the plus root
//! gives α = 2·atan(1/c_rr), a road steeper than vertical ground contact allows). Written
//! without the removable singularity at `F = −m·g·c_rr` (multiply by the conjugate):
//! `t = (F − m·g·c_rr) / (m·g + √(m²g²(1 + c_rr²) − F²))`, `α = 2·atan t`.
//!
//! Under the root, `F² = (F_t − F_ad)² = F_t·(F_t − 2F_ad) + F_ad²`; the paper prints
//! `−F_t·(F_t + 2F_ad) − F_ad²`, i.e. `(F_t + F_ad)²` — a sign error that overstates the
//! gradeability (see `paper_eq3_as_printed_rad` and its tests).

use crate::valid;
use std::f64::consts::FRAC_PI_2;

use super::force::traction_force_n;
use super::road_load::aero_unchecked;
use super::validate;
use super::{Gearbox, Vehicle};
use crate::PhysicsError;
use crate::envelope::Envelope;
use crate::optim::scalar::find_root;

/// Net force `F_t − F_ad`, checked against the range where the steady balance has a root,
/// α ∈ [−π/2, π/2 − atan c_rr]: `−m·g ≤ F ≤ m·g·√(1 + c_rr²)`.
fn net_force_n(
    vehicle: &Vehicle,
    traction_force_n: f64,
    speed_m_s: f64,
) -> Result<f64, PhysicsError> {
    validate::vehicle(vehicle)?;
    valid::finite("traction_force_n", traction_force_n)?;
    valid::non_negative("speed_m_s", speed_m_s)?;
    let net_n = traction_force_n - aero_unchecked(vehicle, speed_m_s);
    let w = vehicle.weight_n();
    let max_n = w * vehicle.c_rr.hypot(1.0);
    if net_n > max_n {
        return Err(PhysicsError::Unreachable(format!(
            "traction force {traction_force_n} N less drag exceeds m·g·sqrt(1 + c_rr²) = \
             {max_n} N, the most any grade asks for: no steady climbing solution (tyre \
             adhesion, not modelled, limits first)"
        )));
    }
    if net_n < -w {
        return Err(PhysicsError::Unreachable(format!(
            "braking force {} N exceeds the weight m·g = {w} N: the vehicle decelerates even \
             on a vertical descent",
            -net_n
        )));
    }
    Ok(net_n)
}

/// Eq. (3) of the paper, corrected: gradeability α (road angle, rad) for a traction force at
/// constant forward speed.
///
/// *Model.* The root of `F_t − F_ad(v) = m·g·(c_rr·cos α + sin α)` by the half-angle
/// substitution (module docs): `α = 2·atan[(F − m·g·c_rr)/(m·g + √(m²g²(1+c_rr²) − F²))]`,
/// `F = F_t − F_ad`. A force below rolling resistance plus drag gives a **negative**
/// gradeability: the steepest descent on which that force still holds the speed — legitimate,
/// not an error.
///
/// *Assumptions.* Steady speed (no acceleration); rolling resistance opposes forward motion
/// (at v = 0, the v → 0⁺ limit); no adhesion limit.
///
/// *Errors.* [`PhysicsError::Unreachable`] when `F > m·g·√(1+c_rr²)` (more than any grade
/// needs) or `F < −m·g`; [`PhysicsError::Invalid`] for bad inputs or v < 0.
///
/// *Units.* N and m/s in; rad out (grade in percent is `100·tan α`).
pub fn gradeability_closed_form_rad(
    vehicle: &Vehicle,
    traction_force_n: f64,
    speed_m_s: f64,
) -> Result<f64, PhysicsError> {
    let net_n = net_force_n(vehicle, traction_force_n, speed_m_s)?;
    let w = vehicle.weight_n();
    let c = vehicle.c_rr;
    // Clamp at 0: at F = m·g·√(1+c²) rounding can leave a tiny negative radicand.
    let root = (w * w * (1.0 + c * c) - net_n * net_n).max(0.0).sqrt();
    let t = (net_n - w * c) / (w + root);
    Ok(2.0 * t.atan())
}

/// Eq. (3) by a numeric root instead of the closed form: solves
/// `m·g·(c_rr·cos α + sin α) + F_ad(v) − F_t = 0` for α with Brent's method
/// ([`crate::optim::scalar::find_root`]).
///
/// *Model.* The left side increases strictly on `[−π/2, π/2 − atan c_rr]`, so the root there is
/// unique and bracketed whenever [`gradeability_closed_form_rad`] has a solution.
///
/// *Assumptions and errors.* As for [`gradeability_closed_form_rad`]; solver failures are
/// [`PhysicsError::Optim`]. Accuracy about 1e-14 rad (absolute tolerance 1e-14 plus 2ε·|α|).
///
/// *Units.* N and m/s in; rad out.
pub fn gradeability_numeric_rad(
    vehicle: &Vehicle,
    traction_force_n: f64,
    speed_m_s: f64,
) -> Result<f64, PhysicsError> {
    let net_n = net_force_n(vehicle, traction_force_n, speed_m_s)?;
    let w = vehicle.weight_n();
    let c = vehicle.c_rr;
    let balance = move |alpha: f64| w * (c * alpha.cos() + alpha.sin()) - net_n;
    Ok(find_root(
        &balance,
        -FRAC_PI_2,
        FRAC_PI_2 - c.atan(),
        1e-14,
    )?)
}

/// Eq. (2) then eq. (3): gradeability in percent (`100·tan α`) of a motor torque through a
/// gearbox at constant speed.
///
/// *Model.* `F_t` from [`traction_force_n`] (a negative torque regenerates), then
/// [`gradeability_closed_form_rad`].
///
/// *Assumptions.* The motor can deliver `motor_torque_nm` at the speed `v·i/r` (this function
/// does not check an envelope; see [`gradeability_envelope_rad`]).
///
/// *Units.* N·m and m/s in; percent out.
pub fn gradeability_pct(
    vehicle: &Vehicle,
    gearbox: &Gearbox,
    motor_torque_nm: f64,
    speed_m_s: f64,
) -> Result<f64, PhysicsError> {
    validate::vehicle(vehicle)?;
    let force_n = traction_force_n(motor_torque_nm, gearbox, vehicle.wheel_radius_m)?;
    let alpha = gradeability_closed_form_rad(vehicle, force_n, speed_m_s)?;
    Ok(crate::units::rad_to_grade_pct(alpha))
}

/// Eq. (3) with the torque a motor rating offers at the operating point: gradeability (rad)
/// at speed `speed_m_s` with the motor on `envelope` through `gearbox`.
///
/// *Model.* Motor speed ω = v·i/r; traction force `η·T_env(ω)·i/r`, which above the corner
/// speed is `η·P/v`, independent of i; then [`gradeability_closed_form_rad`].
///
/// *Errors.* [`PhysicsError::Unreachable`] when ω exceeds the envelope's maximum speed (the
/// motor cannot run there), or as for [`gradeability_closed_form_rad`].
///
/// *Units.* m/s in; rad out.
pub fn gradeability_envelope_rad(
    vehicle: &Vehicle,
    gearbox: &Gearbox,
    envelope: &Envelope,
    speed_m_s: f64,
) -> Result<f64, PhysicsError> {
    validate::vehicle(vehicle)?;
    validate::gearbox(gearbox)?;
    validate::envelope("envelope", envelope)?;
    valid::non_negative("speed_m_s", speed_m_s)?;
    let motor_speed_rad_s = speed_m_s * gearbox.ratio / vehicle.wheel_radius_m;
    if motor_speed_rad_s > envelope.max_speed_rad_s {
        return Err(PhysicsError::Unreachable(format!(
            "motor speed {motor_speed_rad_s} rad/s at {speed_m_s} m/s exceeds the maximum {} rad/s",
            envelope.max_speed_rad_s
        )));
    }
    let torque_nm = envelope.torque_at(motor_speed_rad_s);
    let force_n = traction_force_n(torque_nm, gearbox, vehicle.wheel_radius_m)?;
    gradeability_closed_form_rad(vehicle, force_n, speed_m_s)
}

/// Eq. (3) **exactly as printed** in the paper, kept only to show its error:
/// `α = 2·atan[(m·g − √(−F_t(F_t + 2F_ad) − F_ad² + m²g²(1 + c_rr²))) / (F_t − F_ad + m·g·c_rr)]`.
/// `None` where the printed radicand is negative or the denominator vanishes. Do not use it
/// for design.
#[cfg_attr(not(test), allow(dead_code))]
pub(crate) fn paper_eq3_as_printed_rad(
    vehicle: &Vehicle,
    traction_force_n: f64,
    speed_m_s: f64,
) -> Option<f64> {
    let w = vehicle.weight_n();
    let c = vehicle.c_rr;
    let f_t = traction_force_n;
    let f_ad = aero_unchecked(vehicle, speed_m_s);
    let radicand = -f_t * (f_t + 2.0 * f_ad) - f_ad * f_ad + w * w * (1.0 + c * c);
    let denominator = f_t - f_ad + w * c;
    if radicand < 0.0 || denominator.abs() < f64::MIN_POSITIVE {
        return None;
    }
    Some(2.0 * ((w - radicand.sqrt()) / denominator).atan())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::kmh_to_m_s;

    fn sweeper() -> Vehicle {
        Vehicle::paper_sweeper()
    }

    /// Residual of the steady force balance at α, N.
    fn residual_n(v: &Vehicle, force_n: f64, speed_m_s: f64, alpha: f64) -> f64 {
        v.weight_n() * (v.c_rr * alpha.cos() + alpha.sin()) + aero_unchecked(v, speed_m_s) - force_n
    }

    #[test]
    fn closed_form_satisfies_the_force_balance() {
        let v = sweeper();
        for force_n in [-40_000.0, -500.0, 0.0, 661.0, 7_492.0, 15_000.0, 44_000.0] {
            let a = gradeability_closed_form_rad(&v, force_n, kmh_to_m_s(5.0)).unwrap();
            // 1e-8 N on forces of 1e4 N: a few ulps of m·g.
            let r = residual_n(&v, force_n, kmh_to_m_s(5.0), a);
            assert!(r.abs() < 1e-8, "F = {force_n}: residual {r} N");
        }
    }

    #[test]
    fn printed_eq3_violates_the_force_balance_by_the_predicted_amount() {
        // The printed radicand is the correct one minus 4·F_t·F_ad. To first order that makes
        // Δt = 2·F_t·F_ad / (S·(F_t − F_ad + m·g·c_rr)) with S the correct square root, and
        // Δα = 2·Δt/(1 + t²). Check the sign (printed is optimistic) and the size to 1 %.
        // Measured with 250 N·m at i = 10: 15.681 % vs printed 15.697 % at 5 km/h
        // (+0.016 % grade) and 15.242 % vs 16.901 % at 50 km/h (+1.66 % grade).
        let v = sweeper();
        let w = v.weight_n();
        let f_t = traction_force_n(250.0, &Gearbox::paper_sweeper(), v.wheel_radius_m).unwrap();
        for (kmh, min_err_pct, max_err_pct) in [(5.0, 0.015, 0.018), (50.0, 1.6, 1.7)] {
            let speed = kmh_to_m_s(kmh);
            let f_ad = aero_unchecked(&v, speed);
            let good = gradeability_closed_form_rad(&v, f_t, speed).unwrap();
            let printed = paper_eq3_as_printed_rad(&v, f_t, speed).unwrap();
            let net = f_t - f_ad;
            let s = (w * w * (1.0 + v.c_rr * v.c_rr) - net * net).sqrt();
            let t = (good / 2.0).tan();
            let predicted = 4.0 * f_t * f_ad / (s * (net + w * v.c_rr)) / (1.0 + t * t);
            let err = printed - good;
            assert!(
                err > 0.0,
                "{kmh} km/h: printed eq. 3 should overstate the grade"
            );
            assert!(
                (err - predicted).abs() < 0.01 * predicted,
                "{kmh} km/h: error {err} rad vs first-order {predicted} rad"
            );
            let err_pct = 100.0 * (printed.tan() - good.tan());
            assert!(
                err_pct > min_err_pct && err_pct < max_err_pct,
                "{kmh} km/h: error {err_pct} % grade"
            );
            // The printed angle leaves a force imbalance m·g·cos α·Δα ≈ 3.65·F_ad here.
            let r = residual_n(&v, f_t, speed, printed);
            assert!(
                r > 3.0 * f_ad && r < 4.0 * f_ad,
                "{kmh} km/h: residual {r} N, F_ad {f_ad} N"
            );
        }
    }

    #[test]
    fn printed_eq3_is_right_without_drag() {
        // At standstill F_ad = 0 and the sign error vanishes (12 significant digits).
        let v = sweeper();
        let good = gradeability_closed_form_rad(&v, 7_000.0, 0.0).unwrap();
        let printed = paper_eq3_as_printed_rad(&v, 7_000.0, 0.0).unwrap();
        assert!((good - printed).abs() < 1e-12);
    }

    #[test]
    fn too_much_force_is_unreachable_and_bad_speed_invalid() {
        let v = sweeper();
        let max_n = v.weight_n() * v.c_rr.hypot(1.0);
        assert!(matches!(
            gradeability_closed_form_rad(&v, max_n * 1.001, 0.0),
            Err(PhysicsError::Unreachable(_))
        ));
        assert!(matches!(
            gradeability_numeric_rad(&v, -1.01 * v.weight_n(), 0.0),
            Err(PhysicsError::Unreachable(_))
        ));
        assert!(matches!(
            gradeability_closed_form_rad(&v, 1000.0, -1.0),
            Err(PhysicsError::Invalid { .. })
        ));
        // At the maximum force the steepest holdable road is π/2 − atan c_rr.
        let a = gradeability_closed_form_rad(&v, max_n, 0.0).unwrap();
        assert!((a - (FRAC_PI_2 - v.c_rr.atan())).abs() < 1e-6, "{a}");
    }

    #[test]
    fn envelope_above_max_speed_is_unreachable() {
        let e = Envelope {
            torque_nm: 250.0,
            corner_speed_rad_s: 428.0,
            max_speed_rad_s: 471.0,
        };
        let g = Gearbox::paper_sweeper();
        // 60 km/h at i = 10: 525.8 rad/s > 471 rad/s.
        assert!(matches!(
            gradeability_envelope_rad(&sweeper(), &g, &e, kmh_to_m_s(60.0)),
            Err(PhysicsError::Unreachable(_))
        ));
        // Below the corner it equals the plain torque version.
        let a = gradeability_envelope_rad(&sweeper(), &g, &e, kmh_to_m_s(5.0)).unwrap();
        let p = gradeability_pct(&sweeper(), &g, 250.0, kmh_to_m_s(5.0)).unwrap();
        assert!((100.0 * a.tan() - p).abs() < 1e-12);
    }
}
