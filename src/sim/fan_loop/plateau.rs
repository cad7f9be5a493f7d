//! The fan's damper phases with their plateaus skipped.
//!
//! *Why.* Between two damper switchings the input of the fan loop is constant (the set-point
//! and one ventilation factor k), and the loop settles on its equilibrium within seconds:
//! ω = ω_sp, T = z = k·ω_sp² (eq. (7) at rest, the PI integral holding the load torque), if
//! that torque is inside the limit. An explicit adaptive integrator cannot take long steps
//! there (its step stays bounded by stability, h ≲ 3τ with the 10 ms current loop), so a
//! 460 s damper period took ~14 k steps of which all but a few hundred sit on the two
//! plateaus.
//!
//! *Method.* Each phase is integrated in windows of [`WINDOW_S`]; after a window whose end
//! state is the phase's equilibrium to [`SETTLED`] times the step tolerance, the rest of the
//! phase is one step at the equilibrium (every Runge–Kutta step maps the equilibrium onto
//! itself; the skipped steps would only have kept the state hovering within the tolerance
//! around it). The statistics of that step are exact (constant torque and speed). Without a
//! tolerance (fixed steps) nothing is skipped.

use super::{FanInput, FanSystem};
use crate::sim::SimError;
use crate::sim::engine::{IntegrationStats, LoadCycle, RunSpan, StepSample, Tolerance, integrate};
use crate::sim::integrator::Integrator;

/// Length of one integration window inside a phase, s.
pub(super) const WINDOW_S: f64 = 0.5;

/// How many times the step tolerance the state may be from the equilibrium and count as
/// settled. An explicit integrator at its stability bound hovers within about the tolerance
/// of the equilibrium (its step controller keeps the error estimate there) instead of
/// converging, so the skip replaces an error of that size by one of the same size.
pub(super) const SETTLED: f64 = 10.0;

/// The constant-input phases [a, b) of a run ending at `end_s` with the damper switching at
/// `breakpoints_s`.
pub(super) struct Phases(Vec<(f64, f64)>);

impl Phases {
    /// The phases between 0, the breakpoints before `end_s`, and `end_s`.
    pub(super) fn new(breakpoints_s: &[f64], end_s: f64) -> Phases {
        let mut edges = vec![0.0];
        edges.extend(
            breakpoints_s
                .iter()
                .copied()
                .filter(|&b| b > 0.0 && b < end_s),
        );
        edges.push(end_s);
        Phases(
            edges
                .windows(2)
                .filter(|w| w[1] > w[0])
                .map(|w| (w[0], w[1]))
                .collect(),
        )
    }

    /// The phases [a, b), in time order.
    pub(super) fn spans(&self) -> &[(f64, f64)] {
        &self.0
    }
}

/// The equilibrium [ω, T, z] of the loop under input `u`, if its torque is inside the limit.
pub(super) fn equilibrium(system: &FanSystem, u: &FanInput) -> Option<[f64; 3]> {
    let w = u.speed_ref_rad_s;
    let torque = u.k_nm_s2 * w * w.abs();
    (w > 0.0 && torque.abs() < system.limit.at(w)).then_some([w, torque, torque])
}

/// Whether `x` is the equilibrium `eq` to [`SETTLED`] times the tolerance `tol`.
fn settled(x: &[f64; 3], eq: &[f64; 3], tol: &Tolerance) -> bool {
    (0..3).all(|i| (x[i] - eq[i]).abs() <= SETTLED * (tol.abs + tol.rel * eq[i].abs()))
}

/// Integrates `phases` from rest as [`integrate`] would over `span` (same observer calls),
/// with each phase's plateau taken as one step once the loop has settled on it.
///
/// # Errors
/// As [`integrate`].
pub(super) fn integrate_phases<L, I, F>(
    system: &FanSystem,
    schedule: &mut L,
    integrator: &I,
    span: &RunSpan<'_>,
    phases: &Phases,
    observe: &mut F,
) -> Result<IntegrationStats<3>, SimError>
where
    L: LoadCycle<Value = FanInput>,
    I: Integrator,
    F: FnMut(&StepSample<3, FanInput>),
{
    if span.adaptive.is_none() {
        return integrate(system, schedule, integrator, [0.0; 3], span, observe);
    }
    let mut stats = IntegrationStats {
        x_end: [0.0; 3],
        steps: 0,
        rejected: 0,
    };
    for &(a, b) in &phases.0 {
        let eq = equilibrium(system, &schedule.value_at(0.5 * (a + b), false));
        let end = settle(
            system,
            schedule,
            integrator,
            span,
            (a, b),
            eq,
            &mut stats,
            observe,
        )?;
        if let (Some(eq), Some(t)) = (eq, end) {
            observe(&plateau_step(schedule, eq, t, b));
            stats.x_end = eq;
            stats.steps += 1;
        }
    }
    Ok(stats)
}

/// Integrates the phase [a, b) from `stats.x_end` in windows of [`WINDOW_S`] (the last one
/// up to `b` when less than one and a half windows remain) until the state is settled on the
/// phase's equilibrium `eq`, adding to `stats`. Returns the time it settled at (a window
/// start before `b`), or `None` if it did not settle before `b` (then `stats.x_end` is the
/// state at `b`). Without a tolerance in `span` nothing counts as settled.
///
/// # Errors
/// As [`integrate`].
#[allow(clippy::too_many_arguments)]
pub(super) fn settle<L, I, F>(
    system: &FanSystem,
    schedule: &mut L,
    integrator: &I,
    span: &RunSpan<'_>,
    (a, b): (f64, f64),
    eq: Option<[f64; 3]>,
    stats: &mut IntegrationStats<3>,
    observe: &mut F,
) -> Result<Option<f64>, SimError>
where
    L: LoadCycle<Value = FanInput>,
    I: Integrator,
    F: FnMut(&StepSample<3, FanInput>),
{
    let mut t = a;
    while t < b {
        if let (Some(eq), Some(tol)) = (eq, span.adaptive)
            && settled(&stats.x_end, &eq, &tol)
        {
            return Ok(Some(t));
        }
        // No remainder shorter than half a window.
        let t1 = if b - t < 1.5 * WINDOW_S {
            b
        } else {
            t + WINDOW_S
        };
        let window = RunSpan {
            t_start_s: t,
            t_end_s: t1,
            stops_s: &[],
            ..*span
        };
        let s = integrate(
            system,
            schedule,
            integrator,
            stats.x_end,
            &window,
            &mut *observe,
        )?;
        stats.x_end = s.x_end;
        stats.steps += s.steps;
        stats.rejected += s.rejected;
        t = t1;
    }
    Ok(None)
}

/// One step from `t0` to `t1` at the equilibrium `eq`.
pub(super) fn plateau_step<L: LoadCycle<Value = FanInput>>(
    schedule: &mut L,
    eq: [f64; 3],
    t0: f64,
    t1: f64,
) -> StepSample<3, FanInput> {
    let tm = 0.5 * (t0 + t1);
    StepSample {
        t0_s: t0,
        x0: eq,
        u0: schedule.value_at(t0, false),
        tm_s: tm,
        xm: eq,
        um: schedule.value_at(tm, false),
        t1_s: t1,
        x1: eq,
        u1: schedule.value_at(t1, true),
    }
}
