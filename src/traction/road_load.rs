//! Eq. (1): the road load of the material-point model, with the equivalent mass of the
//! rotating parts.

use super::validate;
use super::{Gearbox, Vehicle};
use crate::PhysicsError;
use crate::valid;

/// The four terms of the road load, eq. (1), as forces at the tyre–road contact, N.
///
/// Each term is positive when it opposes forward motion (the drive must supply it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadLoad {
    /// Rolling resistance c_rr·m·g·cos α, signed with the direction of motion, N.
    pub rolling_n: f64,
    /// Aerodynamic drag ½·ρ·A·c_d·v·|v|, N.
    pub aero_n: f64,
    /// Grade force m·g·sin α, N.
    pub grade_n: f64,
    /// Inertia force m_eq·a with the energy-equivalent mass of [`equivalent_mass_kg`], N.
    pub inertia_n: f64,
}

impl RoadLoad {
    /// Sum of the four terms: the traction force eq. (1) asks for, N.
    pub fn total_n(&self) -> f64 {
        self.rolling_n + self.aero_n + self.grade_n + self.inertia_n
    }
}

/// Aerodynamic drag of eq. (1), `F_ad = ½·ρ·A·c_d·v·|v|`.
///
/// *Model.* Quadratic drag in still air; written `v·|v|` rather than the paper's `v²` so that
/// it keeps opposing motion when reversing.
///
/// *Units.* m/s in, N out.
pub fn aero_drag_n(vehicle: &Vehicle, speed_m_s: f64) -> Result<f64, PhysicsError> {
    validate::vehicle(vehicle)?;
    valid::finite("speed_m_s", speed_m_s)?;
    Ok(aero_unchecked(vehicle, speed_m_s))
}

pub(crate) fn aero_unchecked(vehicle: &Vehicle, speed_m_s: f64) -> f64 {
    0.5 * vehicle.air_density_kg_m3
        * vehicle.frontal_area_m2
        * vehicle.c_d
        * speed_m_s
        * speed_m_s.abs()
}

/// Equivalent (energy-equivalent) mass of the vehicle with its rotating parts, the inertia
/// term of eq. (1) corrected: `m_eq = m + J_wheels/r² + J_motor·i²/r²`.
///
/// *Model.* `½·m_eq·v²` is the total kinetic energy of body, wheels and motor rotor (rotor
/// speed ω = v·i/r, wheel speed v/r). The paper's eq. (1) has `m` alone.
///
/// *Assumptions.* η_gbx does **not** enter: m_eq is a property of the drivetrain's kinematics,
/// not of its losses. Where the rotor term is turned into motor torque
/// ([`super::required_motor_torque_nm`]) it is applied at the motor shaft, before the gearbox,
/// so it is never divided by η either. Gear and shaft inertias other than the rotor's are
/// folded into `motor_inertia_kgm2` (motor side) or `wheels_inertia_kgm2` (wheel side).
///
/// *Units.* kg·m² in, kg out.
pub fn equivalent_mass_kg(
    vehicle: &Vehicle,
    gearbox: &Gearbox,
    motor_inertia_kgm2: f64,
) -> Result<f64, PhysicsError> {
    validate::vehicle(vehicle)?;
    validate::gearbox(gearbox)?;
    valid::non_negative("motor_inertia_kgm2", motor_inertia_kgm2)?;
    let r2 = vehicle.wheel_radius_m * vehicle.wheel_radius_m;
    Ok(vehicle.mass_kg
        + vehicle.wheels_inertia_kgm2 / r2
        + motor_inertia_kgm2 * gearbox.ratio * gearbox.ratio / r2)
}

