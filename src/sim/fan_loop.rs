//! The closed-loop centrifugal fan drive of section 3.3 of the paper.
//!
//! *Model.* State x = [ω, T, z]: fan (= motor) speed ω in rad/s, motor torque T in N·m and the
//! PI integral state z in N·m.
//!
//! - Eq. (7) of the paper with eq. (4) as the load: J·dω/dt = T − k(t)·ω·|ω|, with k = k₁
//!   while the damper is open and k = k₂ while it is closed (eq. (5));
//! - PI speed control with back-calculation anti-windup ([`PiController`]):
//!   T* = clamp(K_p·(ω_ref − ω) + z, ±T_lim(ω));
//! - the motor with its inner current loop as one dominant time constant:
//!   τ·dT/dt = T* − T ([`FirstOrderLag`]).
//!
//! *Run.* From standstill with the speed reference stepped to the set-point at t = 0 and the
//! damper open for the start-up phase; then `periods` damper cycles, each open for
//! `open_fraction × period_s` and closed for the rest ([`DamperSchedule`]).
//!
//! *Assumptions.* Rigid shaft (motor and impeller one inertia J); no friction besides the fan
//! load (as for eq. (8)); the torque limit is symmetric; ideal speed measurement.
//!
//! *Units.* SI inside; rpm and kW only in [`FanTraceRow`].

use crate::valid;
use serde::Serialize;

use super::accumulators::{AccumulatorSettings, Accumulators, OutputSample, RunSummary};
use super::control::{FirstOrderLag, PiController, PiGains};
use super::engine::{LoadCycle, PieceCursor, RunSpan, StepSample, System, Tolerance, integrate};

mod pieces;
mod plateau;
use super::integrator::{Integrator, Rk4};
use super::{SimError, default_step_s};
use crate::envelope::Envelope;
use crate::fan::{FanDuty, FanLoad, accel_time_s};
use crate::units::{rad_s_to_rpm, rpm_to_rad_s, w_to_kw};
pub use pieces::{FanPart, FanPieces, FanTransient, TRANSIENT_MAX_S, TransientKind};

/// The torque limit the PI command is clamped to: the smaller of a fixed torque and a motor
/// envelope, whichever are given (no clamp if neither).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueLimit {
    /// A fixed limit, N·m (e.g. the paper's 150 % of the rated fan torque).
    pub fixed_nm: Option<f64>,
    /// The motor's torque–speed envelope (e.g. its peak rating).
    pub envelope: Option<Envelope>,
}

impl TorqueLimit {
    /// The fixed limit `accel_torque_factor × k₁·ω_sp²` of the paper ("torque during
    /// acceleration limited to 150 % of the rated fan torque").
    pub fn from_accel_factor(load: &FanLoad, duty: &FanDuty, speed_setpoint_rad_s: f64) -> Self {
        TorqueLimit {
            fixed_nm: Some(
                duty.accel_torque_factor
                    * load.k_open
                    * speed_setpoint_rad_s
                    * speed_setpoint_rad_s,
            ),
            envelope: None,
        }
    }

    /// The limit magnitude at shaft speed `speed_rad_s`, N·m.
    #[inline]
    pub fn at(&self, speed_rad_s: f64) -> f64 {
        let mut lim = f64::INFINITY;
        if let Some(t) = self.fixed_nm {
            lim = lim.min(t);
        }
        if let Some(e) = &self.envelope {
            lim = lim.min(e.torque_at(speed_rad_s));
        }
        lim
    }
}

/// Everything that defines a fan closed-loop run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FanLoopParams {
    /// Ventilation factors k₁ (open) and k₂ (damped), eq. (5).
    pub load: FanLoad,
    /// Damper duty: `period_s` and `open_fraction` are used; `accel_torque_factor` only via
    /// [`TorqueLimit::from_accel_factor`]; `accel_fraction` is not used (the simulation
    /// computes the acceleration itself).
    pub duty: FanDuty,
    /// Total inertia J of motor and impeller, kg·m² (eq. (9)).
    pub inertia_kgm2: f64,
    /// Speed set-point ω_sp, rad/s.
    pub speed_setpoint_rad_s: f64,
    /// Torque lag (inner current loop), τ.
    pub lag: FirstOrderLag,
    /// The PI speed controller.
    pub controller: PiController,
    /// Limit on the torque command.
    pub torque_limit: TorqueLimit,
    /// Length of the start-up phase (damper open) before the first damper cycle, s.
    /// `None`: eq. (8) with the limit at the set-point, plus 10 % to settle.
    pub startup_s: Option<f64>,
    /// Number of damper periods after the start-up (default 1).
    pub periods: u32,
}

