//! The fan runs of one design assembled from its shared pieces (`FanPieces`) against the
//! full adaptive run of each duty and the fixed-step RK4 reference.
//!
//! Tolerance: RMS torque, peak torque, shaft energy (motoring) and the largest speed error
//! each within 0.1 % (relative) of the full adaptive run and of the RK4 reference (the
//! default step τ_min/5, the reference of `tests/sim_fan.rs`).

use motorsizer::sim::{
    DormandPrince45, FanLoopParams, FanPart, FanPieces, FanRun, FanRunOptions, RunSummary,
    Tolerance, run_fan, run_fan_with,
};

const TOL: f64 = 1e-3;

fn adaptive() -> FanRunOptions {
    FanRunOptions {
        adaptive: Some(Tolerance::default()),
        ..Default::default()
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn with_duty(p: &FanLoopParams, open_fraction: f64, period_s: f64) -> FanLoopParams {
    let mut q = *p;
    q.duty.open_fraction = open_fraction;
    q.duty.period_s = period_s;
    q
}

/// The largest relative difference of the compared figures.
fn worst(a: &RunSummary, b: &RunSummary) -> f64 {
    [
        rel(a.rms_torque_nm, b.rms_torque_nm),
        rel(a.peak_torque_nm, b.peak_torque_nm),
        rel(a.energy_motoring_j, b.energy_motoring_j),
        rel(a.max_speed_error, b.max_speed_error),
        rel(a.duration_s, b.duration_s),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

fn assembled(pieces: &FanPieces, open_fraction: f64, period_s: f64) -> FanRun {
    let parts = pieces
        .layout(open_fraction, period_s)
        .unwrap_or_else(|| panic!("the pieces cover {open_fraction} x {period_s} s"));
    pieces.run(&parts, true)
}

#[test]
fn the_paper_fans_duties_from_pieces_match_the_full_runs_and_the_rk4_reference() {
    for periods in [1, 2] {
        let mut p = FanLoopParams::paper();
        p.periods = periods;
        let pieces = FanPieces::new(&p, &adaptive(), &DormandPrince45)
            .unwrap()
            .expect("the paper fan settles on both equilibria");
        let mut largest = (0.0f64, 0.0f64);
        for (f, period) in [(0.05, 230.0), (0.2, 460.0), (0.5, 690.0), (0.35, 345.0)] {
            let q = with_duty(&p, f, period);
            let a = assembled(&pieces, f, period);
            let full = run_fan_with(&q, &adaptive(), &DormandPrince45).unwrap();
            let reference = run_fan(&q, &FanRunOptions::default()).unwrap();
            let (vs_full, vs_ref) = (
                worst(&a.summary, &full.summary),
                worst(&a.summary, &reference.summary),
            );
            assert!(
                vs_full < TOL && vs_ref < TOL,
                "{periods} period(s), {f} x {period} s: {vs_full:e} from the full run, \
                 {vs_ref:e} from RK4\n{:?}\n{:?}\n{:?}",
                a.summary,
                full.summary,
                reference.summary
            );
            assert_eq!(a.end_s, full.end_s);
            largest = (largest.0.max(vs_full), largest.1.max(vs_ref));
        }
        eprintln!("{periods} period(s): largest difference {largest:?} (full, RK4)");
    }
}

#[test]
fn the_trace_from_pieces_covers_the_run_in_time_order() {
    let p = FanLoopParams::paper();
    let pieces = FanPieces::new(&p, &adaptive(), &DormandPrince45)
        .unwrap()
        .unwrap();
    let run = assembled(&pieces, 0.2, 460.0);
    let tr = run.trace.unwrap();
    assert_eq!(tr[0].time_s, 0.0);
    assert!(tr.windows(2).all(|w| w[1].time_s > w[0].time_s));
    assert_eq!(tr.last().unwrap().time_s, run.end_s);
    assert_eq!(tr.last().unwrap().damper_open, 0);
}

#[test]
fn a_phase_shorter_than_its_transient_is_left_to_the_full_run() {
    let p = FanLoopParams::paper();
    let pieces = FanPieces::new(&p, &adaptive(), &DormandPrince45)
        .unwrap()
        .unwrap();
    // Open for 0.1 % of 10 s: the damper closes again before anything settles.
    assert!(pieces.layout(0.999, 10.0).is_none());
    let parts = pieces.layout(0.2, 460.0).unwrap();
    assert!(matches!(parts[0], FanPart::Transient { t0_s, .. } if t0_s == 0.0));
    // Fixed steps are not covered.
    assert!(
        FanPieces::new(&p, &FanRunOptions::default(), &DormandPrince45)
            .unwrap()
            .is_none()
    );
    // Nor a torque limit below the closed damper's load at the set-point.
    let mut low = p;
    low.torque_limit.fixed_nm = Some(1e-3);
    assert!(FanPieces::new(&low, &adaptive(), &DormandPrince45).is_err());
}
