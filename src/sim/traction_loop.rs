//! The closed-loop traction drive of section 2.2 of the paper (Figs. 3–4): the sweeper driven
//! along a road profile by a speed-controlled motor with a torque limit, regeneration and
//! friction brakes.
//!
//! *Model.* State x = [v, T, z]: vehicle speed v in m/s, motor torque T in N·m and the PI
//! integral state z in N·m (motor-shaft torque units).
//!
//! - Eq. (1) of the paper with the equivalent mass ([`equivalent_mass_kg`]):
//!   m_eq·dv/dt = F_t(T) − F_b − c_rr·m·g·cos α·s(v) − ½·ρ·A·c_d·v·|v| − m·g·sin α,
//!   with F_t the traction force of eq. (2) extended to regeneration
//!   ([`traction_force_n`](crate::traction::traction_force_n): T·i·η/r motoring,
//!   T·i/(η·r) regenerating) and F_b the friction-brake force (below);
//! - PI speed control of v with back-calculation anti-windup: the total torque demand is
//!   u = K_p·(v_ref − v) + z (N·m at the motor shaft);
//! - the torque command is u clamped to the peak envelope at the present motor speed,
//!   T* = clamp(u, ±T_pk(ω)), ω = v·i/r, in both directions (motoring and regenerating);
//! - the motor with its inner current loop as one dominant time constant,
//!   τ·dT/dt = T* − T ([`FirstOrderLag`]); the torque the shaft gets is the lag's state
//!   clamped to the envelope at the present speed, clamp(T, −T_r(ω), T_pk(ω)) (the inverter's
//!   current limit acts on the actual current: where the envelope falls faster than the lag
//!   follows, or an integrator step overshoots a saturated command, the shaft torque still
//!   never leaves the envelope).
//!
//! *Top speed.* The envelope's torque falls from T_pk(ω_max) to 0 above ω_max, so a drive
//! whose top speed is below the reference slides along ω = ω_max: the loop is integrated as
//! a hybrid system there, with the sliding motion (Filippov) in its own mode and the
//! engagement and release located as events (`speed_limit`; the torque is then the one
//! that holds the top speed).
//!
//! *Brake model.* When the demand asks for more braking than the envelope allows
//! (u < −T_pk(ω)), friction brakes supply the rest: F_b = min(F_t-equivalent of the surplus,
//! F_b,max)·s(v), where the surplus −T_pk − u is converted to a wheel force as a regenerating
//! torque would be (÷η, eq. (2)), so the total retarding force is what the controller asked
//! for. Brakes act without lag (they only top up the motor) and are blended: the motor
//! always regenerates as much as its envelope allows first. The anti-windup acts on the
//! command actually applied (motor command plus brake, in shaft-torque units), so it winds
//! back only while the motor is saturated forwards or the brakes are at F_b,max. Their
//! energy ∫F_b·v dt is accounted separately ([`TractionEnergy::brake_j`]).
//!
//! *Regeneration and adhesion.* The motor regenerates through the driven axle only, so its
//! braking force is capped by the axle's adhesion, F_r ≤ F_r,max·cos α
//! ([`TractionLoopParams::max_regen_force_n`], μ·s·m·g from `[drive.adhesion]`; ∞ without):
//! the regenerating torque limit is min(T_pk(ω), F_r,max·cos α·η·r/i), and the friction brakes
//! (on every wheel) take the rest as above.
//!
//! *Standstill.* The rolling-resistance and brake forces carry the regularised sign
//! s(v) = clamp(v/v_ε, −1, 1) (v_ε = [`TractionLoopParams::standstill_speed_m_s`], default
//! 0.01 m/s) instead of sgn(v): near rest they act like stiff viscous damping, so they never
//! push a stopped vehicle backwards (with sgn(0) = +1, as
//! [`road_load`](fn@crate::traction::road_load) takes for sizing, the rolling force would
//! accelerate a vehicle at rest in reverse). For |v| ≥ v_ε the
//! terms are exactly eq. (1)'s. Holding the vehicle at rest on a slope is the motor's job.
//!
//! *Assumptions.* Material point, no slip; constant gearbox efficiency by the sign of the
//! torque (forward driving, as for eq. (2)); the rotor inertia enters through m_eq (as in
//! [`equivalent_mass_kg`], η does not act on it); the envelope limit is symmetric in the
//! torque sign; ideal speed measurement; electrical losses are not modelled here (shaft and
//! wheel energies only).
//!
//! *Units.* SI inside; km/h, min⁻¹ and kW only in [`TractionTraceRow`].

use crate::valid;
use serde::Serialize;

use super::accumulators::{AccumulatorSettings, Accumulators, OutputSample, RunSummary};
use super::control::{FirstOrderLag, PiController, PiGains};
use super::engine::{
    IntegrationStats, LoadCycle, RunSpan, StepSample, System, Tolerance, integrate,
};
use super::integrator::{Integrator, Ros34Pw2};
use super::road_profile::{RoadPoint, RoadProfile};
use super::{SimError, default_step_s};
use speed_limit::Mode;

mod propagator;
mod speed_limit;
use crate::catalog::Motor;
use crate::envelope::Envelope;
use crate::traction::{
    ForceMap, Gearbox, RoadAngle, RoadLoadModel, Vehicle, equivalent_mass_kg,
    motor_torque_for_force_nm,
};
use crate::units::{m_s_to_kmh, rad_s_to_rpm, w_to_kw};

/// Tuning and modelling choices of a traction loop that a motor catalog does not give.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TractionLoopSettings {
    /// Current-loop time constant τ, s (> 0). Default 10 ms (not in the paper; the same as
    /// the fan loop's).
    pub lag_s: f64,
    /// Symmetric-optimum ratio a = 1/(ω_c·τ) (> 1): the speed-loop crossover is
    /// ω_c = 1/(a·τ). Default 4 (62° phase margin, ω_c = 25 rad/s at τ = 10 ms).
    pub so_ratio: f64,
    /// Back-calculation anti-windup on. Default `true`.
    pub anti_windup: bool,
    /// Largest friction-brake force at the wheels, N (≥ 0, may be ∞). `None`: the tyre–road
    /// adhesion limit 0.8·m·g (dry asphalt).
    pub max_brake_force_n: Option<f64>,
    /// Largest regenerating force the driven axle transmits on the flat, N (≥ 0, may be ∞):
    /// μ·s·m·g with tyre–road friction μ and driven-axle load share s. `None`: no adhesion
    /// limit on regeneration (the motor's envelope only).
    pub max_regen_force_n: Option<f64>,
    /// v_ε of the regularised sign at standstill, m/s (> 0). Default 0.01.
    pub standstill_speed_m_s: f64,
}

