//! Continuous refinement of the traction gear ratio.
//!
//! For each traction motor with a feasible grid design, the ratio that minimises the DC energy
//! per shift is searched by Brent's method (argmin, through `optim::scalar::minimize`) inside
//! the interval where the motor meets the static requirements, known in closed form
//! ([`traction::usable_ratio_range`](crate::traction::usable_ratio_range), intersected with the
//! gearbox range). Every trial is a full evaluation (all road profiles, thermal check); an
//! infeasible trial is penalised. The refined design is kept only if it is feasible and uses
//! no more energy than the best grid design of the motor, so it is never worse.

use rayon::prelude::*;

use crate::optim::scalar::minimize;
use crate::study::DriveKind;
use crate::sweep::{Context, DesignSpec, Outcome, Params};
use crate::traction::usable_ratio_range;

/// Absolute tolerance on the refined gear ratio.
pub const RATIO_TOLERANCE: f64 = 1e-3;

/// The refinement of one traction motor.
#[derive(Debug, Clone, PartialEq)]
pub struct Refined {
    /// The drive (index into the study's drives).
    pub drive: usize,
    /// Catalog id.
    pub motor_id: String,
    /// The best feasible grid design of the motor (least energy).
    pub grid: Outcome,
    /// The result: the refined design if it is feasible and no worse, else the grid design.
    pub best: Outcome,
    /// The closed-form feasible ratio interval searched (`None` when it could not be
    /// computed).
    pub interval: Option<(f64, f64)>,
    /// Whether the refinement improved on the grid.
    pub improved: bool,
}

/// Refines every motor of `grid_best` (one feasible traction outcome per motor), in parallel;
/// the result is in the input order.
pub fn refine_traction(ctx: &Context<'_>, grid_best: &[Outcome]) -> Vec<Refined> {
    grid_best.par_iter().map(|g| refine_one(ctx, g)).collect()
}

fn refine_one(ctx: &Context<'_>, grid: &Outcome) -> Refined {
    let (drive, motor) = (grid.spec.drive, grid.spec.motor);
    let m = &ctx.catalog.motors()[motor];
    let keep = |interval| Refined {
        drive,
        motor_id: m.id.clone(),
        grid: grid.clone(),
        best: grid.clone(),
        interval,
        improved: false,
    };
    let Some(grid_ratio) = grid.spec.params.ratio() else {
        return keep(None);
    };
    let (Some(v), DriveKind::Traction(t)) = (&ctx.study.vehicle, &ctx.study.drives[drive].kind)
    else {
        return keep(None);
    };
    let range = usable_ratio_range(
        v,
        t.gearbox.efficiency,
        &m.continuous_envelope(),
        &m.peak_envelope(),
        &t.requirements,
        Some(t.ratio_range),
    );
    let (lo, hi) = match range {
        Ok(r) if !r.is_empty() && r.hi > r.lo => (r.lo, r.hi),
        Ok(r) => return keep(Some((r.lo, r.hi))),
        Err(_) => return keep(None),
    };
    let eval = |ratio: f64| {
        let mut o = ctx.evaluate_spec(DesignSpec {
            params: Params::Traction { ratio },
            ..grid.spec
        });
        o.id = grid.id;
        o
    };
    // Infeasible trials cost more than any feasible one nearby, continuously in the ratio's
    // distance from the grid optimum, so Brent moves back towards feasibility.
    let penalty = grid.metrics.energy_battery_kwh.abs() * 10.0 + 1.0;
    // Brent's answer is one of its trials: its outcome is kept, not evaluated again.
    let trials = std::cell::RefCell::new(Vec::<(f64, Outcome)>::new());
    let objective = |ratio: f64| {
        let o = eval(ratio);
        let value = if o.feasible() {
            o.metrics.energy_battery_kwh
        } else {
            penalty + (ratio - grid_ratio).abs()
        };
        trials.borrow_mut().push((ratio, o));
        value
    };
    let Ok(ratio) = minimize(&objective, lo, hi, RATIO_TOLERANCE) else {
        return keep(Some((lo, hi)));
    };
    let candidate = (trials.into_inner().into_iter().rev())
        .find(|(r, _)| r.to_bits() == ratio.to_bits())
        .map_or_else(|| eval(ratio), |(_, o)| o);
    if candidate.feasible()
        && candidate.metrics.energy_battery_kwh <= grid.metrics.energy_battery_kwh
    {
        Refined {
            drive,
            motor_id: m.id.clone(),
            grid: grid.clone(),
            best: candidate,
            interval: Some((lo, hi)),
            improved: true,
        }
    } else {
        keep(Some((lo, hi)))
    }
}
