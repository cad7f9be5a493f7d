//! Required motor torque for a driving state, and the data series of the paper's Figs. 1–2.

use super::force::motor_torque_for_force_nm;
use super::road_load::road_load;
use super::{Gearbox, Vehicle};
use crate::PhysicsError;
use crate::units::{grade_pct_to_rad, kmh_to_m_s};
use crate::valid;

/// Largest number of points a series may have.
const MAX_POINTS: usize = 1_000_000;

/// Eq. (1) solved for the motor torque through eq. (2): the torque the motor must produce to
/// hold speed `speed_m_s` on road angle `grade_rad` while accelerating at `accel_m_s2`.
///
/// *Model.* `T = T₂(F_rr + F_ad + F_grade + (m + J_wheels/r²)·a) + J_motor·(i/r)·a`, where
/// `T₂` is the inverse of eq. (2), [`motor_torque_for_force_nm`] (÷η when driving, ×η when the
/// wheel side regenerates). The rotor's own inertia torque is applied at the motor shaft and
/// does not pass through the gearbox, so η does not act on it (see
/// [`super::equivalent_mass_kg`]); with `a = 0` this is exactly `T₂(road load)`.
///
/// *Assumptions.* Forward driving, v ≥ 0 (the η convention of eq. (2) follows the power flow
/// of forward driving); otherwise as for [`road_load`] (rolling resistance at v = 0 takes its
/// forward value).
///
/// *Units.* kg·m², m/s, rad, m/s² in; N·m out.
pub fn required_motor_torque_nm(
    vehicle: &Vehicle,
    gearbox: &Gearbox,
    motor_inertia_kgm2: f64,
    speed_m_s: f64,
    grade_rad: f64,
    accel_m_s2: f64,
) -> Result<f64, PhysicsError> {
    let load = road_load(vehicle, gearbox, 0.0, speed_m_s, grade_rad, accel_m_s2)?;
    valid::non_negative("motor_inertia_kgm2", motor_inertia_kgm2)?;
    let r = vehicle.wheel_radius_m;
    let wheel_side_nm = motor_torque_for_force_nm(load.total_n(), gearbox, r)?;
    let rotor_nm = motor_inertia_kgm2 * gearbox.ratio / r * accel_m_s2;
    Ok(wheel_side_nm + rotor_nm)
}

/// One point of Fig. 1: required motor torque at a road grade.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GradeTorquePoint {
    /// Road grade, percent (100·tan α).
    pub grade_pct: f64,
    /// Required motor torque, N·m.
    pub torque_nm: f64,
}

/// One point of Fig. 2: required motor torque at a speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedTorquePoint {
    /// Vehicle speed, km/h.
    pub speed_kmh: f64,
    /// Required motor torque, N·m.
    pub torque_nm: f64,
}

/// One curve of Fig. 2: required torque against speed at one grade.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedTorqueCurve {
    /// Road grade of this curve, percent.
    pub grade_pct: f64,
    /// The points, by increasing speed.
    pub points: Vec<SpeedTorquePoint>,
}

/// `0, step, 2·step, …` up to `max`, with `max` appended when it is not on the grid.
fn grid(what: &str, max: f64, step: f64) -> Result<Vec<f64>, PhysicsError> {
    valid::non_negative(&format!("{what} max"), max)?;
    valid::positive(&format!("{what} step"), step)?;
    let n = (max / step * (1.0 + 1e-12)).floor();
    if n >= MAX_POINTS as f64 {
        return Err(PhysicsError::invalid(
            format!("{what} step"),
            step,
            "a step giving at most 1e6 points",
        ));
    }
    let n = n as usize;
    let mut xs: Vec<f64> = (0..=n).map(|k| k as f64 * step).collect();
    if let Some(&last) = xs.last()
        && max - last > 1e-9 * step
    {
        xs.push(max);
    }
    Ok(xs)
}

