//! Parametric sweeps over motor × gear ratio × fan set-point × duty: the design space, the
//! evaluation of each design, the parallel runner that streams results in design order, and
//! the per-drive Pareto fronts the set optimiser starts from.

pub mod evaluate;
pub mod mission;
pub mod runner;
pub mod space;

pub use evaluate::{Context, Metrics, Outcome};
pub use runner::{Progress, run_blocks};
pub use space::{DesignSpace, DesignSpec, Drive};

use crate::optim::pareto::{Point, front};

/// Designs evaluated per parallel block: large enough to keep every core busy, small enough
/// that memory does not grow with the sweep.
pub const BLOCK_SIZE: usize = 64;

/// Counts of one drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct DriveCounts {
    /// Designs evaluated.
    pub designs: usize,
    /// Designs feasible.
    pub feasible: usize,
    /// Designs that failed numerically.
    pub numerical: usize,
}

/// What a sweep keeps: counts and the per-drive fronts of (set mass, DC energy), with the
/// outcomes of the front members. Bounded by the front sizes, not by the number of designs.
#[derive(Debug, Clone, Default)]
pub struct SweepResult {
    /// Counts per drive, in [`Drive::ALL`] order.
    pub counts: [DriveCounts; 3],
    /// Pareto front of each drive (feasible designs only), with their outcomes.
    pub fronts: [Vec<(Point<usize>, Outcome)>; 3],
    /// The feasible design of least DC energy per traction motor (the refinement's start).
    pub best_traction_per_motor: Vec<Outcome>,
    /// (set mass, energy) of the first [`MAX_PLOTTED_PER_DRIVE`] feasible designs of each
    /// drive, for the picture of every feasible set (bounded, so memory stays bounded).
    pub feasible_points: [Vec<(f64, f64)>; 3],
}

/// Most feasible designs per drive kept for the Pareto picture.
pub const MAX_PLOTTED_PER_DRIVE: usize = 2_000;

fn drive_index(d: Drive) -> usize {
    match d {
        Drive::Traction => 0,
        Drive::Fan => 1,
        Drive::Hydraulic => 2,
    }
}

impl SweepResult {
    /// Counts of `drive`.
    pub fn counts(&self, drive: Drive) -> DriveCounts {
        self.counts[drive_index(drive)]
    }

    /// Front of `drive`.
    pub fn front(&self, drive: Drive) -> &[(Point<usize>, Outcome)] {
        &self.fronts[drive_index(drive)]
    }

    /// Adds one outcome.
    pub fn add(&mut self, o: &Outcome) {
        let k = drive_index(o.spec.drive());
        let c = &mut self.counts[k];
        c.designs += 1;
        if o.numerical.is_some() {
            c.numerical += 1;
        }
        if !o.feasible() {
            return;
        }
        c.feasible += 1;
        if self.feasible_points[k].len() < MAX_PLOTTED_PER_DRIVE {
            self.feasible_points[k].push((o.metrics.set_mass_kg, o.metrics.energy_dc_kwh));
        }
        let p = Point {
            a: o.metrics.set_mass_kg,
            b: o.metrics.energy_dc_kwh,
            key: o.id,
        };
        let f = &mut self.fronts[k];
        if f.iter()
            .any(|(q, _)| q.a <= p.a && q.b <= p.b && (q.a < p.a || q.b < p.b || q.key < p.key))
        {
            return;
        }
        f.push((p, o.clone()));
        let kept: Vec<usize> = front(f.iter().map(|(q, _)| q.clone()).collect())
            .into_iter()
            .map(|q| q.key)
            .collect();
        f.retain(|(q, _)| kept.contains(&q.key));
        f.sort_by(|x, y| x.0.a.total_cmp(&y.0.a).then(x.0.key.cmp(&y.0.key)));
        if o.spec.drive() == Drive::Traction {
            match self
                .best_traction_per_motor
                .iter_mut()
                .find(|b| b.motor_id == o.motor_id)
            {
                Some(b) if b.metrics.energy_dc_kwh <= o.metrics.energy_dc_kwh => {}
                Some(b) => *b = o.clone(),
                None => self.best_traction_per_motor.push(o.clone()),
            }
        }
    }
}

/// Evaluates the designs `ids` of the context's space in parallel, hands every outcome to
/// `sink` in design order, and adds it to `result` (which may already hold the outcomes of
/// earlier designs, e.g. read back from an interrupted run).
pub fn run_sweep<E>(
    ctx: &Context<'_>,
    ids: std::ops::Range<usize>,
    mut result: SweepResult,
    sink: &mut dyn FnMut(&Outcome) -> Result<(), E>,
    on_progress: &(dyn Fn(Progress) + Sync),
) -> Result<SweepResult, E> {
    run_blocks(
        ids.start,
        ids.end.min(ctx.space.len()),
        BLOCK_SIZE,
        &|i| ctx.evaluate(i),
        &mut |_, o: Outcome| {
            result.add(&o);
            sink(&o)
        },
        on_progress,
    )?;
    Ok(result)
}