impl Default for TractionLoopSettings {
    fn default() -> Self {
        TractionLoopSettings {
            lag_s: FirstOrderLag::default().tau_s,
            so_ratio: 4.0,
            anti_windup: true,
            max_brake_force_n: None,
            max_regen_force_n: None,
            standstill_speed_m_s: 0.01,
        }
    }
}

/// Everything that defines a traction closed-loop run (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TractionLoopParams {
    /// The vehicle (mass, resistances, wheel radius and inertia).
    pub vehicle: Vehicle,
    /// The gearbox between motor and wheels.
    pub gearbox: Gearbox,
    /// Motor rotor inertia (plus anything on the motor side), kg·m².
    pub motor_inertia_kgm2: f64,
    /// The torque limit: the motor's peak envelope (applied to both torque signs).
    pub torque_limit: Envelope,
    /// Continuous torque for "time above continuous torque", N·m (> 0, may be ∞).
    pub cont_torque_nm: f64,
    /// The torque lag (inner current loop), τ.
    pub lag: FirstOrderLag,
    /// The PI speed controller (gains in N·m per m/s and N·m per m).
    pub controller: PiController,
    /// Largest friction-brake force at the wheels, N (≥ 0, may be ∞).
    pub max_brake_force_n: f64,
    /// Largest regenerating force at the driven wheels on the flat, N (≥ 0, may be ∞); on a
    /// grade α it is this times cos α (see the module doc).
    pub max_regen_force_n: f64,
    /// v_ε of the regularised sign at standstill, m/s (> 0).
    pub standstill_speed_m_s: f64,
}

impl TractionLoopParams {
    /// The speed-loop plant "inertia" J_v = m_eq·r/(i·η), N·m per (m/s²): the motor torque
    /// that accelerates the vehicle at 1 m/s² (eq. (1)–(2) with the equivalent mass, motoring
    /// side). It is the equivalent mass referred to the motor shaft, J_eq = m_eq·r²/i²
    /// (kg·m²), divided by η and expressed per m/s of road speed (J_v = J_eq·(i/r)/η).
    ///
    /// # Errors
    /// [`SimError::Invalid`] for an invalid vehicle, gearbox or inertia.
    pub fn plant_inertia(
        vehicle: &Vehicle,
        gearbox: &Gearbox,
        motor_inertia_kgm2: f64,
    ) -> Result<f64, SimError> {
        let m_eq = equivalent_mass_kg(vehicle, gearbox, motor_inertia_kgm2)?;
        Ok(m_eq * vehicle.wheel_radius_m / (gearbox.ratio * gearbox.efficiency))
    }

    /// The tuning rule: [`PiGains::symmetric_optimum`] for the plant
    /// v(s)/T(s) = 1/(J_v·s·(1 + τ·s)) with J_v from [`TractionLoopParams::plant_inertia`]
    /// and ω_c = 1/(a·τ): K_p = J_v·ω_c (N·m per m/s), T_i = a²·τ, K_i = K_p/T_i, tracking
    /// time T_t = T_i.
    ///
    /// *Assumptions.* Road-load damping (d(aero + rolling)/dv, about 10 N per m/s at
    /// 5 km/h) is negligible next to the controller; the regenerating side has a plant gain
    /// 1/η² higher (a slightly higher crossover, still within the margin).
    ///
    /// # Errors
    /// [`SimError::Invalid`] for bad inputs or a ≤ 1.
    pub fn tune(
        vehicle: &Vehicle,
        gearbox: &Gearbox,
        motor_inertia_kgm2: f64,
        lag_s: f64,
        so_ratio: f64,
    ) -> Result<PiGains, SimError> {
        valid::positive("lag_s", lag_s)?;
        if !(so_ratio.is_finite() && so_ratio > 1.0) {
            return Err(SimError::invalid(
                "so_ratio",
                so_ratio,
                "a finite ratio a = 1/(w_c tau) > 1",
            ));
        }
        let j_v = Self::plant_inertia(vehicle, gearbox, motor_inertia_kgm2)?;
        PiGains::symmetric_optimum(j_v, lag_s, 1.0 / (so_ratio * lag_s))
    }

    /// The loop for `motor` in `vehicle` through `gearbox`: the peak envelope as the torque
    /// limit, the continuous torque for the accumulators, the rotor inertia in m_eq, and the
    /// PI tuned by [`TractionLoopParams::tune`] with `settings`.
    ///
    /// # Errors
    /// [`SimError::Invalid`] naming the first bad input.
    pub fn from_motor(
        motor: &Motor,
        vehicle: Vehicle,
        gearbox: Gearbox,
        settings: &TractionLoopSettings,
    ) -> Result<TractionLoopParams, SimError> {
        let gains = Self::tune(
            &vehicle,
            &gearbox,
            motor.rotor_inertia_kgm2,
            settings.lag_s,
            settings.so_ratio,
        )?;
        let p = TractionLoopParams {
            vehicle,
            gearbox,
            motor_inertia_kgm2: motor.rotor_inertia_kgm2,
            torque_limit: motor.peak_envelope(),
            cont_torque_nm: motor.cont_torque_nm,
            lag: FirstOrderLag {
                tau_s: settings.lag_s,
            },
            controller: PiController {
                gains,
                anti_windup: settings.anti_windup,
            },
            max_brake_force_n: settings
                .max_brake_force_n
                .unwrap_or(0.8 * vehicle.weight_n()),
            max_regen_force_n: settings.max_regen_force_n.unwrap_or(f64::INFINITY),
            standstill_speed_m_s: settings.standstill_speed_m_s,
        };
        p.validate()?;
        Ok(p)
    }