impl FanLoopParams {
    /// The paper's fan (sections 3.1–3.3): P = 14.5 kW at 3500 min⁻¹ with the damper open,
    /// k₁ = P/ω³ and k₂ = 0.7·k₁ (eq. (5)), J = 1 kg·m², set-point 3300 min⁻¹, a 460 s
    /// damper period open 20 %, the command limited to 150 % of k₁·ω_sp².
    ///
    /// *Assumptions (not in the paper).* The current-loop time constant τ = 10 ms; the PI
    /// is tuned by [`PiGains::symmetric_optimum`] with crossover ω_c = 1/(4τ) = 25 rad/s
    /// (a = 4, 62° phase margin); anti-windup on.
    pub fn paper() -> FanLoopParams {
        let k_open = 14_500.0 / rpm_to_rad_s(3500.0).powi(3);
        let load = FanLoad {
            k_open,
            k_damped: 0.7 * k_open,
        };
        let duty = FanDuty {
            period_s: 460.0,
            open_fraction: 0.2,
            accel_torque_factor: 1.5,
            accel_fraction: Some(0.02),
        };
        let w_sp = rpm_to_rad_s(3300.0);
        let lag_s = FirstOrderLag::default().tau_s;
        let gains = PiGains {
            kp: 25.0,
            ki: 25.0 / 0.16,
            tracking_time_s: 0.16,
        };
        FanLoopParams {
            load,
            duty,
            inertia_kgm2: 1.0,
            speed_setpoint_rad_s: w_sp,
            lag: FirstOrderLag { tau_s: lag_s },
            controller: PiController {
                gains,
                anti_windup: true,
            },
            torque_limit: TorqueLimit::from_accel_factor(&load, &duty, w_sp),
            startup_s: None,
            periods: 1,
        }
    }

    /// Check every field.
    ///
    /// # Errors
    /// [`SimError::Invalid`] naming the first bad field.
    pub fn validate(&self) -> Result<(), SimError> {
        valid::positive("k_open", self.load.k_open)?;
        valid::positive("k_damped", self.load.k_damped)?;
        valid::positive("period_s", self.duty.period_s)?;
        let f = self.duty.open_fraction;
        if !(f.is_finite() && (0.0..=1.0).contains(&f)) {
            return Err(SimError::invalid(
                "open_fraction",
                f,
                "a fraction in [0, 1]",
            ));
        }
        valid::positive("inertia_kgm2", self.inertia_kgm2)?;
        valid::positive("speed_setpoint_rad_s", self.speed_setpoint_rad_s)?;
        valid::positive("lag tau_s", self.lag.tau_s)?;
        self.controller.gains.validate()?;
        if let Some(t) = self.torque_limit.fixed_nm {
            valid::positive("torque_limit fixed_nm", t)?;
        }
        if let Some(s) = self.startup_s {
            valid::positive("startup_s", s)?;
        }
        Ok(())
    }

    /// τ_min = min(τ, J/K_p, T_t): the current-loop lag, the inverse speed-loop crossover
    /// and the anti-windup tracking time, s. (The closed-loop natural period √(J·τ/K_p) is
    /// never shorter than the smaller of τ and J/K_p; the load's 2·k·ω/J is far slower.)
    pub fn fastest_time_constant_s(&self) -> f64 {
        self.lag
            .tau_s
            .min(self.inertia_kgm2 / self.controller.gains.kp)
            .min(self.controller.gains.tracking_time_s)
    }

    /// The default step h = τ_min/5, s ([`default_step_s`]).
    pub fn default_step_s(&self) -> f64 {
        default_step_s(self.fastest_time_constant_s())
    }

