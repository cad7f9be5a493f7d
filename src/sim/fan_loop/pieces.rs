//! The adaptive fan runs of one design (loop and set-point) over many damper duties,
//! assembled from pieces computed once.
//!
//! *Why.* The duties of a design (open fraction × period) differ only in how long each
//! damper phase lasts. With the plateaus skipped ([`super::plateau`]) every phase of the
//! adaptive run is a transient from the previous phase's equilibrium, then one step on its
//! own equilibrium to the phase's end; the transients are the same for every duty, and
//! integrating them is nearly all of a run's cost.
//!
//! *Method.* [`FanPieces::new`] integrates, with the windows and the settle test of
//! [`run_fan_with`](super::run_fan_with): the start-up from rest with the damper open (the
//! start-up phase, then on with the damper still open), the open→closed transient from
//! exactly the open equilibrium and, for runs of more than one period, the closed→open one
//! from exactly the closed equilibrium; each until it has settled. The loop is autonomous
//! (the input is constant within a phase and the derivative does not depend on t), so a
//! transient integrated from t = 0 is the run's transient shifted to its switching instant,
//! up to the rounding of the window edges' times. [`FanPieces::layout`] places the pieces in
//! one duty's phases: the start-up, then at each switching its transient and one plateau step
//! on the new equilibrium to the phase's end (adjacent plateaus of one input merged). The
//! statistics ([`FanPieces::summary`]) and the trace ([`FanPieces::run`]) of the duty follow.
//!
//! *Where it does not apply* ([`FanPieces::new`] or [`FanPieces::layout`] give `None`; the
//! caller runs [`run_fan_with`](super::run_fan_with)): no equilibrium inside the torque limit
//! with the damper open or closed; a transient not settled within [`TRANSIENT_MAX_S`]; a duty
//! with a phase shorter than its transient plus one window [`WINDOW_S`] (the full run would
//! cut the transient's windows at the phase's end, or switch before it has settled).

use super::plateau::{Phases, WINDOW_S, equilibrium, settle};
use super::{
    DamperSchedule, FanInput, FanLoopParams, FanRun, FanRunOptions, FanSystem, FanTraceRow,
    StepRecorder, trace_row,
};
use crate::sim::SimError;
use crate::sim::accumulators::{AccumulatorSettings, Accumulators, RunSummary};
use crate::sim::engine::{IntegrationStats, LoadCycle, RunSpan, Tolerance};
use crate::sim::integrator::Integrator;

/// Longest a transient is integrated for before the pieces give up on it, s. Not a verdict:
/// a design whose transient has not settled by then is run in full for every duty. The loops
/// of a sweep settle within seconds (speed-loop crossovers of tens of rad/s); a minute is
/// far beyond that and short against the damper phases (tens to hundreds of seconds).
pub const TRANSIENT_MAX_S: f64 = 60.0;

/// One transient of the loop, from its start state until it has settled on the equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct FanTransient {
    acc: Accumulators,
    rows: Vec<FanTraceRow>,
    length_s: f64,
    steps: u64,
}

impl FanTransient {
    /// Its trace, times from its start: the row at 0 (the start state), then one per step.
    pub fn rows(&self) -> &[FanTraceRow] {
        &self.rows
    }

    /// When it counts as settled (the plateau step starts there), s after its start.
    pub fn length_s(&self) -> f64 {
        self.length_s
    }
}

/// Which transient of [`FanPieces`] a [`FanPart`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TransientKind {
    /// From rest with the damper open.
    Startup,
    /// From the open equilibrium with the damper closed.
    Close,
    /// From the closed equilibrium with the damper open.
    Open,
}

/// One stretch of a duty's run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FanPart {
    /// The transient `kind` starting at `t0_s`.
    Transient {
        /// Which one.
        kind: TransientKind,
        /// Its start in the run, s.
        t0_s: f64,
    },
    /// The loop at rest on its equilibrium from `t0_s` to `t1_s`, damper `open` or not.
    Plateau {
        /// Start, s.
        t0_s: f64,
        /// End, s.
        t1_s: f64,
        /// Whether the damper is open.
        open: bool,
    },
}