    /// Check every field.
    ///
    /// # Errors
    /// [`SimError::Invalid`] naming the first bad field.
    pub fn validate(&self) -> Result<(), SimError> {
        equivalent_mass_kg(&self.vehicle, &self.gearbox, self.motor_inertia_kgm2)?;
        let e = &self.torque_limit;
        valid::positive("torque_limit torque_nm", e.torque_nm)?;
        valid::positive("torque_limit corner_speed_rad_s", e.corner_speed_rad_s)?;
        valid::positive("torque_limit max_speed_rad_s", e.max_speed_rad_s)?;
        if self.cont_torque_nm.is_nan() || self.cont_torque_nm <= 0.0 {
            return Err(SimError::invalid(
                "cont_torque_nm",
                self.cont_torque_nm,
                "a number > 0 (may be infinite)",
            ));
        }
        valid::positive("lag tau_s", self.lag.tau_s)?;
        self.controller.gains.validate()?;
        if self.max_brake_force_n.is_nan() || self.max_brake_force_n < 0.0 {
            return Err(SimError::invalid(
                "max_brake_force_n",
                self.max_brake_force_n,
                "a number >= 0 (may be infinite)",
            ));
        }
        if self.max_regen_force_n.is_nan() || self.max_regen_force_n < 0.0 {
            return Err(SimError::invalid(
                "max_regen_force_n",
                self.max_regen_force_n,
                "a number >= 0 (may be infinite)",
            ));
        }
        valid::positive("standstill_speed_m_s", self.standstill_speed_m_s)?;
        Ok(())
    }

    /// τ_min = min(τ, J_v/K_p, T_t): the current-loop lag, the inverse speed-loop crossover
    /// and the anti-windup tracking time, s (the vehicle's own road-load time constant,
    /// m_eq/(dF/dv) ≈ 500 s, is far slower). Infinite J_v (bad vehicle) gives τ.
    pub fn fastest_time_constant_s(&self) -> f64 {
        let j_v = Self::plant_inertia(&self.vehicle, &self.gearbox, self.motor_inertia_kgm2)
            .unwrap_or(f64::INFINITY);
        self.lag
            .tau_s
            .min(j_v / self.controller.gains.kp)
            .min(self.controller.gains.tracking_time_s)
    }

    /// The default (fixed, or first adaptive) step h = τ_min/5, s ([`default_step_s`]).
    pub fn default_step_s(&self) -> f64 {
        default_step_s(self.fastest_time_constant_s())
    }
}

/// The traction plant with its controller and brakes, as a [`System`] over [v, T, z].
struct TractionSystem {
    /// Eq. (1) road-load terms ([`road_load`](fn@crate::traction::road_load)'s body).
    road: RoadLoadModel,
    /// Eq. (2) with regeneration ([`crate::traction::traction_force_n`]'s body).
    force: ForceMap,
    inv_m_eq: f64,
    /// ω = v·(i/r).
    shaft_per_speed: f64,
    inv_tau: f64,
    inv_tracking: f64,
    inv_standstill: f64,
    controller: PiController,
    limit: Envelope,
    max_brake_force_n: f64,
    /// The adhesion cap of the regenerating torque on the flat, F_r,max·η·r/i, N·m (may be ∞).
    regen_cap_nm: f64,
    /// The envelope's top speed ω_max, rad/s, and its torque there (from below), N·m.
    w_max: f64,
    lim_top: f64,
    /// The speed-limit mode of the present step ([`speed_limit`]).
    mode: std::cell::Cell<Mode>,
}

/// Everything observable at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TractionOutputs {
    sample: OutputSample,
    speed_m_s: f64,
    torque_cmd_nm: f64,
    /// Traction force F_t(T) at the wheels, N.
    wheel_force_n: f64,
    /// Friction-brake force magnitude, N (≥ 0).
    brake_force_n: f64,
    /// dv/dt, m/s².
    accel_m_s2: f64,
    /// dz/dt, N·m/s.
    integral_rate: f64,
    /// The regularised sign s(v).
    direction: f64,
}

impl TractionSystem {
    /// The outputs in the present step's mode: the model's own right-hand side, or the
    /// sliding motion on the top speed ([`speed_limit`]).
    #[inline(always)]
    fn outputs(&self, t_s: f64, x: &[f64; 3], u: &RoadPoint) -> TractionOutputs {
        match self.mode.get() {
            Mode::Free { above: false, .. } => {
                let w = x[0] * self.shaft_per_speed;
                self.outputs_at(t_s, x, u, self.limit.torque_at(w.min(self.w_max)))
            }
            Mode::Free { above: true, .. } => self.outputs_at(t_s, x, u, 0.0),
            Mode::Sliding => self.sliding_outputs(t_s, x, u),
        }
    }

    /// The outputs with the envelope's torque at the present speed taken as `lim`, N·m.
    #[inline(always)]
    fn outputs_at(&self, t_s: f64, x: &[f64; 3], u: &RoadPoint, lim: f64) -> TractionOutputs {
        self.outputs_on(t_s, x, u, lim, RoadAngle::from_grade_pct(u.grade_pct))
    }