/// Eq. (1) of the paper, term by term: the road load at speed `speed_m_s`, road angle
/// `grade_rad` and acceleration `accel_m_s2`.
///
/// *Model.* `F = c_rr·m·g·cos α·sgn(v) + ½·ρ·A·c_d·v·|v| + m·g·sin α + m_eq·a`.
///
/// *Assumptions.* Rolling resistance opposes motion. At standstill (v = 0) the vehicle is taken
/// to be starting forward, so the rolling term has its forward value (the v → 0⁺ limit): the
/// conservative choice for sizing, and it keeps the torque curves of Fig. 2 continuous at
/// 0 km/h. c_rr is speed-independent; no wind; no tyre slip or adhesion limit.
///
/// *Units.* m/s, rad, m/s² in; N out.
pub fn road_load(
    vehicle: &Vehicle,
    gearbox: &Gearbox,
    motor_inertia_kgm2: f64,
    speed_m_s: f64,
    grade_rad: f64,
    accel_m_s2: f64,
) -> Result<RoadLoad, PhysicsError> {
    valid::finite("speed_m_s", speed_m_s)?;
    validate::road_angle("grade_rad", grade_rad)?;
    valid::finite("accel_m_s2", accel_m_s2)?;
    let m_eq = equivalent_mass_kg(vehicle, gearbox, motor_inertia_kgm2)?;
    let direction = if speed_m_s < 0.0 { -1.0 } else { 1.0 };
    Ok(RoadLoadModel::new(vehicle, m_eq).at(
        speed_m_s,
        RoadAngle::from_rad(grade_rad),
        accel_m_s2,
        direction,
    ))
}

/// A road angle α carried as (sin α, cos α), so that the hot path needs no trigonometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RoadAngle {
    /// sin α.
    pub(crate) sin: f64,
    /// cos α.
    pub(crate) cos: f64,
}

impl RoadAngle {
    /// From α in rad.
    pub(crate) fn from_rad(angle_rad: f64) -> RoadAngle {
        RoadAngle {
            sin: angle_rad.sin(),
            cos: angle_rad.cos(),
        }
    }

    /// From a grade in percent, g = 100·tan α: cos α = 1/√(1 + (g/100)²),
    /// sin α = (g/100)·cos α (one square root, no trigonometric call).
    #[inline]
    pub(crate) fn from_grade_pct(grade_pct: f64) -> RoadAngle {
        let t = 0.01 * grade_pct;
        let cos = 1.0 / (1.0 + t * t).sqrt();
        RoadAngle { sin: t * cos, cos }
    }
}

/// The unchecked twin of [`road_load`] for the simulation hot path (and the body of
/// [`road_load`] itself): the same eq. (1) terms with the vehicle's coefficients and the
/// equivalent mass precomputed, the angle as (sin α, cos α) and the direction factor of the
/// rolling term supplied by the caller (`sgn(v)` in [`road_load`]; the closed loop passes a
/// regularised sign so that rolling resistance vanishes at standstill instead of pushing
/// the vehicle backwards). No validation, no allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RoadLoadModel {
    /// m·g, N.
    weight_n: f64,
    /// c_rr·m·g, N.
    rolling_n: f64,
    /// ½·ρ·A·c_d, N/(m/s)².
    aero_n_per_m2_s2: f64,
    /// m_eq, kg.
    m_eq_kg: f64,
}

impl RoadLoadModel {
    /// The coefficients of `vehicle` with equivalent mass `m_eq_kg` ([`equivalent_mass_kg`]).
    pub(crate) fn new(vehicle: &Vehicle, m_eq_kg: f64) -> RoadLoadModel {
        let weight_n = vehicle.weight_n();
        RoadLoadModel {
            weight_n,
            rolling_n: vehicle.c_rr * weight_n,
            aero_n_per_m2_s2: aero_unchecked(vehicle, 1.0),
            m_eq_kg,
        }
    }

    /// The four terms at speed `speed_m_s`, angle `angle`, acceleration `accel_m_s2`, with
    /// `rolling_direction` multiplying the rolling term, N.
    #[inline(always)]
    pub(crate) fn at(
        &self,
        speed_m_s: f64,
        angle: RoadAngle,
        accel_m_s2: f64,
        rolling_direction: f64,
    ) -> RoadLoad {
        RoadLoad {
            rolling_n: rolling_direction * self.rolling_n * angle.cos,
            aero_n: self.aero_n_per_m2_s2 * speed_m_s * speed_m_s.abs(),
            grade_n: self.weight_n * angle.sin,
            inertia_n: self.m_eq_kg * accel_m_s2,
        }
    }

