//! Eq. (10)–(11): the highest speed set-point whose RMS load torque the motor carries
//! continuously, below and above the corner speed.

use super::{FanDuty, FanLoad, accel_time_s, duty_segments, load_torque_nm, rms_torque_nm};
use crate::PhysicsError;
use crate::duty::{self, Segment};
use crate::optim::scalar::find_root;
use crate::valid;

/// Which continuous-torque limit set the allowed speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpeedRegime {
    /// At or below the corner speed: constant continuous torque M_rm, eq. (10).
    ConstantTorque,
    /// Above the corner speed: continuous torque M_rm·ω_s/ω (constant power), eq. (11).
    FieldWeakening,
}

/// The highest allowed speed set-point and the regime that limits it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AllowedSpeed {
    /// Highest set-point whose RMS load torque equals the continuous torque, rad/s.
    pub speed_rad_s: f64,
    /// Which equation applied.
    pub regime: SpeedRegime,
}

fn require_fixed_accel(duty: &FanDuty) -> Result<(), PhysicsError> {
    match duty.accel_fraction {
        Some(_) => Ok(()),
        None => Err(PhysicsError::invalid(
            "accel_fraction",
            f64::NAN,
            "a fixed fraction (Some) for the closed forms of eq. (10)-(11): with the eq. (8) \
             run-up the torques do not all scale with the speed squared; use the numeric twins",
        )),
    }
}

/// The constant C of eq. (10),
/// `C = ω_r / sqrt( M_r · sqrt( (1/T_tot)·Σ Tᵢ·(Mᵢ/M_r)² ) )`, with M_r = P_r/ω_r = k₁·ω_r²
/// the rated (open-damper) fan torque and Mᵢ the segment torques of [`duty_segments`] at ω_r.
/// The inner product M_r·sqrt(…) is just the RMS torque at ω_r, so C = ω_r/√RMS(ω_r); and
/// because every torque scales with ω², C does not depend on the reference speed ω_r.
///
/// *Assumptions.* `duty.accel_fraction` is fixed (`Some`), so all segment torques and
/// durations keep their proportions at any set-point.
/// *Units.* rad/s in; (rad/s)/√(N·m) out.
pub fn speed_constant(
    load: &FanLoad,
    duty: &FanDuty,
    rated_speed_rad_s: f64,
) -> Result<f64, PhysicsError> {
    require_fixed_accel(duty)?;
    valid::positive("rated_speed_rad_s", rated_speed_rad_s)?;
    let rated_fan_torque_nm = load_torque_nm(load.k_open, rated_speed_rad_s);
    let relative: Vec<Segment> = duty_segments(load, duty, rated_speed_rad_s, f64::NAN)?
        .iter()
        .map(|s| Segment::new(s.duration_s, s.value / rated_fan_torque_nm))
        .collect();
    let relative_rms = duty::rms(&relative)?;
    Ok(rated_speed_rad_s / (rated_fan_torque_nm * relative_rms).sqrt())
}

/// Eq. (10) of the paper: the highest speed set-point at which the RMS load torque of the
/// damper cycle equals the motor's rated (continuous) torque M_rm, `ω_max = C·√M_rm`
/// ([`speed_constant`]).
///
/// *Model.* Eq. (4) and (6): RMS(ω) = RMS(ω_r)·(ω/ω_r)², solved for RMS(ω) = M_rm.
/// *Assumptions.* Fixed acceleration fraction (else an [`PhysicsError::Invalid`]; use
/// [`n_max_numeric_rad_s`]); no field weakening below the result (check with
/// [`allowed_speed`]).
/// *Units.* N·m, rad/s in; rad/s out.
pub fn n_max_rad_s(
    load: &FanLoad,
    duty: &FanDuty,
    rated_torque_nm: f64,
    rated_speed_rad_s: f64,
) -> Result<f64, PhysicsError> {
    valid::positive("rated_torque_nm", rated_torque_nm)?;
    Ok(speed_constant(load, duty, rated_speed_rad_s)? * rated_torque_nm.sqrt())
}