    /// [`TractionSystem::outputs_at`] with the road's angle under `u` given (the exact
    /// propagator has it from its grade term).
    #[inline(always)]
    fn outputs_on(
        &self,
        t_s: f64,
        x: &[f64; 3],
        u: &RoadPoint,
        lim: f64,
        angle: RoadAngle,
    ) -> TractionOutputs {
        let (v, torque, z) = (x[0], x[1], x[2]);
        let e = u.speed_m_s - v;
        let w = v * self.shaft_per_speed;
        // Regeneration: the envelope or the driven axle's adhesion, whichever is lower.
        let lim_r = lim.min(self.regen_cap_nm * angle.cos);
        let g = self.controller.gains;
        let demand = g.kp * e + z;
        let cmd = valid::limit(demand, -lim_r, lim);
        // Friction brakes take the braking demand beyond the regenerating limit, converted to
        // a wheel force as a regenerating torque would be (eq. (2), ÷η).
        let surplus_nm = -lim_r - demand;
        let (brake_n, applied) = if surplus_nm > 0.0 {
            let wanted_n = -self.force.force_n(-surplus_nm);
            if wanted_n > self.max_brake_force_n {
                // Brakes at their limit: the applied demand is the motor's plus F_b,max in
                // shaft-torque terms.
                let b = self.max_brake_force_n;
                (b, cmd - surplus_nm * (b / wanted_n))
            } else {
                (wanted_n, demand)
            }
        } else {
            (0.0, cmd)
        };
        let direction = (v * self.inv_standstill).clamp(-1.0, 1.0);
        let load = self.road.at(v, angle, 0.0, direction);
        // The shaft torque: the lag's state within the envelope (module doc).
        let shaft_nm = valid::limit(torque, -lim_r, lim);
        let wheel_force_n = self.force.force_n(shaft_nm);
        // Eq. (1) of the paper with the equivalent mass and the brake force.
        let accel = (wheel_force_n - brake_n * direction - load.total_n()) * self.inv_m_eq;
        let integral_rate = if self.controller.anti_windup {
            g.ki * e + (applied - demand) * self.inv_tracking
        } else {
            g.ki * e
        };
        TractionOutputs {
            sample: OutputSample {
                t_s,
                torque_nm: shaft_nm,
                shaft_speed_rad_s: w,
                speed_error: e,
                at_limit: demand > lim || demand < -lim_r,
            },
            speed_m_s: v,
            torque_cmd_nm: cmd,
            wheel_force_n,
            brake_force_n: brake_n,
            accel_m_s2: accel,
            integral_rate,
            direction,
        }
    }
}

impl System<3> for TractionSystem {
    type Input = RoadPoint;

    #[inline]
    fn derivative(&self, t_s: f64, x: &[f64; 3], u: &RoadPoint) -> [f64; 3] {
        let o = self.outputs(t_s, x, u);
        [
            o.accel_m_s2,
            // The lag rate of `FirstOrderLag::rate`, with the division hoisted.
            (o.torque_cmd_nm - x[1]) * self.inv_tau,
            o.integral_rate,
        ]
    }

    /// ∂f/∂x of [`TractionSystem::outputs`], branch by branch (clamp side, brake active or at
    /// its limit, constant-power envelope, regularised sign); one-sided at the kinks.
    #[inline]
    fn jacobian(&self, _t_s: f64, x: &[f64; 3], u: &RoadPoint) -> Option<[[f64; 3]; 3]> {
        if !matches!(self.mode.get(), Mode::Free { above: false, .. }) {
            // The sliding motion's convex weight depends on the state, and above the top
            // speed the envelope is continued as 0: finite differences for these rare steps.
            return None;
        }
        let (v, torque, z) = (x[0], x[1], x[2]);
        let e = u.speed_m_s - v;
        let Limits {
            lim,
            dlim_dv,
            lim_r,
            dlim_r_dv,
        } = self.limits(v, u);
        let g = self.controller.gains;
        let demand = g.kp * e + z;
        // Partial derivatives as (∂/∂v, ∂/∂z); nothing but the lag and the force depend on T.
        let d_demand = (-g.kp, 1.0);
        let d_cmd = if demand > lim {
            (dlim_dv, 0.0)
        } else if demand < -lim_r {
            (-dlim_r_dv, 0.0)
        } else {
            d_demand
        };
        let surplus_nm = -lim_r - demand;
        let (brake_n, d_brake, d_applied) = if surplus_nm > 0.0 {
            let k_r = self.force.slope(-1.0);
            let wanted_n = surplus_nm * k_r;
            if wanted_n > self.max_brake_force_n {
                (self.max_brake_force_n, (0.0, 0.0), d_cmd)
            } else {
                (wanted_n, ((g.kp - dlim_r_dv) * k_r, -k_r), d_demand)
            }
        } else {
            (0.0, (0.0, 0.0), d_cmd)
        };
        let r = v * self.inv_standstill;
        let (direction, d_dir) = if r.abs() < 1.0 {
            (r, self.inv_standstill)
        } else {
            (r.signum(), 0.0)
        };
        let d_load = self
            .road
            .speed_slope(v, RoadAngle::from_grade_pct(u.grade_pct), d_dir);
        let m = self.inv_m_eq;
        // The shaft torque clamp(T, −T_r, T_pk): ∂/∂T inside, the limit's ∂/∂v outside.
        let (d_shaft_dv, d_shaft_dt, shaft_nm) = if torque > lim {
            (dlim_dv, 0.0, lim)
        } else if torque < -lim_r {
            (-dlim_r_dv, 0.0, -lim_r)
        } else {
            (0.0, 1.0, torque)
        };
        let k_f = self.force.slope(shaft_nm);
        let aw = if self.controller.anti_windup {
            self.inv_tracking
        } else {
            0.0
        };
        Some([
            [
                (k_f * d_shaft_dv - (d_brake.0 * direction + brake_n * d_dir + d_load)) * m,
                k_f * d_shaft_dt * m,
                -d_brake.1 * direction * m,
            ],
            [
                d_cmd.0 * self.inv_tau,
                -self.inv_tau,
                d_cmd.1 * self.inv_tau,
            ],
            [
                -g.ki + aw * (d_applied.0 - d_demand.0),
                0.0,
                aw * (d_applied.1 - d_demand.1),
            ],
        ])
    }

    #[inline]
    fn begin_step(&self, t_s: f64, x: &[f64; 3], u: &RoadPoint) {
        self.mode.set(self.select_mode(t_s, x, u));
    }

    #[inline]
    fn event(&self, t_s: f64, x: &[f64; 3], u: &RoadPoint) -> f64 {
        self.switching(t_s, x, u)
    }
}

/// The torque limits at one state and their speed slopes (for the Jacobian).
struct Limits {
    /// Motoring limit T_pk(ω), N·m, and ∂T_pk/∂v.
    lim: f64,
    dlim_dv: f64,
    /// Regenerating limit min(T_pk(ω), cap·cos α), N·m, and its ∂/∂v.
    lim_r: f64,
    dlim_r_dv: f64,
}

