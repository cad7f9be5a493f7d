//! What the damper duties of one fan design (motor and set-point) share, computed once.
//!
//! *Method.* The design's adaptive runs come from [`FanPieces`] (the start-up and the damper
//! switchings, each until settled). For each transient this keeps what the checks take of its
//! samples: the samples themselves (binned with the duty's plateaus into the thermal segments
//! of a full run's trace, [`Pieces::segments`]), its energy at any winding temperature
//! ([`WindingEnergy`]) and its pass through each overload model ([`OverloadPass`]). A duty
//! lays the pieces out ([`FanPieces::layout`]); each plateau between them is a constant
//! stretch of thermal segments (its whole windows one segment), one constant energy term and one exact overload step, so a duty costs a
//! handful of segments and no integration.
//!
//! *Determinism.* Each thread keeps the last design it evaluated, with the key it was
//! computed from: the fan loop without its damper duty, the run options, the loss model and
//! the overload models. What is kept is a pure function of that key, and each duty's result
//! is computed from it the same way, so no result depends on which design the thread
//! evaluated before (nor on threads, resuming or shards).

use std::cell::RefCell;
use std::rc::Rc;

use super::super::{
    CycleEnergy, Design, FAN_THERMAL_WINDOW_S, Numerical, Stage, fail, overload_models,
    overload_verdict,
};
use crate::check::Check;
use crate::envelope::Envelope;
use crate::losses::battery::BusProfile;
use crate::losses::{LossModel, MissionEnergy, WindingEnergy, hold_energy};
use crate::sim::{
    DormandPrince45, FanLoopParams, FanPart, FanPieces, FanRunOptions, FanTransient, TransientKind,
};
#[cfg(doc)]
use crate::sweep::mission::bin;
use crate::sweep::mission::{Binner, Sample, samples};
use crate::thermal::LoadSegment;
use crate::thermal::overload::{Overload, OverloadPass};

/// Everything the pieces of a design are computed from.
#[derive(Debug, Clone, PartialEq)]
struct Key {
    /// The fan loop with its damper duty's open fraction and period set to 0 and 1 s (the
    /// pieces do not depend on them).
    params: FanLoopParams,
    options: FanRunOptions,
    losses: LossModel,
    overload: Vec<(Overload, Envelope)>,
}

/// What the checks take of one transient.
#[derive(Debug)]
struct PieceCycle {
    /// Its samples, times from its start.
    points: Vec<Sample>,
    energy: WindingEnergy,
    /// One pass per overload model, in the order of [`Key::overload`].
    overload: Vec<OverloadPass>,
}

/// The shared part of a fan design's duties.
#[derive(Debug)]
pub(super) struct Pieces {
    /// The runs' pieces.
    pub run: FanPieces,
    /// The start-up, the closing and (runs of more than one period) the opening transient.
    cycles: [Option<PieceCycle>; 3],
    /// The thermal binning after the start-up, which every duty begins with at t = 0.
    after_startup: Binner,
    key: Key,
}

thread_local! {
    /// The last fan design this thread evaluated, with its key (`None`: pieces that do not
    /// apply to it).
    static LAST: RefCell<Option<(Key, Option<Rc<Pieces>>)>> = const { RefCell::new(None) };
}

/// The pieces of the fan design `d` with loop `params` run with `options`; `None` where
/// they do not apply (then every duty runs in full).
pub(super) fn pieces(
    params: &FanLoopParams,
    options: &FanRunOptions,
    d: &Design<'_>,
) -> Option<Rc<Pieces>> {
    let mut p = *params;
    p.duty.open_fraction = 0.0;
    p.duty.period_s = 1.0;
    let key = Key {
        params: p,
        options: *options,
        losses: *d.losses,
        overload: overload_models(d),
    };
    LAST.with_borrow_mut(|last| {
        if let Some((k, pieces)) = last.as_ref()
            && *k == key
        {
            return pieces.clone();
        }
        let pieces = Pieces::new(key.clone()).map(Rc::new);
        *last = Some((key, pieces.clone()));
        pieces
    })
}

impl PieceCycle {
    fn new(tr: &FanTransient, key: &Key) -> Option<PieceCycle> {
        let points = samples(tr.rows());
        Some(PieceCycle {
            energy: WindingEnergy::new(&key.losses, &points).ok()?,
            overload: key
                .overload
                .iter()
                .map(|(o, rated)| o.pass(&points, rated))
                .collect(),
            points,
        })
    }
}