/// The pieces of one design's adaptive runs (see the module doc).
#[derive(Debug, Clone)]
pub struct FanPieces {
    params: FanLoopParams,
    system: FanSystem,
    startup_s: f64,
    step_s: f64,
    settings: AccumulatorSettings,
    eq: [[f64; 3]; 2],
    startup: FanTransient,
    close: FanTransient,
    open: Option<FanTransient>,
}

/// A [`LoadCycle`] of one constant input.
struct Constant(FanInput);

impl LoadCycle for Constant {
    type Value = FanInput;

    fn value_at(&mut self, _t_s: f64, _from_left: bool) -> FanInput {
        self.0
    }

    fn next_breakpoint_after(&mut self, _t_s: f64) -> Option<f64> {
        None
    }
}

impl FanPieces {
    /// The pieces of `params`'s runs with `options` (its damper duty's open fraction and
    /// period are not used). `None` where they do not apply (module doc), and for options
    /// they do not cover: fixed steps, a late statistics window or an explicit settle time.
    ///
    /// # Errors
    /// As [`run_fan_with`](super::run_fan_with).
    pub fn new<I: Integrator>(
        params: &FanLoopParams,
        options: &FanRunOptions,
        integrator: &I,
    ) -> Result<Option<FanPieces>, SimError> {
        params.validate()?;
        let startup_s = params.startup_duration_s()?;
        let step_s = options.step_s.unwrap_or_else(|| params.default_step_s());
        crate::valid::positive("step_s", step_s)?;
        let (Some(tol), None, None) = (options.adaptive, options.window_from_s, options.settle_s)
        else {
            return Ok(None);
        };
        let system = FanSystem::new(params);
        let u = [input(params, true), input(params, false)];
        let (Some(eq_open), Some(eq_closed)) =
            (equilibrium(&system, &u[0]), equilibrium(&system, &u[1]))
        else {
            return Ok(None);
        };
        let cont = options.cont_torque_nm.unwrap_or(f64::INFINITY);
        let run = |u: FanInput, x0: [f64; 3], eq: [f64; 3], phases: &[(f64, f64)], settle_s| {
            let settings = AccumulatorSettings {
                from_s: 0.0,
                settle_s,
                cont_torque_nm: cont,
            };
            transient(
                &system,
                integrator,
                (step_s, tol),
                (u, x0, eq),
                phases,
                settings,
            )
        };
        let startup_phases = [(0.0, startup_s), (startup_s, startup_s + TRANSIENT_MAX_S)];
        let one = [(0.0, TRANSIENT_MAX_S)];
        let Some(startup) = run(u[0], [0.0; 3], eq_open, &startup_phases, startup_s)? else {
            return Ok(None);
        };
        let Some(close) = run(u[1], eq_open, eq_closed, &one, 0.0)? else {
            return Ok(None);
        };
        let open = match params.periods {
            0 | 1 => None,
            _ => match run(u[0], eq_closed, eq_open, &one, 0.0)? {
                Some(t) => Some(t),
                None => return Ok(None),
            },
        };
        Ok(Some(FanPieces {
            params: *params,
            system,
            startup_s,
            step_s,
            settings: AccumulatorSettings {
                from_s: 0.0,
                settle_s: startup_s,
                cont_torque_nm: cont,
            },
            eq: [eq_open, eq_closed],
            startup,
            close,
            open,
        }))
    }

    /// The transient `kind` (`None`: the closed→open one of a one-period run).
    pub fn transient(&self, kind: TransientKind) -> Option<&FanTransient> {
        match kind {
            TransientKind::Startup => Some(&self.startup),
            TransientKind::Close => Some(&self.close),
            TransientKind::Open => self.open.as_ref(),
        }
    }