impl TractionSystem {
    /// The limits at speed `v` on the grade of `u`.
    #[inline]
    fn limits(&self, v: f64, u: &RoadPoint) -> Limits {
        let w = v * self.shaft_per_speed;
        let lim = self.limit.torque_at(w);
        // Constant-power part: T_pk = P/|ω|, so dT_pk/dω = −T_pk/ω.
        let dlim_dv = if lim > 0.0 && w.abs() > self.limit.corner_speed_rad_s {
            -lim / w * self.shaft_per_speed
        } else {
            0.0
        };
        let cap = self.regen_cap_nm * RoadAngle::from_grade_pct(u.grade_pct).cos;
        let (lim_r, dlim_r_dv) = if lim <= cap {
            (lim, dlim_dv)
        } else {
            (cap, 0.0)
        };
        Limits {
            lim,
            dlim_dv,
            lim_r,
            dlim_r_dv,
        }
    }
}

/// Default error tolerance of an adaptive traction run: rel = 1e-3, abs = 1e-3 (m/s, N·m),
/// largest step 1 s.
///
/// *Why so loose a local tolerance is enough.* The loop is strongly contracting (slowest
/// closed-loop pole ≈ −9.5 s⁻¹ at the default tuning), so local errors do not accumulate;
/// on six 1-hour Table 2 missions (seeds 0–5) peak torque, RMS torque and shaft and wheel
/// energy differ from a 1 ms RK4 run by at most 1.6e-5 (relative), against the 1e-3 the
/// accuracy rule allows (tested on 600 s in `tests/sim_traction.rs`). Time above the
/// continuous torque is an indicator integral resolved to a fraction of a step: within
/// 1e-3 there.
pub const TRACTION_TOLERANCE: Tolerance = Tolerance {
    rel: 1e-3,
    abs: 1e-3,
    max_step_s: 1.0,
};

/// Default settle time before the largest speed error is taken, s (the 0 → 5 km/h start of
/// the paper's case settles well within it).
pub const DEFAULT_SETTLE_S: f64 = 5.0;

/// Options of a traction run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TractionRunOptions {
    /// Nominal step (fixed-step integrators) or first step (adaptive), s.
    /// `None`: [`TractionLoopParams::default_step_s`].
    pub step_s: Option<f64>,
    /// Adaptive steps to this tolerance (used by adaptive integrators only). Default
    /// `Some(TRACTION_TOLERANCE)`; `None`: fixed steps.
    pub adaptive: Option<Tolerance>,
    /// Keep a full trace (one row per step end, plus the start).
    pub keep_trace: bool,
    /// Statistics from this time on, s (`None`: the profile's start).
    pub window_from_s: Option<f64>,
    /// Largest speed error from this time on, s (`None`: start + [`DEFAULT_SETTLE_S`]).
    pub settle_s: Option<f64>,
    /// Speed at the start, m/s (≥ 0; `None`: 0, from rest). The drive starts holding the
    /// vehicle: T = z = the static torque for the road load at that speed and grade
    /// (clamped to the envelope), as if released from the parking brake with the drive
    /// energised.
    pub initial_speed_m_s: Option<f64>,
}

impl Default for TractionRunOptions {
    fn default() -> Self {
        TractionRunOptions {
            step_s: None,
            adaptive: Some(TRACTION_TOLERANCE),
            keep_trace: false,
            window_from_s: None,
            settle_s: None,
            initial_speed_m_s: None,
        }
    }
}

/// Energies of a traction run over the statistics window, J.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TractionEnergy {
    /// Wheel energy while driving, ∫ max(F_t·v, 0) dt (≥ 0).
    pub wheel_motoring_j: f64,
    /// Wheel energy while regenerating, ∫ min(F_t·v, 0) dt (≤ 0).
    pub wheel_regen_j: f64,
    /// Energy dissipated by the friction brakes, ∫ F_b·|v| dt (≥ 0).
    pub brake_j: f64,
}

impl TractionEnergy {
    /// Net wheel energy from the motor, ∫ F_t·v dt.
    pub fn wheel_net_j(&self) -> f64 {
        self.wheel_motoring_j + self.wheel_regen_j
    }
}

/// One trace row (the CSV columns, units in the names).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TractionTraceRow {
    /// Time, s.
    pub time_s: f64,
    /// Road grade, %.
    pub grade_pct: f64,
    /// Speed reference, km/h.
    pub speed_ref_kmh: f64,
    /// Vehicle speed, km/h.
    pub speed_kmh: f64,
    /// Motor speed, min⁻¹.
    pub motor_speed_rpm: f64,
    /// Clamped torque command T*, N·m.
    pub torque_cmd_nm: f64,
    /// Motor torque, N·m.
    pub torque_nm: f64,
    /// Shaft power T·ω, kW.
    pub power_kw: f64,
}

/// The result of a traction run.
#[derive(Debug, Clone, PartialEq)]
pub struct TractionRun {
    /// Statistics over the window (speed error in m/s, shaft energies in J).
    pub summary: RunSummary,
    /// Wheel and brake energies over the window.
    pub energy: TractionEnergy,
    /// Largest friction-brake force, N.
    pub peak_brake_force_n: f64,
    /// Start and end time of the run, s.
    pub span_s: (f64, f64),
    /// Nominal (or first) step used, s.
    pub step_s: f64,
    /// Accepted steps.
    pub steps: u64,
    /// Steps rejected by the adaptive error control (0 for fixed steps).
    pub rejected_steps: u64,
    /// Final state [v m/s, T N·m, z N·m].
    pub final_state: [f64; 3],
    /// The trace, if asked for.
    pub trace: Option<Vec<TractionTraceRow>>,
}

fn trace_row(o: &TractionOutputs, u: &RoadPoint) -> TractionTraceRow {
    TractionTraceRow {
        time_s: o.sample.t_s,
        grade_pct: u.grade_pct,
        speed_ref_kmh: m_s_to_kmh(u.speed_m_s),
        speed_kmh: m_s_to_kmh(o.speed_m_s),
        motor_speed_rpm: rad_s_to_rpm(o.sample.shaft_speed_rad_s),
        torque_cmd_nm: o.torque_cmd_nm,
        torque_nm: o.sample.torque_nm,
        power_kw: w_to_kw(o.sample.torque_nm * o.sample.shaft_speed_rad_s),
    }
}