/// Fig. 1 of the paper: required motor torque against road grade, `0 … max_grade_pct` in steps
/// of `step_pct`, at constant speed `speed_m_s` (the paper uses 5 km/h).
///
/// *Model.* [`required_motor_torque_nm`] with `a = 0` (rotor inertia plays no part).
///
/// *Units.* Grades in percent, speed in m/s; torque in N·m.
pub fn torque_vs_grade(
    vehicle: &Vehicle,
    gearbox: &Gearbox,
    speed_m_s: f64,
    max_grade_pct: f64,
    step_pct: f64,
) -> Result<Vec<GradeTorquePoint>, PhysicsError> {
    grid("grade_pct", max_grade_pct, step_pct)?
        .into_iter()
        .map(|grade_pct| {
            let torque_nm = required_motor_torque_nm(
                vehicle,
                gearbox,
                0.0,
                speed_m_s,
                grade_pct_to_rad(grade_pct),
                0.0,
            )?;
            Ok(GradeTorquePoint {
                grade_pct,
                torque_nm,
            })
        })
        .collect()
}

/// Fig. 2 of the paper: required motor torque against speed `0 … max_speed_kmh` (step
/// `step_kmh`) at acceleration `accel_m_s2` (the paper: 1 m/s²), one curve per grade in
/// `grades_pct` (the paper: 0, 5, …, 30 %).
///
/// *Model.* [`required_motor_torque_nm`], rotor inertia included.
///
/// *Units.* Grades in percent, speeds in km/h (the figure's axes), acceleration in m/s²,
/// inertia in kg·m²; torque in N·m.
pub fn torque_vs_speed(
    vehicle: &Vehicle,
    gearbox: &Gearbox,
    motor_inertia_kgm2: f64,
    grades_pct: &[f64],
    accel_m_s2: f64,
    max_speed_kmh: f64,
    step_kmh: f64,
) -> Result<Vec<SpeedTorqueCurve>, PhysicsError> {
    let speeds_kmh = grid("speed_kmh", max_speed_kmh, step_kmh)?;
    grades_pct
        .iter()
        .map(|&grade_pct| {
            valid::finite("grade_pct", grade_pct)?;
            let grade_rad = grade_pct_to_rad(grade_pct);
            let points = speeds_kmh
                .iter()
                .map(|&speed_kmh| {
                    let torque_nm = required_motor_torque_nm(
                        vehicle,
                        gearbox,
                        motor_inertia_kgm2,
                        kmh_to_m_s(speed_kmh),
                        grade_rad,
                        accel_m_s2,
                    )?;
                    Ok(SpeedTorquePoint {
                        speed_kmh,
                        torque_nm,
                    })
                })
                .collect::<Result<Vec<_>, PhysicsError>>()?;
            Ok(SpeedTorqueCurve { grade_pct, points })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_includes_both_ends() {
        let g = grid("x", 30.0, 0.1).unwrap();
        assert_eq!(g.len(), 301);
        assert!((g[300] - 30.0).abs() < 1e-12);
        let g = grid("x", 1.0, 0.3).unwrap();
        assert_eq!(g.len(), 5);
        assert!((g[4] - 1.0).abs() < 1e-15);
        assert!(grid("x", 1.0, 0.0).is_err());
        assert!(grid("x", 1.0, 1e-9).is_err());
        assert!(grid("x", -1.0, 0.1).is_err());
    }

    #[test]
    fn rotor_inertia_bypasses_the_gearbox_loss() {
        // Flat, no drag or rolling: T = (m + J_w/r²)·a·r/(i·η) + J_m·i·a/r exactly.
        let v = Vehicle {
            c_rr: 0.0,
            c_d: 0.0,
            ..Vehicle::paper_sweeper()
        };
        let g = Gearbox::paper_sweeper();
        let r = v.wheel_radius_m;
        let t = required_motor_torque_nm(&v, &g, 0.0922, 3.0, 0.0, 1.0).unwrap();
        let expected =
            (v.mass_kg + v.wheels_inertia_kgm2 / (r * r)) * r / (10.0 * 0.95) + 0.0922 * 10.0 / r;
        assert!((t - expected).abs() < 1e-9, "{t} vs {expected}");
    }
}
