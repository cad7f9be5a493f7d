//! Simulation benchmarks: the paper's fan duty and a 1-hour road profile.

use criterion::{Criterion, criterion_group, criterion_main};
use motorsizer::sim::{
    DormandPrince45, FanLoopParams, FanRunOptions, LoadCycle, RandomRoadSettings, RoadProfile,
    Tolerance, run_fan, run_fan_with,
};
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

criterion_group!(benches, fan_paper_duty, road_profile_hour);
criterion_main!(benches);