#[inline(always)]
fn simpson(h: f64, a: f64, m: f64, b: f64) -> f64 {
    h / 6.0 * (a + 4.0 * m + b)
}

/// Run the traction closed loop the default way: the exact piecewise-linear propagator (the
/// private `sim::traction_loop::propagator`: the closed loop's exact solution between the
/// profile's breakpoints wherever it is linear), with [`Ros34Pw2`] adaptive to `options.adaptive` (by default
/// [`TRACTION_TOLERANCE`]) wherever it is not (start-up, limits, speed ramps). With
/// `options.adaptive = None` this is [`run_traction_with`] with fixed [`Ros34Pw2`] steps.
///
/// # Errors
/// As [`run_traction_with`].
pub fn run_traction(
    params: &TractionLoopParams,
    profile: &RoadProfile,
    options: &TractionRunOptions,
) -> Result<TractionRun, SimError> {
    if options.adaptive.is_none() {
        return run_traction_with(params, profile, options, &Ros34Pw2);
    }
    let mut run = Run::new(params, profile, options)?;
    let stats = propagator::propagate(&mut run, options)?;
    run.finish(stats)
}

/// Run the traction closed loop (see the module doc) over `profile` with the given
/// integrator, from the profile's first point to its last: every step by `integrator` (the
/// reference of [`run_traction`]'s propagator).
///
/// Constant memory and no heap allocation in the step loop unless a trace is kept (the
/// profile is cloned once for its cursor).
///
/// # Errors
/// [`SimError::Invalid`] for bad parameters, options or an empty profile;
/// [`SimError::Diverged`] if the state becomes non-finite, the adaptive step collapses, or
/// the speed leaves the physical range (|v| above ten times the larger of the highest
/// reference and the motor's top speed referred to the road).
pub fn run_traction_with<I: Integrator>(
    params: &TractionLoopParams,
    profile: &RoadProfile,
    options: &TractionRunOptions,
    integrator: &I,
) -> Result<TractionRun, SimError> {
    let mut run = Run::new(params, profile, options)?;
    let stops = [run.w.from_s];
    let span = RunSpan {
        t_start_s: run.w.t0,
        t_end_s: run.w.t_end,
        step_s: run.w.step_s,
        stops_s: if run.w.from_s > run.w.t0 { &stops } else { &[] },
        adaptive: options.adaptive,
    };
    let (system, tally) = (&run.system, &mut run.tally);
    let stats = integrate(system, &mut run.road, integrator, run.x0, &span, |s| {
        tally.on_step(system, s)
    })?;
    run.finish(stats)
}

/// One traction run being driven: its window, plant, road cursor, start state and tally.
struct Run {
    w: TractionWindow,
    system: TractionSystem,
    road: RoadProfile,
    x0: [f64; 3],
    tally: TractionTally,
}

impl Run {
    /// The run of `params` over `profile` with `options`, checked, before its first step.
    fn new(
        params: &TractionLoopParams,
        profile: &RoadProfile,
        options: &TractionRunOptions,
    ) -> Result<Run, SimError> {
        params.validate()?;
        let w = TractionWindow::new(params, profile, options)?;
        let system = TractionSystem::new(params)?;
        let mut road = profile.clone();
        let u0 = road.value_at(w.t0, false);
        let x0 = holding_state(&system, params, w.v0, &u0)?;
        let tally = TractionTally {
            from_s: w.from_s,
            v_bound: speed_bound(&system, params, profile),
            acc: Accumulators::new(AccumulatorSettings {
                from_s: w.from_s,
                settle_s: w.settle_s,
                cont_torque_nm: params.cont_torque_nm,
            }),
            energy: TractionEnergy::default(),
            peak_brake_force_n: 0.0f64,
            trace: start_trace(options, &w, &system, &x0, &u0),
            diverged_at: None,
            prev: None,
        };
        Ok(Run {
            w,
            system,
            road,
            x0,
            tally,
        })
    }

    /// The result, once the steps are taken.
    fn finish(self, stats: IntegrationStats<3>) -> Result<TractionRun, SimError> {
        if let Some((time_s, step_s)) = self.tally.diverged_at {
            return Err(SimError::Diverged { time_s, step_s });
        }
        Ok(TractionRun {
            summary: self.tally.acc.summary(),
            energy: self.tally.energy,
            peak_brake_force_n: self.tally.peak_brake_force_n,
            span_s: (self.w.t0, self.w.t_end),
            step_s: self.w.step_s,
            steps: stats.steps,
            rejected_steps: stats.rejected,
            final_state: stats.x_end,
            trace: self.tally.trace,
        })
    }
}

/// The time span, step, statistics window and start speed of a traction run, checked.
struct TractionWindow {
    /// Start of the run (the profile's first point), s.
    t0: f64,
    /// End of the run (the profile's last point), s.
    t_end: f64,
    /// Nominal (or first) step, s.
    step_s: f64,
    /// Start of the statistics window, s.
    from_s: f64,
    /// Largest speed error from this time on, s.
    settle_s: f64,
    /// Speed at the start, m/s.
    v0: f64,
}

impl TractionWindow {
    /// The span of `profile` and the options resolved against `params`' defaults, checked.
    fn new(
        params: &TractionLoopParams,
        profile: &RoadProfile,
        options: &TractionRunOptions,
    ) -> Result<Self, SimError> {
        let times = profile.times_s();
        let (t0, t_end) = match (times.first(), times.last()) {
            (Some(&a), Some(&b)) if b > a => (a, b),
            _ => {
                return Err(SimError::invalid(
                    "road profile length (points)",
                    times.len() as f64,
                    "a profile spanning a positive time",
                ));
            }
        };
        let step_s = options.step_s.unwrap_or_else(|| params.default_step_s());
        valid::positive("step_s", step_s)?;
        let from_s = options.window_from_s.unwrap_or(t0);
        if !(from_s.is_finite() && from_s >= t0 && from_s < t_end) {
            return Err(SimError::invalid(
                "window_from_s",
                from_s,
                "a time in [profile start, profile end) s",
            ));
        }
        let settle_s = options.settle_s.unwrap_or(t0 + DEFAULT_SETTLE_S);
        if settle_s.is_nan() {
            return Err(SimError::invalid("settle_s", settle_s, "a time, s"));
        }
        let v0 = options.initial_speed_m_s.unwrap_or(0.0);
        valid::non_negative("initial_speed_m_s", v0)?;
        Ok(TractionWindow {
            t0,
            t_end,
            step_s,
            from_s,
            settle_s,
            v0,
        })
    }
}