fn index(kind: TransientKind) -> usize {
    match kind {
        TransientKind::Startup => 0,
        TransientKind::Close => 1,
        TransientKind::Open => 2,
    }
}

impl Pieces {
    /// The pieces of `key`; `None` where they do not apply, or where the full run would fail
    /// (which then reports the failure).
    fn new(key: Key) -> Option<Pieces> {
        let run = FanPieces::new(&key.params, &key.options, &DormandPrince45).ok()??;
        let kinds = [
            TransientKind::Startup,
            TransientKind::Close,
            TransientKind::Open,
        ];
        let mut cycles = [None, None, None];
        for kind in kinds {
            if let Some(tr) = run.transient(kind) {
                cycles[index(kind)] = Some(PieceCycle::new(tr, &key)?);
            }
        }
        let mut after_startup = Binner::new(0.0, FAN_THERMAL_WINDOW_S);
        after_startup.samples(&cycles[0].as_ref()?.points, 0.0);
        Some(Pieces {
            run,
            cycles,
            after_startup,
            key,
        })
    }

    fn cycle(&self, kind: TransientKind) -> Option<&PieceCycle> {
        self.cycles[index(kind)].as_ref()
    }

    /// The thermal segments of the duty laid out as `parts` (which start with the start-up at
    /// t = 0, [`FanPieces::layout`]): those of [`bin`] on its trace (windows of
    /// [`FAN_THERMAL_WINDOW_S`] from 0), with each plateau's whole windows as one segment
    /// ([`Binner`]).
    pub fn segments(&self, parts: &[FanPart]) -> Vec<LoadSegment> {
        let mut b = self.after_startup.clone();
        for part in parts {
            match *part {
                FanPart::Transient {
                    kind: TransientKind::Startup,
                    ..
                } => {}
                FanPart::Transient { kind, t0_s } => {
                    if let Some(c) = self.cycle(kind) {
                        b.samples(&c.points, t0_s);
                    }
                }
                FanPart::Plateau { t1_s, open, .. } => {
                    let (torque, speed) = self.run.plateau(open);
                    b.hold(t1_s, torque, speed);
                }
            }
        }
        b.finish()
    }

    /// The overload check of the duty laid out as `parts` (as
    /// [`overload_check`](super::super::overload_check) of its samples).
    pub fn overload_check(&self, parts: &[FanPart]) -> Check {
        let models = &self.key.overload;
        let peaks = models.iter().enumerate().map(|(k, (o, rated))| {
            let (mut theta, mut peak) = (1.0f64, 1.0f64);
            for part in parts {
                match *part {
                    FanPart::Transient { kind, .. } => {
                        if let Some(c) = self.cycle(kind) {
                            let (end, p) = c.overload[k].from(theta);
                            (theta, peak) = (end, peak.max(p));
                        }
                    }
                    FanPart::Plateau { t0_s, t1_s, open } => {
                        theta = o.hold(theta, self.run.plateau(open), t1_s - t0_s, rated);
                        peak = peak.max(theta);
                    }
                }
            }
            peak
        });
        overload_verdict(models, peaks)
    }

    /// The energy of the duty laid out as `parts` with the winding at `winding_c` (as
    /// [`energy_j`](super::super::energy_j) of its samples).
    pub fn energy(&self, parts: &[FanPart], winding_c: f64) -> Result<CycleEnergy, Numerical> {
        let mut bus = BusProfile::default();
        let mut e: Option<MissionEnergy> = None;
        for part in parts {
            let piece = match *part {
                FanPart::Transient { kind, .. } => match self.cycle(kind) {
                    Some(c) => c
                        .energy
                        .at(winding_c, Some(&mut bus))
                        .map_err(fail(Stage::Energy))?,
                    None => continue,
                },
                FanPart::Plateau { t0_s, t1_s, open } => {
                    let point = self.run.plateau(open);
                    hold_energy(
                        &self.key.losses,
                        point,
                        t1_s - t0_s,
                        winding_c,
                        Some(&mut bus),
                    )
                }
            };
            match e.as_mut() {
                Some(e) => e.add(&piece),
                None => e = Some(piece),
            }
        }
        let e = e.ok_or_else(|| fail(Stage::Energy)("a fan duty without parts"))?;
        Ok(CycleEnergy {
            shaft_j: e.shaft_j,
            dc_j: e.dc_net_j(),
            bus,
        })
    }
}