    /// The equilibrium (torque N·m, speed rad/s) with the damper `open` or closed.
    pub fn plateau(&self, open: bool) -> (f64, f64) {
        let x = &self.eq[usize::from(!open)];
        (x[1], x[0])
    }

    /// The start-up phase length, s.
    pub fn startup_s(&self) -> f64 {
        self.startup_s
    }

    /// The parts of the run with damper duty `open_fraction` × `period_s`, in time order, or
    /// `None` where the pieces do not apply to it (a phase too short for its transient).
    pub fn layout(&self, open_fraction: f64, period_s: f64) -> Option<Vec<FanPart>> {
        let mut p = self.params;
        p.duty.open_fraction = open_fraction;
        p.duty.period_s = period_s;
        p.validate().ok()?;
        let mut schedule = DamperSchedule::new(&p, self.startup_s);
        let end_s = self.startup_s + f64::from(p.periods) * period_s;
        let phases = Phases::new(schedule.breakpoints_s(), end_s);
        let mut parts = vec![FanPart::Transient {
            kind: TransientKind::Startup,
            t0_s: 0.0,
        }];
        // The start-up settles at `t`, in the start-up phase or later in the open one.
        let t = self.startup.length_s;
        let mut open = true;
        for (i, &(a, b)) in phases.spans().iter().enumerate() {
            let is_open = schedule.value_at(0.5 * (a + b), false).damper_open;
            if i == 0 && t >= b {
                continue;
            }
            if i == 0 || (a < t && is_open && t + WINDOW_S <= b) {
                push_plateau(&mut parts, t.max(a), b, true);
                continue;
            }
            if a < t {
                return None;
            }
            if is_open != open {
                let kind = if is_open {
                    TransientKind::Open
                } else {
                    TransientKind::Close
                };
                let length_s = self.transient(kind)?.length_s;
                if length_s + WINDOW_S > b - a {
                    return None;
                }
                parts.push(FanPart::Transient { kind, t0_s: a });
                push_plateau(&mut parts, a + length_s, b, is_open);
                open = is_open;
            } else {
                push_plateau(&mut parts, a, b, is_open);
            }
        }
        Some(parts)
    }

    /// The statistics of the run made of `parts` ([`FanPieces::layout`]) and its steps.
    pub fn summary(&self, parts: &[FanPart]) -> (RunSummary, u64) {
        let mut acc = Accumulators::new(self.settings);
        let mut steps = 0;
        for part in parts {
            match *part {
                FanPart::Transient { kind, t0_s } => {
                    if let Some(tr) = self.transient(kind) {
                        acc.append(&tr.acc, t0_s);
                        steps += tr.steps;
                    }
                }
                FanPart::Plateau { t0_s, t1_s, open } => {
                    let o = |t: f64| {
                        self.system
                            .outputs(t, &self.eq[usize::from(!open)], &self.input(open))
                            .sample
                    };
                    acc.add_step(&o(t0_s), &o(0.5 * (t0_s + t1_s)), &o(t1_s));
                    steps += 1;
                }
            }
        }
        (acc.summary(), steps)
    }

    /// The run of `parts` as [`run_fan_with`](super::run_fan_with) reports it, with its trace
    /// (the pieces' rows shifted to their start, a row at each plateau's end) if `keep_trace`.
    pub fn run(&self, parts: &[FanPart], keep_trace: bool) -> FanRun {
        let (summary, steps) = self.summary(parts);
        let open = match parts.last() {
            Some(FanPart::Plateau { open, .. }) => *open,
            _ => true,
        };
        FanRun {
            summary,
            startup_s: self.startup_s,
            end_s: self.end_s(parts),
            step_s: self.step_s,
            steps,
            final_state: self.eq[usize::from(!open)],
            trace: keep_trace.then(|| self.trace(parts)),
        }
    }

