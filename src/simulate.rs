//! Builds the closed-loop simulation of a study's drive: the study's physics, the chosen
//! motor's envelope and inertia, and the study's simulation settings, as the `sim` module's
//! parameter structs. Plain data in, plain data out; the CLI and the sweeps call these.

use crate::catalog::Motor;
use crate::reference::fan_inertia_kgm2;
use crate::sim::{FanLoopParams, FirstOrderLag, PiController, PiGains, SimError, TorqueLimit};
use crate::study::Study;

/// Errors of building or running a simulation.
#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    /// The simulation could not run (bad parameters, unreachable set-point, divergence).
    #[error("simulation: {0}")]
    Sim(#[from] SimError),
    /// A physics computation could not give a number.
    #[error("{0}")]
    Physics(#[from] crate::PhysicsError),
}

/// The fan closed loop of `study` at `set_point_rad_s` (default: the study's set-point).
///
/// With a catalog `motor`: its rotor inertia replaces the geometry's motor inertia (eq. 9) and
/// the torque command is limited by its peak envelope as well as by the study's acceleration
/// torque (`accel_torque_factor × k₁·ω_sp²`). Without one, the study's inertia and the
/// acceleration-torque limit alone (the paper's case). The PI is tuned by the symmetric
/// optimum with the study's current-loop time constant and fan speed-loop bandwidth.
pub fn fan_params(
    study: &Study,
    motor: Option<&Motor>,
    set_point_rad_s: Option<f64>,
) -> Result<FanLoopParams, SimulateError> {
    let f = &study.fan;
    let s = &study.simulation;
    let w_sp = set_point_rad_s.unwrap_or(f.set_point_rad_s);
    let inertia = fan_inertia_kgm2(f, motor.map(|m| m.rotor_inertia_kgm2))?;
    let gains = PiGains::symmetric_optimum(
        inertia,
        s.current_loop_time_constant_s,
        s.fan_speed_bandwidth_rad_s,
    )?;
    let mut torque_limit = TorqueLimit::from_accel_factor(&f.load, &f.duty, w_sp);
    torque_limit.envelope = motor.map(Motor::peak_envelope);
    let params = FanLoopParams {
        load: f.load,
        duty: f.duty,
        inertia_kgm2: inertia,
        speed_setpoint_rad_s: w_sp,
        lag: FirstOrderLag {
            tau_s: s.current_loop_time_constant_s,
        },
        controller: PiController {
            gains,
            anti_windup: true,
        },
        torque_limit,
        startup_s: None,
        periods: s.fan_periods,
    };
    params.validate()?;
    Ok(params)
}