    /// ∂(rolling + aero + grade)/∂v at `speed_m_s` when the rolling direction factor has
    /// slope `rolling_direction_slope` (per m/s) there, N per m/s.
    #[inline(always)]
    pub(crate) fn speed_slope(
        &self,
        speed_m_s: f64,
        angle: RoadAngle,
        rolling_direction_slope: f64,
    ) -> f64 {
        rolling_direction_slope * self.rolling_n * angle.cos
            + 2.0 * self.aero_n_per_m2_s2 * speed_m_s.abs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweeper() -> Vehicle {
        Vehicle::paper_sweeper()
    }

    #[test]
    fn equivalent_mass_adds_wheels_and_rotor() {
        // 4500 + 8/0.317² + 0.0922·100/0.317² = 4500 + 79.611 + 91.750 kg.
        let m = equivalent_mass_kg(&sweeper(), &Gearbox::paper_sweeper(), 0.0922).unwrap();
        assert!((m - 4_671.361_4).abs() < 1e-3, "{m}");
    }

    #[test]
    fn reversing_flips_rolling_and_aero() {
        let g = Gearbox::paper_sweeper();
        let fwd = road_load(&sweeper(), &g, 0.0, 10.0, 0.1, 0.0).unwrap();
        let rev = road_load(&sweeper(), &g, 0.0, -10.0, 0.1, 0.0).unwrap();
        assert!(fwd.rolling_n > 0.0 && (fwd.rolling_n + rev.rolling_n).abs() < 1e-9);
        assert!(fwd.aero_n > 0.0 && (fwd.aero_n + rev.aero_n).abs() < 1e-9);
        assert!((fwd.grade_n - rev.grade_n).abs() < 1e-9);
    }

    #[test]
    fn standstill_takes_the_forward_rolling_value() {
        let g = Gearbox::paper_sweeper();
        let at_rest = road_load(&sweeper(), &g, 0.0, 0.0, 0.0, 0.0).unwrap();
        let creeping = road_load(&sweeper(), &g, 0.0, 1e-9, 0.0, 0.0).unwrap();
        assert!((at_rest.total_n() - creeping.total_n()).abs() < 1e-9);
        assert!(at_rest.rolling_n > 600.0);
    }

    #[test]
    fn unchecked_twin_agrees_with_road_load() {
        let g = Gearbox::paper_sweeper();
        let v = sweeper();
        let m_eq = equivalent_mass_kg(&v, &g, 0.0922).unwrap();
        for grade_pct in [-40.0, -12.5, 0.0, 3.0, 15.0, 30.0, 100.0] {
            for (speed, accel) in [(0.0, 0.0), (1.389, 0.3), (13.9, -1.0), (-2.0, 0.5)] {
                let rad = crate::units::grade_pct_to_rad(grade_pct);
                let checked = road_load(&v, &g, 0.0922, speed, rad, accel).unwrap();
                let dir = if speed < 0.0 { -1.0 } else { 1.0 };
                let fast = RoadLoadModel::new(&v, m_eq).at(
                    speed,
                    RoadAngle::from_grade_pct(grade_pct),
                    accel,
                    dir,
                );
                for (a, b) in [
                    (checked.rolling_n, fast.rolling_n),
                    (checked.aero_n, fast.aero_n),
                    (checked.grade_n, fast.grade_n),
                    (checked.inertia_n, fast.inertia_n),
                ] {
                    assert!(
                        (a - b).abs() <= 1e-12 * a.abs().max(1.0),
                        "{grade_pct}: {a} {b}"
                    );
                }
            }
        }
    }

    #[test]
    fn bad_inputs_are_errors() {
        let g = Gearbox::paper_sweeper();
        assert!(road_load(&sweeper(), &g, 0.0, f64::NAN, 0.0, 0.0).is_err());
        assert!(road_load(&sweeper(), &g, 0.0, 1.0, 2.0, 0.0).is_err());
        assert!(road_load(&sweeper(), &g, -1.0, 1.0, 0.0, 0.0).is_err());
        let mut v = sweeper();
        v.mass_kg = 0.0;
        assert!(road_load(&v, &g, 0.0, 1.0, 0.0, 0.0).is_err());
        assert!(aero_drag_n(&v, 1.0).is_err());
    }
}