impl TractionSystem {
    /// The plant of `params`, with the divisions of the step loop hoisted out.
    fn new(params: &TractionLoopParams) -> Result<Self, SimError> {
        let veh = params.vehicle;
        let m_eq_kg = equivalent_mass_kg(&veh, &params.gearbox, params.motor_inertia_kgm2)?;
        Ok(TractionSystem {
            road: RoadLoadModel::new(&veh, m_eq_kg),
            force: ForceMap::new(&params.gearbox, veh.wheel_radius_m),
            inv_m_eq: 1.0 / m_eq_kg,
            shaft_per_speed: params.gearbox.ratio / veh.wheel_radius_m,
            inv_tau: 1.0 / params.lag.tau_s,
            inv_tracking: 1.0 / params.controller.gains.tracking_time_s,
            inv_standstill: 1.0 / params.standstill_speed_m_s,
            controller: params.controller,
            limit: params.torque_limit,
            max_brake_force_n: params.max_brake_force_n,
            regen_cap_nm: params.max_regen_force_n
                / ForceMap::new(&params.gearbox, veh.wheel_radius_m).slope(-1.0),
            w_max: params.torque_limit.max_speed_rad_s,
            lim_top: params
                .torque_limit
                .torque_at(params.torque_limit.max_speed_rad_s),
            mode: std::cell::Cell::new(Mode::FREE),
        })
    }
}

/// The start state [v0, T, z]: the drive holds the vehicle, T = z = the static torque
/// (inverse eq. (2)) of the road load at v0 with the loop's own regularised rolling sign.
fn holding_state(
    system: &TractionSystem,
    params: &TractionLoopParams,
    v0: f64,
    u0: &RoadPoint,
) -> Result<[f64; 3], SimError> {
    let hold_n = system
        .road
        .at(
            v0,
            RoadAngle::from_grade_pct(u0.grade_pct),
            0.0,
            (v0 * system.inv_standstill).clamp(-1.0, 1.0),
        )
        .total_n();
    let lim0 = params.torque_limit.torque_at(v0 * system.shaft_per_speed);
    let hold_nm = valid::limit(
        motor_torque_for_force_nm(hold_n, &params.gearbox, params.vehicle.wheel_radius_m)?,
        -lim0,
        lim0,
    );
    Ok([v0, hold_nm, hold_nm])
}

/// Divergence guard: a speed far beyond anything the drive can reach, m/s.
fn speed_bound(system: &TractionSystem, params: &TractionLoopParams, profile: &RoadProfile) -> f64 {
    let v_top = params.torque_limit.max_speed_rad_s / system.shaft_per_speed;
    let v_ref_max = profile.speeds_m_s().iter().fold(0.0f64, |a, &b| a.max(b));
    10.0 * v_top.max(v_ref_max).max(1.0)
}

/// The trace with its first row at the start, if `options` asks for one.
fn start_trace(
    options: &TractionRunOptions,
    w: &TractionWindow,
    system: &TractionSystem,
    x0: &[f64; 3],
    u0: &RoadPoint,
) -> Option<Vec<TractionTraceRow>> {
    if !options.keep_trace {
        return None;
    }
    // As in the fan loop: adaptive runs start small and grow.
    let n = match options.adaptive {
        Some(_) => 4096,
        None => ((w.t_end - w.t0) / w.step_s) as usize,
    };
    let mut v = Vec::with_capacity(n.saturating_add(16).min(1 << 22));
    v.push(trace_row(&system.outputs(w.t0, x0, u0), u0));
    Some(v)
}

/// What the step observer of a traction run gathers.
struct TractionTally {
    /// Start of the statistics window, s.
    from_s: f64,
    /// Divergence guard on |v|, m/s.
    v_bound: f64,
    /// Statistics of the shaft outputs.
    acc: Accumulators,
    /// Wheel and brake energies.
    energy: TractionEnergy,
    /// Largest friction-brake force, N.
    peak_brake_force_n: f64,
    /// The trace, if asked for.
    trace: Option<Vec<TractionTraceRow>>,
    /// End time and length of the first step that left the physical speed range.
    diverged_at: Option<(f64, f64)>,
    /// The end sample of one step is the start sample of the next unless the input jumped
    /// or the mode changed.
    prev: Option<(RoadPoint, Mode, TractionOutputs)>,
}

impl TractionTally {
    /// Take in one accepted step.
    #[inline]
    fn on_step(&mut self, system: &TractionSystem, s: &StepSample<3, RoadPoint>) {
        let om = system.outputs(s.tm_s, &s.xm, &s.um);
        let o1 = system.outputs(s.t1_s, &s.x1, &s.u1);
        self.on_step_with(system, s, (om, o1));
    }

    /// Take in one accepted step whose midpoint and end outputs `om`, `o1` are known (in the
    /// present mode).
    #[inline]
    fn on_step_with(
        &mut self,
        system: &TractionSystem,
        s: &StepSample<3, RoadPoint>,
        (om, o1): (TractionOutputs, TractionOutputs),
    ) {
        let mode = system.mode.get();
        let o0 = match self.prev.take() {
            Some((u, m, o)) if u == s.u0 && m == mode => o,
            _ => system.outputs(s.t0_s, &s.x0, &s.u0),
        };
        if s.tm_s >= self.from_s {
            self.add_window_step(s.t1_s - s.t0_s, &o0, &om, &o1);
        }
        if self.diverged_at.is_none() && s.x1[0].abs() > self.v_bound {
            self.diverged_at = Some((s.t1_s, s.t1_s - s.t0_s));
        }
        if let Some(tr) = self.trace.as_mut() {
            tr.push(trace_row(&o1, &s.u1));
        }
        self.prev = Some((s.u1, mode, o1));
    }