    /// The end of the run of `parts`, s.
    pub fn end_s(&self, parts: &[FanPart]) -> f64 {
        match parts.last() {
            Some(FanPart::Plateau { t1_s, .. }) => *t1_s,
            Some(FanPart::Transient { kind, t0_s }) => {
                t0_s + self.transient(*kind).map_or(0.0, FanTransient::length_s)
            }
            None => 0.0,
        }
    }

    /// The trace of `parts` (see [`FanPieces::run`]).
    fn trace(&self, parts: &[FanPart]) -> Vec<FanTraceRow> {
        let mut rows = Vec::new();
        for part in parts {
            match *part {
                FanPart::Transient { kind, t0_s } => {
                    let Some(tr) = self.transient(kind) else {
                        continue;
                    };
                    // The first row is the start state, which the row before ends on.
                    let skip = usize::from(!rows.is_empty());
                    rows.extend(tr.rows[skip..].iter().map(|r| FanTraceRow {
                        time_s: r.time_s + t0_s,
                        ..*r
                    }));
                }
                FanPart::Plateau { t1_s, open, .. } => {
                    let (x, u) = (&self.eq[usize::from(!open)], self.input(open));
                    rows.push(trace_row(t1_s, &self.system.outputs(t1_s, x, &u), &u));
                }
            }
        }
        rows
    }

    fn input(&self, open: bool) -> FanInput {
        input(&self.params, open)
    }
}

/// The loop's input with the damper `open` or closed.
fn input(params: &FanLoopParams, open: bool) -> FanInput {
    FanInput {
        speed_ref_rad_s: params.speed_setpoint_rad_s,
        k_nm_s2: if open {
            params.load.k_open
        } else {
            params.load.k_damped
        },
        damper_open: open,
    }
}

/// Appends a plateau [t0, t1) with the damper `open`, merged into the last part if that is a
/// plateau of the same input (the parts are laid end to end); nothing if it is empty.
fn push_plateau(parts: &mut Vec<FanPart>, t0_s: f64, t1_s: f64, open: bool) {
    if t1_s <= t0_s {
        return;
    }
    if let Some(FanPart::Plateau {
        t1_s: end, open: o, ..
    }) = parts.last_mut()
        && *o == open
    {
        *end = t1_s;
        return;
    }
    parts.push(FanPart::Plateau { t0_s, t1_s, open });
}

/// The transient under the constant input `u` from `x0` through `phases` (windows restart at
/// each phase, as in a run) until settled on `eq`; `None` if it has not by the last phase's
/// end.
fn transient<I: Integrator>(
    system: &FanSystem,
    integrator: &I,
    (step_s, tol): (f64, Tolerance),
    (u, x0, eq): (FanInput, [f64; 3], [f64; 3]),
    phases: &[(f64, f64)],
    settings: AccumulatorSettings,
) -> Result<Option<FanTransient>, SimError> {
    let mut schedule = Constant(u);
    let first = trace_row(0.0, &system.outputs(0.0, &x0, &u), &u);
    let mut rec = StepRecorder {
        system,
        acc: Accumulators::new(settings),
        trace: Some(vec![first]),
        prev: None,
    };
    let mut stats = IntegrationStats {
        x_end: x0,
        steps: 0,
        rejected: 0,
    };
    for &(a, b) in phases {
        let span = RunSpan {
            t_start_s: a,
            t_end_s: b,
            step_s,
            stops_s: &[],
            adaptive: Some(tol),
        };
        let mut observe = |s: &_| rec.step(s);
        let end = settle(
            system,
            &mut schedule,
            integrator,
            &span,
            (a, b),
            Some(eq),
            &mut stats,
            &mut observe,
        )?;
        if let Some(length_s) = end {
            return Ok(Some(FanTransient {
                acc: rec.acc,
                rows: rec.trace.unwrap_or_default(),
                length_s,
                steps: stats.steps,
            }));
        }
    }
    Ok(None)
}
