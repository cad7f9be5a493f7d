//! The study runner: a validated study and its catalog in, every result of the run out.
//!
//! 1. the reference calculation of the paper (sections 2–4) for the study's values;
//! 2. the sweep: every design simulated and checked, streamed to the caller's sink in design
//!    order, with the per-drive Pareto fronts kept;
//! 3. the drive sets: the exact Pareto front of (set mass, DC energy per shift), the
//!    minimum-mass and minimum-energy sets; a fan design (motor × set-point) is a member only
//!    if it passes every damper duty scenario, with the figures of the governing one;
//! 4. the continuous refinement of each feasible traction motor's gear ratio (argmin Brent);
//! 5. the convex lower bound (clarabel) and the gap of the catalog's lightest set to it.
//!
//! No I/O and no printing here: `output` writes the files and the binary prints.

use crate::bound::{self, LowerBound};
use crate::catalog::{Catalog, Role};
use crate::optim::sets::{SetFront, set_front};
use crate::reference::{
    self, FanReference, HydraulicReference, SizingError, TractionReference, motor_for,
};
use crate::refine::{self, Refined};
use crate::study::Study;
use crate::sweep::{self, Context, DesignSpec, Drive, Outcome, Progress, SweepResult};

/// Everything one run computes.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Section 2 for the reference traction motor, if the study names one.
    pub traction: Option<TractionReference>,
    /// The reference traction motor at the nominal gear ratio, simulated and checked.
    pub traction_design: Option<Outcome>,
    /// Section 3 for the study's fan.
    pub fan: FanReference,
    /// Section 4 for the study's consumers.
    pub hydraulic: HydraulicReference,
    /// Number of designs in the study's space.
    pub designs: usize,
    /// Damper duty scenarios of every fan design (open fractions × periods).
    pub fan_duty_scenarios: usize,
    /// Counts and per-drive fronts.
    pub sweep: SweepResult,
    /// The Pareto front of the drive sets.
    pub sets: SetFront,
    /// The refined gear ratio of every feasible traction motor.
    pub refined: Vec<Refined>,
    /// The convex lower bound, or why it could not be computed.
    pub bound: Result<LowerBound, String>,
}

impl RunResult {
    /// The outcome of a design on a per-drive front.
    pub fn front_outcome(&self, drive: Drive, id: usize) -> Option<&Outcome> {
        self.sweep
            .front(drive)
            .iter()
            .find(|(p, _)| p.key == id)
            .map(|(_, o)| o)
    }
}

/// Runs `study` against `catalog`; every design's outcome goes to `sink` in design order.
pub fn run<E: From<SizingError>>(
    study: &Study,
    catalog: &Catalog,
    sink: &mut dyn FnMut(&Outcome) -> Result<(), E>,
    on_progress: &(dyn Fn(Progress) + Sync),
) -> Result<RunResult, E> {
    let ctx = Context::new(study, catalog)?;
    let sweep_result = sweep::run_sweep(
        &ctx,
        0..ctx.space.len(),
        SweepResult::default(),
        sink,
        on_progress,
    )?;
    Ok(finish(&ctx, sweep_result)?)
}

/// Everything after the sweep: the reference calculation, the drive sets, the refinement and
/// the lower bound, from the sweep's counts and fronts. A sweep assembled from shards or from
/// an interrupted run's `designs.csv` gives the same result as one run in a single go.
pub fn finish(ctx: &Context<'_>, sweep_result: SweepResult) -> Result<RunResult, SizingError> {
    let (study, catalog) = (ctx.study, ctx.catalog);
    let (traction, traction_design) = match &study.traction.reference_motor {
        Some(id) => {
            let m = motor_for(catalog, "traction.reference_motor", id, Role::Traction)?;
            let index = catalog
                .motors()
                .iter()
                .position(|c| c.id == m.id)
                .expect("motor of this catalog");
            let spec = DesignSpec::Traction {
                motor: index,
                ratio: study.gearbox.ratio,
            };
            (
                Some(reference::traction_reference(study, m)?),
                Some(ctx.evaluate_spec(usize::MAX, spec)),
            )
        }
        None => (None, None),
    };
    // The drive sets see each fan design (motor × set-point) over all its damper duties.
    let sweep_result = sweep_result.over_fan_duties(ctx.space.fan_duty_scenarios());
    let fan = reference::fan_reference(&study.fan)?;
    let hydraulic = reference::hydraulic_reference(study)?;
    let points = |d: Drive| -> Vec<_> {
        sweep_result
            .front(d)
            .iter()
            .map(|(p, _)| p.clone())
            .collect()
    };
    let sets = set_front(
        &points(Drive::Traction),
        &points(Drive::Fan),
        &points(Drive::Hydraulic),
    );
    let refined = refine::refine_traction(ctx, &sweep_result.best_traction_per_motor);
    let bound = bound::lower_bound(study, catalog).map_err(|e| e.to_string());
    Ok(RunResult {
        traction,
        traction_design,
        fan,
        hydraulic,
        designs: ctx.space.len(),
        fan_duty_scenarios: ctx.space.fan_duty_scenarios(),
        sweep: sweep_result,
        sets,
        refined,
        bound,
    })
}
