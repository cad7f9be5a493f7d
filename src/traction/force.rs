//! Eq. (2): traction force at the wheels from motor torque, and its inverse.

use super::Gearbox;
use super::validate;
use crate::PhysicsError;
use crate::valid;

/// Eq. (2) of the paper, extended to regeneration: wheel force from motor torque.
///
/// *Model.* Motoring (`motor_torque_nm ≥ 0`): `F = T·i·η/r` — the paper's eq. (2); the gearbox
/// loses (1 − η) of the power on its way to the wheels. Regenerating (`motor_torque_nm < 0`
/// while driving forward): `F = T·i/(η·r)` — power flows from the wheels to the motor, so the
/// wheels must supply more braking force than reaches the motor shaft. The map is continuous
/// and strictly increasing in T, and [`motor_torque_for_force_nm`] is its exact inverse.
///
/// *Assumptions.* Forward driving, so the sign of the torque is the sign of the power flow;
/// constant efficiency η (load- and speed-independent, the same in both directions); no slip.
///
/// *Units.* N·m in, m for the radius, N out.
pub fn traction_force_n(
    motor_torque_nm: f64,
    gearbox: &Gearbox,
    wheel_radius_m: f64,
) -> Result<f64, PhysicsError> {
    valid::finite("motor_torque_nm", motor_torque_nm)?;
    validate::gearbox(gearbox)?;
    valid::positive("wheel_radius_m", wheel_radius_m)?;
    Ok(ForceMap::new(gearbox, wheel_radius_m).force_n(motor_torque_nm))
}

/// Eq. (2) with regeneration as two precomputed slopes, for the simulation hot path: the
/// same map as [`traction_force_n`] (which is built on it), without validation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ForceMap {
    /// i·η/r, N per N·m (motoring).
    motoring_n_per_nm: f64,
    /// i/(η·r), N per N·m (regenerating).
    regen_n_per_nm: f64,
}

impl ForceMap {
    /// The slopes of eq. (2) for `gearbox` and wheel radius `wheel_radius_m` (unchecked).
    pub(crate) fn new(gearbox: &Gearbox, wheel_radius_m: f64) -> ForceMap {
        let ideal = gearbox.ratio / wheel_radius_m;
        ForceMap {
            motoring_n_per_nm: ideal * gearbox.efficiency,
            regen_n_per_nm: ideal / gearbox.efficiency,
        }
    }

    /// dF/dT at `motor_torque_nm` (the one-sided slope i·η/r at T = 0), N per N·m.
    #[inline(always)]
    pub(crate) fn slope(&self, motor_torque_nm: f64) -> f64 {
        if motor_torque_nm >= 0.0 {
            self.motoring_n_per_nm
        } else {
            self.regen_n_per_nm
        }
    }

    /// Wheel force for motor torque `motor_torque_nm`, N: T·i·η/r for T ≥ 0, T·i/(η·r) below.
    #[inline(always)]
    pub(crate) fn force_n(&self, motor_torque_nm: f64) -> f64 {
        if motor_torque_nm >= 0.0 {
            motor_torque_nm * self.motoring_n_per_nm
        } else {
            motor_torque_nm * self.regen_n_per_nm
        }
    }
}

/// Inverse of eq. (2) (see [`traction_force_n`]): the motor torque that yields wheel force
/// `force_n`.
///
/// *Model.* Driving force (`force_n ≥ 0`): `T = F·r/(i·η)`. Braking force (`force_n < 0`,
/// regeneration while driving forward): `T = F·r·η/i`.
///
/// *Assumptions.* As for [`traction_force_n`].
///
/// *Units.* N in, m for the radius, N·m out.
pub fn motor_torque_for_force_nm(
    force_n: f64,
    gearbox: &Gearbox,
    wheel_radius_m: f64,
) -> Result<f64, PhysicsError> {
    valid::finite("force_n", force_n)?;
    validate::gearbox(gearbox)?;
    valid::positive("wheel_radius_m", wheel_radius_m)?;
    let ideal_nm = force_n * wheel_radius_m / gearbox.ratio;
    Ok(if force_n >= 0.0 {
        ideal_nm / gearbox.efficiency
    } else {
        ideal_nm * gearbox.efficiency
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const GBX: Gearbox = Gearbox {
        ratio: 10.0,
        efficiency: 0.95,
    };

    #[test]
    fn motoring_matches_eq2() {
        // 250 N·m · 10 · 0.95 / 0.317 m = 7492.11 N (hand calculation).
        let f = traction_force_n(250.0, &GBX, 0.317).unwrap();
        assert!((f - 7_492.113_564_668_77).abs() < 1e-8, "{f}");
    }

    #[test]
    fn regeneration_divides_by_efficiency() {
        // −100 N·m · 10 / (0.95 · 0.5 m) = −2105.26 N: more wheel force than the motor sees.
        let f = traction_force_n(-100.0, &GBX, 0.5).unwrap();
        assert!((f + 2_105.263_157_894_737).abs() < 1e-9, "{f}");
        assert!(f.abs() > 100.0 * 10.0 / 0.5);
    }

    #[test]
    fn inverse_round_trips_both_directions() {
        for t in [-500.0, -250.0, -1e-3, 0.0, 1e-3, 120.0, 500.0] {
            let f = traction_force_n(t, &GBX, 0.317).unwrap();
            let back = motor_torque_for_force_nm(f, &GBX, 0.317).unwrap();
            // Relative 1e-13: two multiplications and a division each way.
            assert!(
                (back - t).abs() <= 1e-13 * t.abs().max(1.0),
                "{t} -> {f} -> {back}"
            );
        }
    }

    #[test]
    fn bad_inputs_are_errors() {
        assert!(traction_force_n(f64::NAN, &GBX, 0.3).is_err());
        assert!(traction_force_n(1.0, &GBX, 0.0).is_err());
        let bad = Gearbox {
            ratio: 10.0,
            efficiency: 1.2,
        };
        assert!(traction_force_n(1.0, &bad, 0.3).is_err());
        assert!(motor_torque_for_force_nm(f64::INFINITY, &GBX, 0.3).is_err());
    }
}