    /// The start-up phase length, s: `startup_s`, or eq. (8) from standstill to the
    /// set-point at the limit torque at the set-point (the smallest limit on the way for a
    /// constant-torque/constant-power envelope), plus 10 %.
    ///
    /// # Errors
    /// [`SimError::Unreachable`] if the limit does not exceed the open-damper load k₁·ω_sp²
    /// (the set-point cannot be reached).
    pub fn startup_duration_s(&self) -> Result<f64, SimError> {
        if let Some(s) = self.startup_s {
            return Ok(s);
        }
        let w = self.speed_setpoint_rad_s;
        let m = self.torque_limit.at(w);
        let load = self.load.k_open * w * w;
        if m.partial_cmp(&load) != Some(std::cmp::Ordering::Greater) {
            return Err(SimError::Unreachable(format!(
                "torque limit {m} N·m at the set-point does not exceed the open-damper load \
                 {load} N·m: the fan cannot reach {w} rad/s"
            )));
        }
        if !m.is_finite() {
            return Err(SimError::invalid(
                "torque limit at the set-point (N·m)",
                m,
                "a finite limit, or an explicit startup_s",
            ));
        }
        // Eq. (8) of the paper ([`accel_time_s`]); M > k₁·ω_sp² and M finite were checked
        // above, so an error here can only come from a bad k₁ or J (also caught by
        // `validate`).
        let t = accel_time_s(self.inertia_kgm2, m, self.load.k_open, 0.0, w)?;
        Ok(1.1 * t)
    }
}

/// What the damper schedule gives the fan at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FanInput {
    /// Speed reference, rad/s.
    pub speed_ref_rad_s: f64,
    /// Ventilation factor in force, N·m·s²/rad².
    pub k_nm_s2: f64,
    /// Whether the damper is open.
    pub damper_open: bool,
}

/// The damper schedule as a [`LoadCycle`]: open for the start-up phase [0, t_s), then
/// `periods` cycles of open (`open_fraction × period_s`) followed by closed; open again after
/// the last cycle. The speed reference is the set-point throughout.
#[derive(Debug, Clone, PartialEq)]
pub struct DamperSchedule {
    cursor: PieceCursor,
    speed_ref_rad_s: f64,
    k_open: f64,
    k_damped: f64,
}

impl DamperSchedule {
    /// The schedule of `params` with start-up length `startup_s`.
    pub fn new(params: &FanLoopParams, startup_s: f64) -> DamperSchedule {
        let p = params.duty.period_s;
        let open_s = params.duty.open_fraction * p;
        let mut b = Vec::with_capacity(2 * params.periods as usize + 1);
        b.push(startup_s);
        for i in 0..params.periods {
            let start = startup_s + f64::from(i) * p;
            b.push(start + open_s);
            b.push(startup_s + f64::from(i + 1) * p);
        }
        DamperSchedule {
            cursor: PieceCursor::new(b),
            speed_ref_rad_s: params.speed_setpoint_rad_s,
            k_open: params.load.k_open,
            k_damped: params.load.k_damped,
        }
    }

    /// The schedule's breakpoints (start of cycling, then alternately close and open), s.
    pub fn breakpoints_s(&self) -> &[f64] {
        self.cursor.breakpoints_s()
    }
}

impl LoadCycle for DamperSchedule {
    type Value = FanInput;

    #[inline]
    fn value_at(&mut self, t_s: f64, from_left: bool) -> FanInput {
        let j = self.cursor.locate(t_s, from_left);
        // Piece 0: start-up (open); then odd pieces open, even pieces closed.
        let open = j == 0 || j % 2 == 1;
        FanInput {
            speed_ref_rad_s: self.speed_ref_rad_s,
            k_nm_s2: if open { self.k_open } else { self.k_damped },
            damper_open: open,
        }
    }

    #[inline]
    fn next_breakpoint_after(&mut self, t_s: f64) -> Option<f64> {
        self.cursor.next_after(t_s)
    }
}

/// The fan plant with its controller, as a [`System`] over [ω, T, z].
#[derive(Debug, Clone)]
struct FanSystem {
    inv_inertia: f64,
    inv_tau: f64,
    inv_tracking: f64,
    controller: PiController,
    limit: TorqueLimit,
}

