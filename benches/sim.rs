//! Simulation benchmarks: the paper's fan duty, a 1-hour road profile (on a 10 ms grid and
//! at its breakpoints), the 1-hour traction mission and the 835 s urban cycle on a
//! speed-limited design.

use criterion::{Criterion, criterion_group, criterion_main};
use motorsizer::catalog::Catalog;
use motorsizer::sim::{
    DormandPrince45, FanLoopParams, FanRunOptions, LoadCycle, RandomRoadSettings, RoadProfile,
    Ros34Pw2, Tolerance, TractionLoopParams, TractionLoopSettings, TractionRunOptions, run_fan,
    run_fan_with, run_traction, run_traction_with,
};
use motorsizer::simulate;
use motorsizer::study::{RoadSource, Study};
use motorsizer::traction::{Gearbox, Vehicle};
use std::hint::black_box;

/// Start-up plus one full 460 s damper period, default step, no trace.
fn fan_paper_duty(c: &mut Criterion) {
    let p = FanLoopParams::paper();
    c.bench_function("fan_paper_duty_one_period", |b| {
        b.iter(|| {
            run_fan(black_box(&p), &FanRunOptions::default())
                .unwrap()
                .summary
        })
    });
    // The same run with adaptive Dormand–Prince 5(4) steps (default tolerance).
    let adaptive = FanRunOptions {
        adaptive: Some(Tolerance::default()),
        ..Default::default()
    };
    c.bench_function("fan_paper_duty_one_period_dp45_adaptive", |b| {
        b.iter(|| {
            run_fan_with(black_box(&p), &adaptive, &DormandPrince45)
                .unwrap()
                .summary
        })
    });
}

/// Generate a 1-hour Table 2 profile and evaluate it at a 10 ms traction step
/// (value and next breakpoint at each step, as the driver does).
fn road_profile_hour(c: &mut Criterion) {
    let s = RandomRoadSettings::default();
    let h = 0.01;
    c.bench_function("road_profile_1h_generate_and_eval_10ms", |b| {
        b.iter(|| {
            let mut p = RoadProfile::random(black_box(&s)).unwrap();
            let n = (s.mission_s / h) as u64;
            let mut acc = 0.0;
            for i in 0..n {
                let t = i as f64 * h;
                acc += p.value_at(t, false).grade_pct;
                acc += p.next_breakpoint_after(t).unwrap_or(0.0);
            }
            acc
        })
    });
}

/// Generate a 1-hour Table 2 profile and evaluate it at its breakpoints only (value from the
/// left and the right and the next breakpoint at each), as the exact propagator walks it.
fn road_profile_hour_breakpoints(c: &mut Criterion) {
    let s = RandomRoadSettings::default();
    c.bench_function("road_profile_1h_generate_and_eval_breakpoints", |b| {
        b.iter(|| {
            let mut p = RoadProfile::random(black_box(&s)).unwrap();
            let (mut t, mut acc) = (0.0, 0.0);
            while let Some(next) = p.next_breakpoint_after(t) {
                if next <= t {
                    break;
                }
                acc += p.value_at(next, true).grade_pct + p.value_at(next, false).grade_pct;
                t = next;
            }
            acc
        })
    });
    // Generation alone.
    c.bench_function("road_profile_1h_generate", |b| {
        b.iter(|| RoadProfile::random(black_box(&s)).unwrap())
    });
}

/// The paper's traction case (EMRAX 268 MV CC, i = 10, c_rr 0.015, η 0.95) over a 1-hour
/// Table 2 profile (grade changing every 5 s at ≤ 2 %/s, 5 km/h), from rest: default
/// options (the exact propagator, ROS34PW2 adaptive to `TRACTION_TOLERANCE` where the loop
/// is not linear), without and with the trace; and for comparison ROS34PW2 on every step
/// and adaptive Dormand–Prince 5(4) (stability-bound by the 10 ms current loop).
fn traction_mission_hour(c: &mut Criterion) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("catalogs/motors.csv");
    let catalog = Catalog::load(&path).expect("catalog");
    let motor = catalog.get("emrax-268-mv-cc").expect("paper motor");
    let p = TractionLoopParams::from_motor(
        motor,
        Vehicle::paper_sweeper(),
        Gearbox::paper_sweeper(),
        &TractionLoopSettings::default(),
    )
    .expect("params");
    let profile = RoadProfile::random(&RandomRoadSettings::default()).expect("profile");
    let options = TractionRunOptions::default();
    c.bench_function("traction_mission_1h_exact", |b| {
        b.iter(|| {
            run_traction(black_box(&p), black_box(&profile), &options)
                .unwrap()
                .summary
        })
    });
    // The same mission with the trace the design evaluation keeps (its thermal check and
    // energy read it).
    let traced = TractionRunOptions {
        keep_trace: true,
        ..Default::default()
    };
    c.bench_function("traction_mission_1h_exact_with_trace", |b| {
        b.iter(|| {
            run_traction(black_box(&p), black_box(&profile), &traced)
                .unwrap()
                .steps
        })
    });
    // The reference integrator on every step (the default before the exact propagator).
    c.bench_function("traction_mission_1h_ros34pw2_adaptive", |b| {
        b.iter(|| {
            run_traction_with(black_box(&p), black_box(&profile), &options, &Ros34Pw2)
                .unwrap()
                .summary
        })
    });
    let dp = TractionRunOptions {
        adaptive: Some(Tolerance::default()),
        ..Default::default()
    };
    let mut g = c.benchmark_group("traction_slow");
    g.sample_size(10);
    g.bench_function("traction_mission_1h_dp45_adaptive", |b| {
        b.iter(|| {
            run_traction_with(black_box(&p), black_box(&profile), &dp, &DormandPrince45)
                .unwrap()
                .summary
        })
    });
    g.finish();
}

/// One traction design of the sweeper study on the 835 s urban cycle
/// (`tests/data/cycles/urban-835s.csv`, up to 80 km/h, grade −2…6 %): the EMRAX 348 HV LC at
/// the study's lowest bus voltage, gear ratio 7, so its top speed (68 km/h) limits the
/// vehicle for three phases of the cycle. Default options (the exact propagator, ROS34PW2
/// adaptive where the loop is not linear: here mostly, the cycle's speed ramps), no trace.
/// Target: ≤ 20 ms per design.
fn urban_835s_speed_limited(c: &mut Criterion) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut s = Study::load(&root.join("studies/sweeper.toml")).expect("study");
    let catalog = Catalog::load(&s.catalog_path).expect("catalog");
    let m = catalog.get("emrax-348-hv-lc").expect("motor");
    let m = s
        .bus
        .as_ref()
        .map_or_else(|| m.clone(), |b| m.at_dc_voltage(b.min_v));
    let vehicle = s.vehicle.expect("vehicle");
    let sim = s.simulation;
    let t = s.traction_mut().expect("traction drive");
    t.road = RoadSource::Csv(root.join("tests/data/cycles/urban-835s.csv"));
    let p = simulate::traction_params(&vehicle, t, &sim, &m, Some(7.0)).expect("params");
    let profile = simulate::road_profile(t, 0).expect("cycle");
    let options = TractionRunOptions::default();
    c.bench_function("urban_835s_speed_limited", |b| {
        b.iter(|| {
            run_traction(black_box(&p), black_box(&profile), &options)
                .unwrap()
                .summary
        })
    });
}

criterion_group!(
    benches,
    fan_paper_duty,
    road_profile_hour,
    road_profile_hour_breakpoints,
    traction_mission_hour,
    urban_835s_speed_limited
);
criterion_main!(benches);