/// Eq. (11) of the paper: the highest speed set-point in field weakening, where the motor's
/// continuous torque falls as M_rm·ω_s/ω above the corner speed ω_s:
/// RMS(ω) = ω²/C² = M_rm·ω_s/ω, so `ω_max = ∛(C²·M_rm·ω_s)`.
///
/// *Assumptions.* As [`n_max_rad_s`]; the result is the relevant limit only when eq. (10)'s
/// value exceeds ω_s (then ω_s < ω_max(11) < ω_max(10)); [`allowed_speed`] makes that choice.
/// *Units.* N·m, rad/s in; rad/s out.
pub fn n_max_field_weakening_rad_s(
    load: &FanLoad,
    duty: &FanDuty,
    rated_torque_nm: f64,
    rated_speed_rad_s: f64,
    corner_speed_rad_s: f64,
) -> Result<f64, PhysicsError> {
    valid::positive("rated_torque_nm", rated_torque_nm)?;
    valid::positive("corner_speed_rad_s", corner_speed_rad_s)?;
    let c = speed_constant(load, duty, rated_speed_rad_s)?;
    Ok((c * c * rated_torque_nm * corner_speed_rad_s).cbrt())
}

/// Eq. (10) if its value is at or below the corner speed ω_s, else eq. (11).
///
/// *Assumptions.* As [`n_max_rad_s`]. *Units.* N·m, rad/s in; rad/s out.
pub fn allowed_speed(
    load: &FanLoad,
    duty: &FanDuty,
    rated_torque_nm: f64,
    rated_speed_rad_s: f64,
    corner_speed_rad_s: f64,
) -> Result<AllowedSpeed, PhysicsError> {
    valid::positive("corner_speed_rad_s", corner_speed_rad_s)?;
    let below = n_max_rad_s(load, duty, rated_torque_nm, rated_speed_rad_s)?;
    if below <= corner_speed_rad_s {
        Ok(AllowedSpeed {
            speed_rad_s: below,
            regime: SpeedRegime::ConstantTorque,
        })
    } else {
        Ok(AllowedSpeed {
            speed_rad_s: n_max_field_weakening_rad_s(
                load,
                duty,
                rated_torque_nm,
                rated_speed_rad_s,
                corner_speed_rad_s,
            )?,
            regime: SpeedRegime::FieldWeakening,
        })
    }
}

/// Numeric twin of eq. (10): the set-point ω at which [`rms_torque_nm`] equals M_rm, found by
/// Brent's method ([`find_root`]) without using the ω² scaling. Also valid when the run-up time
/// comes from eq. (8) (`accel_fraction = None`; then `inertia_kgm2` > 0 is used and the search
/// starts at the lowest set-point whose run-up fits in the period).
///
/// *Errors.* [`PhysicsError::Unreachable`] if no set-point satisfies the limit.
/// *Units.* N·m, kg·m² in; rad/s out.
pub fn n_max_numeric_rad_s(
    load: &FanLoad,
    duty: &FanDuty,
    rated_torque_nm: f64,
    inertia_kgm2: f64,
) -> Result<f64, PhysicsError> {
    valid::positive("rated_torque_nm", rated_torque_nm)?;
    highest_speed(load, duty, inertia_kgm2, &|_| rated_torque_nm)
}

/// Numeric twin of eq. (11): the root of RMS(ω) − M_rm·ω_s/ω by Brent's method (as
/// [`n_max_numeric_rad_s`], also with the eq. (8) run-up).
///
/// *Units.* N·m, rad/s, kg·m² in; rad/s out.
pub fn n_max_field_weakening_numeric_rad_s(
    load: &FanLoad,
    duty: &FanDuty,
    rated_torque_nm: f64,
    corner_speed_rad_s: f64,
    inertia_kgm2: f64,
) -> Result<f64, PhysicsError> {
    valid::positive("rated_torque_nm", rated_torque_nm)?;
    valid::positive("corner_speed_rad_s", corner_speed_rad_s)?;
    highest_speed(load, duty, inertia_kgm2, &|w| {
        rated_torque_nm * corner_speed_rad_s / w
    })
}

/// Numeric twin of [`allowed_speed`]: the root of RMS(ω) − M_cont(ω) with the continuous-torque
/// envelope M_cont(ω) = M_rm·min(1, ω_s/ω); the regime is the side of ω_s the root lies on.
///
/// *Units.* N·m, rad/s, kg·m² in; rad/s out.
pub fn allowed_speed_numeric(
    load: &FanLoad,
    duty: &FanDuty,
    rated_torque_nm: f64,
    corner_speed_rad_s: f64,
    inertia_kgm2: f64,
) -> Result<AllowedSpeed, PhysicsError> {
    valid::positive("rated_torque_nm", rated_torque_nm)?;
    valid::positive("corner_speed_rad_s", corner_speed_rad_s)?;
    let speed_rad_s = highest_speed(load, duty, inertia_kgm2, &|w| {
        rated_torque_nm * (corner_speed_rad_s / w).min(1.0)
    })?;
    let regime = if speed_rad_s <= corner_speed_rad_s {
        SpeedRegime::ConstantTorque
    } else {
        SpeedRegime::FieldWeakening
    };
    Ok(AllowedSpeed {
        speed_rad_s,
        regime,
    })
}

