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

use std::collections::BTreeMap;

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

/// The damper duty scenarios of one fan design (motor × set-point) seen so far: its rows are
/// consecutive in design order (the duty is the innermost sweep dimension), so one group is
/// open at a time.
#[derive(Debug, Clone)]
struct DutyGroup {
    key: FanDesignKey,
    scenarios: usize,
    feasible: usize,
    /// The feasible scenario of most DC energy per shift (so the heaviest battery); the first
    /// in design order on a tie.
    governing: Option<Outcome>,
}

/// A fan design: catalog index of the motor and the bits of the set-point in rad/s.
type FanDesignKey = (usize, u64);

/// Fan designs (motor × set-point) with the same number of duty scenarios evaluated.
#[derive(Debug, Clone, Default)]
pub struct FanDesigns {
    /// Fan designs.
    pub designs: usize,
    /// Of which feasible in every duty scenario.
    pub feasible: usize,
    /// Pareto front of the feasible ones, each as its governing scenario's row.
    pub front: Vec<(Point<usize>, Outcome)>,
    /// (set mass, energy) of the first [`MAX_PLOTTED_PER_DRIVE`] feasible ones.
    pub points: Vec<(f64, f64)>,
}

/// What a sweep keeps: counts and the per-drive fronts of (set mass, DC energy), with the
/// outcomes of the front members. Bounded by the front sizes, not by the number of designs.
#[derive(Debug, Clone, Default)]
pub struct SweepResult {
    /// Counts per drive, in [`Drive::ALL`] order.
    pub counts: [DriveCounts; 3],
    /// Pareto front of each drive (feasible rows only), with their outcomes.
    pub fronts: [Vec<(Point<usize>, Outcome)>; 3],
    /// The feasible design of least DC energy per traction motor (the refinement's start).
    pub best_traction_per_motor: Vec<Outcome>,
    /// (set mass, energy) of the first [`MAX_PLOTTED_PER_DRIVE`] feasible designs of each
    /// drive, for the picture of every feasible set (bounded, so memory stays bounded).
    pub feasible_points: [Vec<(f64, f64)>; 3],
    /// Fan designs over their damper duties, by the number of duty scenarios each had (one
    /// entry for a whole sweep; a shard may cut a design at either end). The fan's damper
    /// duties are scenarios, so a fan design enters the drive sets only if it passes in all of
    /// them, with the figures of the governing one ([`SweepResult::over_fan_duties`]).
    pub fan_designs: BTreeMap<usize, FanDesigns>,
    /// The fan design whose rows are arriving.
    fan_open: Option<DutyGroup>,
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

/// Adds `o` as point `p` to the Pareto front `f` (kept sorted by mass, then id), unless it is
/// dominated or equal to a point of smaller id.
fn add_to_front(f: &mut Vec<(Point<usize>, Outcome)>, p: Point<usize>, o: &Outcome) {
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
}

/// Adds a feasible outcome to a front and (bounded) to the points of the picture.
fn add_feasible(
    front: &mut Vec<(Point<usize>, Outcome)>,
    points: &mut Vec<(f64, f64)>,
    o: &Outcome,
) {
    let (a, b) = (o.metrics.set_mass_kg, o.metrics.energy_dc_kwh);
    if points.len() < MAX_PLOTTED_PER_DRIVE {
        points.push((a, b));
    }
    add_to_front(front, Point { a, b, key: o.id }, o);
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

    /// Fan designs (motor × set-point) with all their `duties` scenarios evaluated, and of
    /// them those feasible in every one (the open design counts once its rows are complete).
    pub fn fan_designs_over_duties(&self, duties: usize) -> (usize, usize) {
        let (mut n, mut ok) = self
            .fan_designs
            .get(&duties)
            .map_or((0, 0), |f| (f.designs, f.feasible));
        if let Some(g) = self.fan_open.as_ref().filter(|g| g.scenarios == duties) {
            n += 1;
            ok += usize::from(g.feasible == duties);
        }
        (n, ok)
    }

    /// The sweep as the drive sets see it: the fan's front and feasible points are over fan
    /// designs feasible in all `duties` damper duty scenarios, each as the row of its
    /// governing scenario (the most energy), instead of over single rows: a set must not pick
    /// the easiest damper duty, which is the sweeper's work and not a design choice. Counts
    /// and the other drives are unchanged.
    pub fn over_fan_duties(mut self, duties: usize) -> SweepResult {
        self.close_fan_design();
        let k = drive_index(Drive::Fan);
        let fan = self.fan_designs.get(&duties).cloned().unwrap_or_default();
        self.fronts[k] = fan.front;
        self.feasible_points[k] = fan.points;
        self
    }

    fn close_fan_design(&mut self) {
        let Some(g) = self.fan_open.take() else {
            return;
        };
        let f = self.fan_designs.entry(g.scenarios).or_default();
        f.designs += 1;
        if g.feasible < g.scenarios {
            return;
        }
        f.feasible += 1;
        if let Some(o) = &g.governing {
            add_feasible(&mut f.front, &mut f.points, o);
        }
    }

    fn add_fan_scenario(&mut self, key: FanDesignKey, o: &Outcome) {
        if self.fan_open.as_ref().is_some_and(|g| g.key != key) {
            self.close_fan_design();
        }
        let g = self.fan_open.get_or_insert(DutyGroup {
            key,
            scenarios: 0,
            feasible: 0,
            governing: None,
        });
        g.scenarios += 1;
        if o.feasible() {
            g.feasible += 1;
            if g.governing
                .as_ref()
                .is_none_or(|w| o.metrics.energy_dc_kwh > w.metrics.energy_dc_kwh)
            {
                g.governing = Some(o.clone());
            }
        }
    }

    /// Adds one outcome. Outcomes come in design order (the fan's duty scenarios of one design
    /// are consecutive).
    pub fn add(&mut self, o: &Outcome) {
        if let DesignSpec::Fan {
            motor,
            set_point_rad_s,
            ..
        } = o.spec
        {
            self.add_fan_scenario((motor, set_point_rad_s.to_bits()), o);
        }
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
        add_feasible(&mut self.fronts[k], &mut self.feasible_points[k], o);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::Check;

    /// A fan row of motor `motor` at `set_point` rad/s with the given energy; feasible or
    /// not by its one check.
    fn fan_row(id: usize, motor: usize, set_point: f64, energy: f64, ok: bool) -> Outcome {
        Outcome {
            id,
            spec: DesignSpec::Fan {
                motor,
                set_point_rad_s: set_point,
                open_fraction: 0.1 * (id % 3 + 1) as f64,
                period_s: 460.0,
            },
            motor_id: format!("m{motor}"),
            motor_mass_kg: 5.0 + motor as f64,
            checks: vec![Check::at_least(
                "thermal",
                1.0,
                if ok { 2.0 } else { 0.5 },
                "k",
            )],
            metrics: Metrics {
                energy_dc_kwh: energy,
                set_mass_kg: 5.0 + motor as f64 + energy,
                ..Metrics::default()
            },
            seeds: None,
            numerical: None,
            required_seed_fraction: 1.0,
        }
    }

    /// Three duty scenarios per fan design. Motor 0 at 300 rad/s passes all three, governed
    /// by its 7 kWh scenario; motor 0 at 320 rad/s fails one and is no candidate; motor 1 at
    /// 300 rad/s passes all three (governed by 4 kWh) but is heavier; motor 1 at 320 rad/s
    /// has only two of its three scenarios (an incomplete design) and is no candidate either.
    #[test]
    fn a_fan_design_is_a_candidate_only_over_all_its_duties_with_its_worst_figures() {
        let rows = [
            fan_row(0, 0, 300.0, 5.0, true),
            fan_row(1, 0, 300.0, 7.0, true),
            fan_row(2, 0, 300.0, 6.0, true),
            fan_row(3, 0, 320.0, 1.0, true),
            fan_row(4, 0, 320.0, 1.0, false),
            fan_row(5, 0, 320.0, 1.0, true),
            fan_row(6, 1, 300.0, 4.0, true),
            fan_row(7, 1, 300.0, 4.0, true),
            fan_row(8, 1, 300.0, 2.0, true),
            fan_row(9, 1, 320.0, 0.5, true),
            fan_row(10, 1, 320.0, 0.5, true),
        ];
        let mut r = SweepResult::default();
        for o in &rows {
            r.add(o);
        }
        // Per row, the cheapest rows (ids 3, 5, 9, 10) would win.
        assert!(r.front(Drive::Fan).iter().any(|(p, _)| p.key == 9));
        assert_eq!(r.fan_designs_over_duties(3), (3, 2));
        let r = r.over_fan_duties(3);
        let keys: Vec<usize> = r.front(Drive::Fan).iter().map(|(p, _)| p.key).collect();
        // Motor 0: set mass 5 + 7 = 12, 7 kWh; motor 1 (first of the two 4 kWh rows): 10, 4.
        // Motor 1 dominates: lighter with the least energy.
        assert_eq!(keys, vec![6]);
        assert_eq!(r.feasible_points[1], vec![(12.0, 7.0), (10.0, 4.0)]);
        // Counts stay per row.
        assert_eq!(r.counts(Drive::Fan).designs, 11);
        assert_eq!(r.counts(Drive::Fan).feasible, 10);
    }
}