/// Everything observable at one instant.
#[derive(Clone, Copy)]
struct FanOutputs {
    sample: OutputSample,
    torque_cmd_nm: f64,
    load_torque_nm: f64,
}

impl FanSystem {
    #[inline]
    fn outputs(&self, t_s: f64, x: &[f64; 3], u: &FanInput) -> FanOutputs {
        let e = u.speed_ref_rad_s - x[0];
        let lim = self.limit.at(x[0]);
        let out = self.controller.output(e, x[2], lim);
        FanOutputs {
            sample: OutputSample {
                t_s,
                // The shaft torque: the lag's state within the limit (the inverter's current
                // limit acts on the actual current).
                torque_nm: valid::limit(x[1], -lim, lim),
                shaft_speed_rad_s: x[0],
                speed_error: e,
                at_limit: out.saturated,
            },
            torque_cmd_nm: out.command,
            load_torque_nm: u.k_nm_s2 * x[0] * x[0].abs(),
        }
    }
}

impl System<3> for FanSystem {
    type Input = FanInput;

    #[inline]
    fn derivative(&self, _t_s: f64, x: &[f64; 3], u: &FanInput) -> [f64; 3] {
        let (w, torque, z) = (x[0], x[1], x[2]);
        let e = u.speed_ref_rad_s - w;
        let lim = self.limit.at(w);
        let out = self.controller.output(e, z, lim);
        [
            // Eq. (7) of the paper with eq. (4): J dω/dt = T − k ω|ω|, T the lag's state
            // within the limit.
            (valid::limit(torque, -lim, lim) - u.k_nm_s2 * w * w.abs()) * self.inv_inertia,
            // The lag and PI rates of `FirstOrderLag::rate` and `PiController::integral_rate`,
            // with the divisions hoisted out of the step loop.
            (out.command - torque) * self.inv_tau,
            if self.controller.anti_windup {
                self.controller.gains.ki * e + (out.command - out.unclamped) * self.inv_tracking
            } else {
                self.controller.gains.ki * e
            },
        ]
    }
}

/// Options of a fan run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FanRunOptions {
    /// Nominal step, s. `None`: [`FanLoopParams::default_step_s`].
    pub step_s: Option<f64>,
    /// Keep a full trace (one row per step end, plus t = 0).
    pub keep_trace: bool,
    /// Statistics from this time on, s (`None`: 0, the whole run including start-up, as the
    /// paper's RMS torque includes the acceleration).
    pub window_from_s: Option<f64>,
    /// Largest speed error from this time on, s (`None`: the end of the start-up phase).
    pub settle_s: Option<f64>,
    /// Continuous torque of the motor for "time above continuous", N·m (`None`: ∞).
    pub cont_torque_nm: Option<f64>,
    /// Adaptive steps to this tolerance (with [`DormandPrince45`](super::DormandPrince45)
    /// in [`run_fan_with`]; ignored by fixed-step integrators). `None`: fixed steps.
    pub adaptive: Option<Tolerance>,
}

/// One trace row (the CSV columns, units in the names).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FanTraceRow {
    /// Time, s.
    pub time_s: f64,
    /// Speed reference, min⁻¹.
    pub speed_ref_rpm: f64,
    /// Motor speed, min⁻¹.
    pub motor_speed_rpm: f64,
    /// Clamped PI torque command, N·m.
    pub torque_cmd_nm: f64,
    /// Motor torque, N·m.
    pub torque_nm: f64,
    /// Fan load torque k·ω|ω|, N·m.
    pub load_torque_nm: f64,
    /// 1 if the damper is open (at a switching instant: the state before it), else 0.
    pub damper_open: u8,
    /// Shaft power T·ω, kW.
    pub power_kw: f64,
}

/// The result of a fan run.
#[derive(Debug, Clone, PartialEq)]
pub struct FanRun {
    /// Statistics over the window.
    pub summary: RunSummary,
    /// Start-up phase length used, s.
    pub startup_s: f64,
    /// End time of the run, s.
    pub end_s: f64,
    /// Nominal step used, s.
    pub step_s: f64,
    /// Accepted steps.
    pub steps: u64,
    /// Final state [ω rad/s, T N·m, z N·m].
    pub final_state: [f64; 3],
    /// The trace, if asked for.
    pub trace: Option<Vec<FanTraceRow>>,
}

