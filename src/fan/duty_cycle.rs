//! Eq. (6) applied to the fan's damper cycle: segments and RMS torque.

use super::{FanDuty, FanLoad, accel_time_s, load_torque_nm};
use crate::PhysicsError;
use crate::duty::{self, Segment};
use crate::valid;

/// Eq. (6) applied to the fan: the load-torque cycle at speed set-point ω_sp, as three
/// segments in this order:
/// 1. acceleration from standstill at the motor torque `accel_torque_factor`·k₁·ω_sp², for
///    `accel_fraction`·period, or (when `accel_fraction` is `None`) for the run-up time of
///    eq. (8) from 0 to ω_sp at that torque against k₁·ω²;
/// 2. damper open for `open_fraction`·period at k₁·ω_sp²;
/// 3. damper closed for the rest of the period at k₂·ω_sp².
///
/// *Model.* Eq. (4)–(8); the torque during acceleration is the motor's (current-limited)
/// torque, the heating-relevant one.
/// *Assumptions.* The fan runs up from standstill once per period; speed transients at damper
/// changes are neglected (the speed loop holds ω_sp).
/// *Errors.* Invalid load, duty or set-point (ω_sp must be > 0); with `accel_fraction = None`,
/// `inertia_kgm2` must be > 0 and the eq. (8) run-up time must fit in the period beside the
/// open-damper time. `inertia_kgm2` is ignored for a fixed `accel_fraction`.
/// *Units.* rad/s and kg·m² in; segment durations in s, values in N·m.
pub fn duty_segments(
    load: &FanLoad,
    duty: &FanDuty,
    set_point_rad_s: f64,
    inertia_kgm2: f64,
) -> Result<Vec<Segment>, PhysicsError> {
    load.validate()?;
    duty.validate()?;
    valid::positive("set_point_rad_s", set_point_rad_s)?;
    let open_nm = load_torque_nm(load.k_open, set_point_rad_s);
    let damped_nm = load_torque_nm(load.k_damped, set_point_rad_s);
    let accel_nm = duty.accel_torque_factor * open_nm;
    let open_s = duty.open_fraction * duty.period_s;
    let accel_s = match duty.accel_fraction {
        Some(f) => f * duty.period_s,
        None => {
            let t = accel_time_s(inertia_kgm2, accel_nm, load.k_open, 0.0, set_point_rad_s)?;
            if t + open_s > duty.period_s {
                return Err(PhysicsError::invalid(
                    "eq. (8) acceleration time + open-damper time, s",
                    t + open_s,
                    "at most the period (lengthen the period or raise the set-point)",
                ));
            }
            t
        }
    };
    let closed_s = (duty.period_s - accel_s - open_s).max(0.0);
    Ok(vec![
        Segment::new(accel_s, accel_nm),
        Segment::new(open_s, open_nm),
        Segment::new(closed_s, damped_nm),
    ])
}

/// Eq. (6) of the paper for the fan: the RMS load torque over one damper cycle at set-point
/// ω_sp, `sqrt(Σ Tᵢ·Mᵢ² / Σ Tᵢ)` over the segments of [`duty_segments`].
///
/// *Model, assumptions, errors.* As [`duty_segments`].
/// *Units.* rad/s, kg·m² in; N·m out.
pub fn rms_torque_nm(
    load: &FanLoad,
    duty: &FanDuty,
    set_point_rad_s: f64,
    inertia_kgm2: f64,
) -> Result<f64, PhysicsError> {
    duty::rms(&duty_segments(load, duty, set_point_rad_s, inertia_kgm2)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn duty() -> FanDuty {
        FanDuty {
            period_s: 100.0,
            open_fraction: 0.2,
            accel_torque_factor: 1.5,
            accel_fraction: Some(0.02),
        }
    }

    #[test]
    fn segments_cover_the_period_in_order() {
        let load = FanLoad {
            k_open: 1e-4,
            k_damped: 0.5e-4,
        };
        let s = duty_segments(&load, &duty(), 100.0, f64::NAN).unwrap();
        let total: f64 = s.iter().map(|s| s.duration_s).sum();
        assert!((total - 100.0).abs() < 1e-12);
        assert!((s[0].duration_s - 2.0).abs() < 1e-12 && (s[0].value - 1.5).abs() < 1e-12);
        assert!((s[1].duration_s - 20.0).abs() < 1e-12 && (s[1].value - 1.0).abs() < 1e-12);
        assert!((s[2].duration_s - 78.0).abs() < 1e-12 && (s[2].value - 0.5).abs() < 1e-12);
    }

    #[test]
    fn eq8_run_up_that_does_not_fit_is_an_error() {
        let load = FanLoad {
            k_open: 1e-4,
            k_damped: 0.5e-4,
        };
        let d = FanDuty {
            accel_fraction: None,
            period_s: 1.0,
            ..duty()
        };
        assert!(duty_segments(&load, &d, 100.0, 1.0).is_err());
        assert!(duty_segments(&load, &d, 100.0, 0.0).is_err());
        assert!(duty_segments(&load, &duty(), 0.0, 1.0).is_err());
    }
}