    /// Add a step of length `h` inside the window (outputs at start, midpoint and end) to the
    /// statistics, energies and peak brake force.
    #[inline]
    fn add_window_step(
        &mut self,
        h: f64,
        o0: &TractionOutputs,
        om: &TractionOutputs,
        o1: &TractionOutputs,
    ) {
        self.acc.add_step(&o0.sample, &om.sample, &o1.sample);
        let pw = |o: &TractionOutputs| o.wheel_force_n * o.speed_m_s;
        let pb = |o: &TractionOutputs| o.brake_force_n * o.direction * o.speed_m_s;
        let energy = &mut self.energy;
        energy.wheel_motoring_j += simpson(h, pw(o0).max(0.0), pw(om).max(0.0), pw(o1).max(0.0));
        energy.wheel_regen_j += simpson(h, pw(o0).min(0.0), pw(om).min(0.0), pw(o1).min(0.0));
        energy.brake_j += simpson(h, pb(o0), pb(om), pb(o1));
        self.peak_brake_force_n = self
            .peak_brake_force_n
            .max(o0.brake_force_n)
            .max(om.brake_force_n)
            .max(o1.brake_force_n);
    }
}

/// Write a traction trace as CSV with a header row (columns as in [`TractionTraceRow`]:
/// `time_s, grade_pct, speed_ref_kmh, speed_kmh, motor_speed_rpm, torque_cmd_nm, torque_nm,
/// power_kw`).
///
/// # Errors
/// [`SimError::Write`] if serialising or writing fails.
pub fn write_traction_trace_csv<W: std::io::Write>(
    rows: &[TractionTraceRow],
    writer: W,
) -> Result<(), SimError> {
    super::write_rows_csv(rows, writer)
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(super) fn system(
        max_brake_force_n: f64,
        regen_cap_nm: f64,
        anti_windup: bool,
    ) -> TractionSystem {
        let veh = Vehicle::paper_sweeper();
        let gbx = Gearbox::paper_sweeper();
        let m_eq = equivalent_mass_kg(&veh, &gbx, 0.0922).unwrap();
        let gains = TractionLoopParams::tune(&veh, &gbx, 0.0922, 0.01, 4.0).unwrap();
        TractionSystem {
            road: RoadLoadModel::new(&veh, m_eq),
            force: ForceMap::new(&gbx, veh.wheel_radius_m),
            inv_m_eq: 1.0 / m_eq,
            shaft_per_speed: gbx.ratio / veh.wheel_radius_m,
            inv_tau: 100.0,
            inv_tracking: 1.0 / gains.tracking_time_s,
            inv_standstill: 100.0,
            controller: PiController { gains, anti_windup },
            limit: Envelope {
                torque_nm: 500.0,
                corner_speed_rad_s: 400.0,
                max_speed_rad_s: 470.0,
            },
            max_brake_force_n,
            regen_cap_nm,
            w_max: 470.0,
            lim_top: 500.0 * 400.0 / 470.0,
            mode: std::cell::Cell::new(Mode::FREE),
        }
    }

    #[test]
    fn analytic_jacobian_matches_central_differences() {
        // States chosen off every kink: unsaturated, clamped high, clamped low with the
        // brakes active and at their limit, inside the standstill band, on the
        // constant-power part of the envelope, motoring and regenerating torque, and the
        // regenerating torque capped by adhesion (150 N·m·cos α) below and above the
        // constant-power envelope, and the lag's state outside the envelope.
        let u = RoadPoint {
            speed_m_s: 1.4,
            grade_pct: 12.0,
        };
        let cases = [
            ([1.39, 300.0, 310.0], 1e9, f64::INFINITY),
            ([0.004, 50.0, 40.0], 1e9, f64::INFINITY),
            ([1.0, 480.0, 450.0], 1e9, f64::INFINITY),
            ([3.0, -200.0, -400.0], 1e9, f64::INFINITY),
            ([3.0, -200.0, -400.0], 500.0, f64::INFINITY),
            ([13.0, 150.0, 100.0], 1e9, f64::INFINITY),
            ([13.0, -150.0, -5000.0], 1e9, f64::INFINITY),
            ([3.0, -100.0, -400.0], 1e9, 150.0),
            ([3.0, -100.0, -400.0], 500.0, 150.0),
            ([13.0, -150.0, -5000.0], 1e9, 150.0),
            ([3.0, -100.0, -120.0], 1e9, 150.0),
            // The lag's state above the falling constant-power envelope (shaft torque clamped).
            ([13.0, 480.0, 100.0], 1e9, f64::INFINITY),
            ([13.0, 480.0, 900.0], 1e9, f64::INFINITY),
        ];
        for aw in [true, false] {
            for (x, brake, cap) in cases {
                let s = system(brake, cap, aw);
                let j = s.jacobian(0.0, &x, &u).unwrap();
                for c in 0..3 {
                    let d = 1e-6 * x[c].abs().max(1e-3);
                    let (mut xp, mut xm) = (x, x);
                    xp[c] += d;
                    xm[c] -= d;
                    let fp = s.derivative(0.0, &xp, &u);
                    let fm = s.derivative(0.0, &xm, &u);
                    for r in 0..3 {
                        let fd = (fp[r] - fm[r]) / (2.0 * d);
                        // Relative agreement plus the round-off of the difference quotient.
                        let noise = 1e-13 * (fp[r].abs() + fm[r].abs()) / d;
                        let tol = 1e-5 * fd.abs().max(j[r][c].abs()) + noise;
                        assert!(
                            (fd - j[r][c]).abs() <= tol,
                            "x {x:?} brake {brake} cap {cap} aw {aw}: J[{r}][{c}] = {} vs {fd}",
                            j[r][c]
                        );
                    }
                }
            }
        }
    }
}