fn trace_row(t_s: f64, o: &FanOutputs, u: &FanInput) -> FanTraceRow {
    FanTraceRow {
        time_s: t_s,
        speed_ref_rpm: rad_s_to_rpm(u.speed_ref_rad_s),
        motor_speed_rpm: rad_s_to_rpm(o.sample.shaft_speed_rad_s),
        torque_cmd_nm: o.torque_cmd_nm,
        torque_nm: o.sample.torque_nm,
        load_torque_nm: o.load_torque_nm,
        damper_open: u8::from(u.damper_open),
        power_kw: w_to_kw(o.sample.torque_nm * o.sample.shaft_speed_rad_s),
    }
}

/// What a fan run records of each step: its statistics and, if asked for, its trace.
struct StepRecorder<'s> {
    system: &'s FanSystem,
    acc: Accumulators,
    trace: Option<Vec<FanTraceRow>>,
    /// The end of the last step: the start of the next one unless the input jumped.
    prev: Option<(FanInput, FanOutputs)>,
}

impl StepRecorder<'_> {
    /// Records one step: its start, midpoint and end in the statistics, its end in the trace.
    fn step(&mut self, s: &StepSample<3, FanInput>) {
        let o0 = match self.prev.take() {
            Some((u, o)) if u == s.u0 => o,
            _ => self.system.outputs(s.t0_s, &s.x0, &s.u0),
        };
        let om = self.system.outputs(s.tm_s, &s.xm, &s.um);
        let o1 = self.system.outputs(s.t1_s, &s.x1, &s.u1);
        self.acc.add_step(&o0.sample, &om.sample, &o1.sample);
        if let Some(tr) = self.trace.as_mut() {
            tr.push(trace_row(s.t1_s, &o1, &s.u1));
        }
        self.prev = Some((s.u1, o1));
    }
}

/// Run the fan closed loop with classical RK4 ([`run_fan_with`] with [`Rk4`]).
///
/// # Errors
/// As [`run_fan_with`].
pub fn run_fan(params: &FanLoopParams, options: &FanRunOptions) -> Result<FanRun, SimError> {
    run_fan_with(params, options, &Rk4)
}

/// Run the fan closed loop (see the module doc) with the given integrator.
///
/// # Errors
/// [`SimError::Invalid`] for bad parameters or options, [`SimError::Unreachable`] if the
/// start-up length must be computed and the set-point cannot be reached,
/// [`SimError::Diverged`] if the step is far too large.
pub fn run_fan_with<I: Integrator>(
    params: &FanLoopParams,
    options: &FanRunOptions,
    integrator: &I,
) -> Result<FanRun, SimError> {
    params.validate()?;
    let startup_s = params.startup_duration_s()?;
    let end_s = startup_s + f64::from(params.periods) * params.duty.period_s;
    let (step_s, settings) = fan_run_settings(params, options, startup_s, end_s)?;
    let from_s = settings.from_s;
    let system = FanSystem::new(params);
    let mut schedule = DamperSchedule::new(params, startup_s);
    let acc = Accumulators::new(settings);
    let x0 = [0.0; 3];
    let trace = start_trace(options, params, end_s, step_s, &system, &mut schedule, &x0);
    let stops = [from_s];
    let span = RunSpan {
        t_start_s: 0.0,
        t_end_s: end_s,
        step_s,
        stops_s: if from_s > 0.0 { &stops } else { &[] },
        adaptive: options.adaptive,
    };
    let mut rec = StepRecorder {
        system: &system,
        acc,
        trace,
        prev: None,
    };
    let mut observe = |s: &StepSample<3, FanInput>| rec.step(s);
    // Adaptive runs without a late window skip each damper phase's plateau (`plateau`);
    // fixed steps integrate every step (the reference).
    let stats = if options.adaptive.is_some() && from_s == 0.0 {
        let phases = plateau::Phases::new(schedule.breakpoints_s(), end_s);
        plateau::integrate_phases(
            &system,
            &mut schedule,
            integrator,
            &span,
            &phases,
            &mut observe,
        )?
    } else {
        integrate(&system, &mut schedule, integrator, x0, &span, &mut observe)?
    };
    let (acc, trace) = (rec.acc, rec.trace);
    Ok(FanRun {
        summary: acc.summary(),
        startup_s,
        end_s,
        step_s,
        steps: stats.steps,
        final_state: stats.x_end,
        trace,
    })
}

