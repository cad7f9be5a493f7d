//! Fan duties evaluated from their design's pieces against their own full runs (adaptive
//! Dormand–Prince) and against the fixed-step RK4 reference, on the default study's designs.
//!
//! Tolerance: RMS torque, peak torque, the winding's peak rise above the sink, shaft and DC
//! energy per shift and the largest speed error each within 0.1 % (relative); the same
//! feasibility and binding check.

use std::cell::Cell;
use std::path::Path;

use crate::catalog::Catalog;
use crate::check::CheckKind;
use crate::study::{Kind, Study};
use crate::sweep::evaluate::{Context, Outcome};
use crate::sweep::space::DesignSpec;

/// How the duties are run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Mode {
    /// From the design's pieces (what the library does).
    Pieces,
    /// Each duty's own adaptive run.
    Full,
    /// Each duty's own fixed-step RK4 run.
    Reference,
}

thread_local! {
    pub(super) static MODE: Cell<Mode> = const { Cell::new(Mode::Pieces) };
}

const TOL: f64 = 1e-3;

fn evaluate(ctx: &Context<'_>, spec: DesignSpec, mode: Mode) -> Outcome {
    MODE.set(mode);
    let o = ctx.evaluate_spec(spec);
    MODE.set(Mode::Pieces);
    o
}

fn check(o: &Outcome, kind: CheckKind) -> f64 {
    o.checks
        .iter()
        .find(|c| c.kind == kind)
        .map_or(f64::NAN, |c| c.required)
}

/// The compared figures of an outcome.
fn figures(o: &Outcome) -> [(&'static str, f64); 6] {
    let m = &o.metrics;
    [
        ("rms torque", m.rms_torque_nm),
        ("peak torque", m.peak_torque_nm),
        ("winding rise", check(o, CheckKind::Thermal)),
        ("shaft energy", m.energy_shaft_kwh),
        ("dc energy", m.energy_dc_kwh),
        ("speed error", check(o, CheckKind::SpeedTracking)),
    ]
}

/// The largest relative difference of `a` from `b`, with its figure's name; panics on a
/// different verdict.
fn compare(a: &Outcome, b: &Outcome) -> (f64, &'static str) {
    assert_eq!(a.numerical, None, "{:?}", a.spec);
    assert_eq!(b.numerical, None, "{:?}", b.spec);
    assert_eq!(a.feasible(), b.feasible(), "{:?}", a.spec);
    assert_eq!(a.binding(), b.binding(), "{:?}", a.spec);
    let mut worst = (0.0, "");
    for ((name, x), (_, y)) in figures(a).into_iter().zip(figures(b)) {
        let r = (x - y).abs() / y.abs();
        assert!(
            r <= TOL,
            "{name}: {x} from the pieces, {y} else ({r:e}), {:?}",
            a.spec
        );
        if r > worst.0 {
            worst = (r, name);
        }
    }
    worst
}

/// The default study's fan designs `designs` (index of the design, counting motors ×
/// set-points), each with every duty.
fn duties(ctx: &Context<'_>, designs: &[usize]) -> Vec<DesignSpec> {
    let study = ctx.study;
    let fan = study.first(Kind::Fan).expect("a fan drive");
    let first = ctx.space.range(fan).start;
    let n = ctx.space.drives()[fan].scenarios();
    let specs: Vec<DesignSpec> = designs
        .iter()
        .flat_map(|&k| first + k * n..first + (k + 1) * n)
        .map(|id| ctx.space.get(id).expect("a design id"))
        .collect();
    let key = |s: &DesignSpec| match s.params {
        crate::sweep::space::Params::Fan {
            set_point_rad_s, ..
        } => (s.motor, set_point_rad_s.to_bits()),
        _ => panic!("a fan design"),
    };
    for group in specs.chunks(n) {
        assert!(
            group.iter().all(|s| key(s) == key(&group[0])),
            "one design's duties"
        );
    }
    specs
}

fn load() -> (Study, Catalog) {
    let study = Study::load(Path::new("studies/sweeper.toml")).expect("the default study");
    let catalog = Catalog::load(&study.catalog_path).expect("its catalog");
    (study, catalog)
}

#[test]
fn default_study_fan_duties_from_pieces_match_their_full_runs() {
    let (study, catalog) = load();
    let ctx = Context::new(&study, &catalog).unwrap();
    // The first set-point of the first motor, a middle one (3250 min⁻¹) and the first of the
    // next motor: every duty of each.
    let specs = duties(&ctx, &[0, 20, 41]);
    let mut worst = (0.0, "");
    for spec in specs {
        let a = evaluate(&ctx, spec, Mode::Pieces);
        let b = evaluate(&ctx, spec, Mode::Full);
        let w = compare(&a, &b);
        if w.0 > worst.0 {
            worst = w;
        }
    }
    eprintln!("largest difference from the full runs: {worst:?}");
}

#[test]
fn default_study_fan_duties_from_pieces_match_the_rk4_reference() {
    let (study, catalog) = load();
    let ctx = Context::new(&study, &catalog).unwrap();
    let specs = duties(&ctx, &[24]);
    let mut worst = (0.0, "");
    // The shortest and longest periods, the smallest and largest open fractions.
    for k in [0, 4, 45, 49, 22] {
        let a = evaluate(&ctx, specs[k], Mode::Pieces);
        let b = evaluate(&ctx, specs[k], Mode::Reference);
        let w = compare(&a, &b);
        if w.0 > worst.0 {
            worst = w;
        }
    }
    eprintln!("largest difference from RK4: {worst:?}");
}

#[test]
fn a_duty_is_the_same_whatever_was_evaluated_before_it() {
    let (study, catalog) = load();
    let ctx = Context::new(&study, &catalog).unwrap();
    let specs = duties(&ctx, &[0, 1]);
    let alone = evaluate(&ctx, specs[7], Mode::Pieces);
    for s in &specs[50..] {
        evaluate(&ctx, *s, Mode::Pieces);
    }
    let after = evaluate(&ctx, specs[7], Mode::Pieces);
    let fresh = std::thread::scope(|s| {
        s.spawn(|| evaluate(&ctx, specs[7], Mode::Pieces))
            .join()
            .unwrap()
    });
    assert_eq!(format!("{alone:?}"), format!("{after:?}"));
    assert_eq!(format!("{alone:?}"), format!("{fresh:?}"));
}