/// Relative tolerance of the Brent solves.
const ROOT_TOL: f64 = 1e-14;
/// Bracket expansion steps (factor 2 each).
const MAX_DOUBLINGS: u32 = 200;

/// Root of RMS(ω) − M_cont(ω), with RMS increasing and M_cont non-increasing in ω.
fn highest_speed(
    load: &FanLoad,
    duty: &FanDuty,
    inertia_kgm2: f64,
    continuous_torque_nm: &dyn Fn(f64) -> f64,
) -> Result<f64, PhysicsError> {
    load.validate()?;
    duty.validate()?;
    let lo = lowest_feasible_set_point(load, duty, inertia_kgm2)?;
    let excess = |w: f64| -> Result<f64, PhysicsError> {
        Ok(rms_torque_nm(load, duty, w, inertia_kgm2)? - continuous_torque_nm(w))
    };
    let excess_lo = excess(lo)?;
    if excess_lo >= 0.0 {
        return Err(PhysicsError::Unreachable(format!(
            "no allowed set-point: already at {lo} rad/s the RMS load torque exceeds the \
             continuous torque by {excess_lo} N m"
        )));
    }
    let mut hi = (2.0 * lo).max(1.0);
    let mut found = false;
    for _ in 0..MAX_DOUBLINGS {
        if excess(hi)? > 0.0 {
            found = true;
            break;
        }
        hi *= 2.0;
    }
    if !found {
        return Err(PhysicsError::Unreachable(format!(
            "the RMS load torque stays below the continuous torque up to {hi} rad/s"
        )));
    }
    let root = find_root(&|w| excess(w).unwrap_or(f64::NAN), lo, hi, ROOT_TOL)?;
    excess(root)?; // surface any error at the root itself
    Ok(root)
}

/// The lowest set-point at which the duty cycle is defined: tiny for a fixed acceleration
/// fraction; with the eq. (8) run-up (time ∝ 1/ω), where run-up plus open time fill the period.
fn lowest_feasible_set_point(
    load: &FanLoad,
    duty: &FanDuty,
    inertia_kgm2: f64,
) -> Result<f64, PhysicsError> {
    if duty.accel_fraction.is_some() {
        return Ok(1e-9);
    }
    valid::positive("inertia_kgm2", inertia_kgm2)?;
    let spare_s = duty.period_s * (1.0 - duty.open_fraction);
    if spare_s <= 0.0 {
        return Err(PhysicsError::Unreachable(
            "open_fraction = 1 leaves no time to accelerate".into(),
        ));
    }
    let overrun = |w: f64| -> Result<f64, PhysicsError> {
        let m = duty.accel_torque_factor * load_torque_nm(load.k_open, w);
        Ok(accel_time_s(inertia_kgm2, m, load.k_open, 0.0, w)? - spare_s)
    };
    // Bracket the sign change of the (decreasing) overrun.
    let (mut lo, mut hi) = (1.0, 1.0);
    for _ in 0..MAX_DOUBLINGS {
        if overrun(lo)? > 0.0 {
            break;
        }
        lo *= 0.5;
    }
    for _ in 0..MAX_DOUBLINGS {
        if overrun(hi)? <= 0.0 {
            break;
        }
        hi *= 2.0;
    }
    if overrun(hi)? > 0.0 || overrun(lo)? <= 0.0 {
        return Err(PhysicsError::Unreachable(
            "could not bracket the lowest set-point whose run-up fits in the period".into(),
        ));
    }
    if lo >= hi {
        return Ok(hi);
    }
    let w_min = find_root(&|w| overrun(w).unwrap_or(f64::NAN), lo, hi, ROOT_TOL)?;
    // Step just above the root so that the run-up certainly fits.
    let mut w = w_min;
    for _ in 0..60 {
        if overrun(w)? <= 0.0 {
            return Ok(w);
        }
        w *= 1.0 + 1e-12;
    }
    Err(PhysicsError::Unreachable(
        "could not find a set-point whose run-up fits in the period".into(),
    ))
}