/// The step and the statistics settings of a fan run ending at `end_s`, checked.
fn fan_run_settings(
    params: &FanLoopParams,
    options: &FanRunOptions,
    startup_s: f64,
    end_s: f64,
) -> Result<(f64, AccumulatorSettings), SimError> {
    let step_s = options.step_s.unwrap_or_else(|| params.default_step_s());
    valid::positive("step_s", step_s)?;
    let from_s = options.window_from_s.unwrap_or(0.0);
    if !(from_s.is_finite() && from_s >= 0.0 && from_s < end_s) {
        return Err(SimError::invalid(
            "window_from_s",
            from_s,
            "a time in [0, end of run) s",
        ));
    }
    let settings = AccumulatorSettings {
        from_s,
        settle_s: options.settle_s.unwrap_or(startup_s),
        cont_torque_nm: options.cont_torque_nm.unwrap_or(f64::INFINITY),
    };
    Ok((step_s, settings))
}

/// The trace with its first row at t = 0, if `options` asks for one.
fn start_trace(
    options: &FanRunOptions,
    params: &FanLoopParams,
    end_s: f64,
    step_s: f64,
    system: &FanSystem,
    schedule: &mut DamperSchedule,
    x0: &[f64; 3],
) -> Option<Vec<FanTraceRow>> {
    if !options.keep_trace {
        return None;
    }
    // Fixed steps: the row count is known. Adaptive steps take far fewer rows than the
    // nominal step suggests; start small and let the vector grow (reserving the nominal
    // count would map and unmap megabytes per run, which serialises parallel sweeps).
    let n = match options.adaptive {
        Some(_) => 4096,
        None => ((end_s / step_s) as usize).saturating_add(2 * params.periods as usize + 8),
    };
    let mut v = Vec::with_capacity(n.min(50_000_000));
    let u = schedule.value_at(0.0, false);
    v.push(trace_row(0.0, &system.outputs(0.0, x0, &u), &u));
    Some(v)
}

impl FanSystem {
    /// The plant of `params`, with the divisions of the step loop hoisted out.
    fn new(params: &FanLoopParams) -> Self {
        FanSystem {
            inv_inertia: 1.0 / params.inertia_kgm2,
            inv_tau: 1.0 / params.lag.tau_s,
            inv_tracking: 1.0 / params.controller.gains.tracking_time_s,
            controller: params.controller,
            limit: params.torque_limit,
        }
    }
}

/// Write a trace as CSV with a header row (columns as in [`FanTraceRow`]).
///
/// # Errors
/// [`SimError::Write`] if serialising or writing fails.
pub fn write_trace_csv<W: std::io::Write>(rows: &[FanTraceRow], writer: W) -> Result<(), SimError> {
    super::write_rows_csv(rows, writer)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedule_pieces_and_limits() {
        let mut p = FanLoopParams::paper();
        p.periods = 2;
        let mut s = DamperSchedule::new(&p, 10.0);
        assert_eq!(s.breakpoints_s(), &[10.0, 102.0, 470.0, 562.0, 930.0]);
        assert!(s.value_at(5.0, false).damper_open);
        assert!(s.value_at(102.0, true).damper_open);
        assert!(!s.value_at(102.0, false).damper_open);
        assert!(!s.value_at(470.0, true).damper_open);
        assert!(s.value_at(470.0, false).damper_open);
        assert_eq!(s.next_breakpoint_after(102.0), Some(470.0));
    }

    #[test]
    fn unreachable_setpoint_is_an_error() {
        let mut p = FanLoopParams::paper();
        p.torque_limit.fixed_nm = Some(10.0);
        assert!(matches!(
            run_fan(&p, &FanRunOptions::default()),
            Err(SimError::Unreachable(_))
        ));
        p.inertia_kgm2 = f64::NAN;
        assert!(matches!(
            run_fan(&p, &FanRunOptions::default()),
            Err(SimError::Invalid { .. })
        ));
    }
}
