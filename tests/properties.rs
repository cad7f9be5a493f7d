//! Physics invariants as property tests over random inputs in the valid ranges. Each one is a
//! statement the physics guarantees whatever the numbers; see `docs/reliability.md`.

use std::path::Path;
use std::sync::OnceLock;

use motorsizer::catalog::{Catalog, Motor};
use motorsizer::duty::{self, Segment};
use motorsizer::fan::{self, FanDuty, FanLoad};
use motorsizer::hydraulic::{self, Consumer, ConsumerLoad, HydraulicScenario, Pulse};
use motorsizer::losses::{CalibrationSettings, LossModel, OperatingPoint, mission_energy};
use motorsizer::optim::pareto::{Point, front};
use motorsizer::traction::{Gearbox, Vehicle, gradeability_pct};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm};

/// Fixed seed and no failure files: the same cases on every run. `PROPTEST_CASES` overrides
/// the count (for a longer run).
fn config(cases: u32) -> Config {
    let default = Config::default();
    Config {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() {
            default.cases
        } else {
            cases
        },
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        ..default
    }
}

fn vehicle() -> impl Strategy<Value = Vehicle> {
    (
        200.0..30_000.0f64,
        0.0..0.3f64,
        0.0..3.0f64,
        0.0..10.0f64,
        0.0..2.0f64,
        0.05..1.5f64,
        0.0..50.0f64,
        1.0..25.0f64,
    )
        .prop_map(|(m, c_rr, c_d, a, rho, r, j, g)| Vehicle {
            mass_kg: m,
            c_rr,
            c_d,
            frontal_area_m2: a,
            air_density_kg_m3: rho,
            wheel_radius_m: r,
            wheels_inertia_kgm2: j,
            gravity_m_s2: g,
        })
}

fn gearbox() -> impl Strategy<Value = Gearbox> {
    (0.5..40.0f64, 0.3..=1.0f64).prop_map(|(ratio, efficiency)| Gearbox { ratio, efficiency })
}

/// A cycle of 1–20 segments, durations in [0, 100] s with a positive total, values ±1000.
fn cycle() -> impl Strategy<Value = Vec<Segment>> {
    prop::collection::vec(
        (
            prop_oneof![1 => Just(0.0), 9 => 0.0..100.0f64],
            -1e3..1e3f64,
        ),
        1..20,
    )
    .prop_filter("positive total duration", |v| v.iter().any(|s| s.0 > 0.0))
    .prop_map(|v| v.into_iter().map(|(d, x)| Segment::new(d, x)).collect())
}

fn rel_close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()) + f64::MIN_POSITIVE
}

proptest! {
    #![proptest_config(config(2048))]

    /// Eq. (2)–(3): at a fixed speed, more motor torque never lowers the gradeability.
    #[test]
    fn more_torque_never_lowers_gradeability(
        v in vehicle(),
        g in gearbox(),
        t1 in -2_000.0..2_000.0f64,
        dt in 0.0..2_000.0f64,
        speed in 0.0..30.0f64,
    ) {
        let t2 = t1 + dt;
        // Torques beyond what any grade (or a vertical descent) takes are errors; compare the
        // pairs the model answers.
        if let (Ok(g1), Ok(g2)) = (
            gradeability_pct(&v, &g, t1, speed),
            gradeability_pct(&v, &g, t2, speed),
        ) {
            prop_assert!(g1.is_finite() && g2.is_finite());
            prop_assert!(
                g2 >= g1 - 1e-9 * (1.0 + g1.abs()),
                "T {t1} -> {t2} N·m lowered the gradeability {g1} -> {g2} %"
            );
        }
    }

    /// Eq. (6): |mean| ≤ RMS ≤ peak for any piecewise-constant cycle.
    #[test]
    fn rms_is_between_mean_and_peak(c in cycle()) {
        let rms = duty::rms(&c).unwrap();
        let peak = duty::peak(&c).unwrap();
        let mean = duty::mean(&c).unwrap();
        prop_assert!(rms <= peak * (1.0 + 1e-12), "rms {rms} > peak {peak}");
        prop_assert!(rms >= mean.abs() * (1.0 - 1e-12), "rms {rms} < |mean| {}", mean.abs());
    }

    /// Eq. (6) is homogeneous: scaling every value by k scales the RMS by |k|.
    #[test]
    fn rms_scales_with_the_absolute_factor(c in cycle(), k in -1e3..1e3f64) {
        let scaled: Vec<Segment> = c.iter().map(|s| Segment::new(s.duration_s, k * s.value)).collect();
        let (r, rk) = (duty::rms(&c).unwrap(), duty::rms(&scaled).unwrap());
        prop_assert!(rel_close(rk, k.abs() * r, 1e-12), "rms(k·x) = {rk}, |k|·rms(x) = {}", k.abs() * r);
    }

    /// Eq. (4)–(6) for the fan: with a fixed acceleration fraction every torque of the cycle is
    /// ∝ ω², so the RMS torque scales with the set-point squared.
    #[test]
    fn fan_rms_scales_with_the_set_point_squared(
        k_open in 1e-6..1e-2f64,
        damped in 0.0..=1.0f64,
        period in 1.0..1_000.0f64,
        open in 0.0..=1.0f64,
        accel_share in 0.0..=1.0f64,
        factor in 1.01..10.0f64,
        w in 10.0..1_000.0f64,
        c in 0.1..10.0f64,
    ) {
        let load = FanLoad { k_open, k_damped: damped * k_open };
        let duty = FanDuty {
            period_s: period,
            open_fraction: open,
            accel_torque_factor: factor,
            accel_fraction: Some(accel_share * (1.0 - open)),
        };
        let r1 = fan::rms_torque_nm(&load, &duty, w, 1.0).unwrap();
        let r2 = fan::rms_torque_nm(&load, &duty, c * w, 1.0).unwrap();
        prop_assert!(rel_close(r2, c * c * r1, 1e-12), "{r2} vs {c}²·{r1}");
    }

    /// Eq. (12): the sum of the consumers' RMS powers is at least the RMS of their summed
    /// profile (Minkowski), for all consumers and for the intermittent ones alone.
    #[test]
    fn hydraulic_eq12_sum_bounds_the_true_rms(s in scenario()) {
        let h = hydraulic::size(&s).unwrap();
        let tol = |x: f64| 1e-9 * (1.0 + x.abs());
        prop_assert!(h.p_rms_total_w >= h.p_rms_of_sum_w - tol(h.p_rms_of_sum_w),
            "eq. 12 {} < true RMS {}", h.p_rms_total_w, h.p_rms_of_sum_w);
        prop_assert!(h.p_rms_intermittent_w >= h.p_rms_of_intermittent_sum_w - tol(h.p_rms_of_intermittent_sum_w));
        prop_assert!(h.p_peak_total_w >= h.p_rms_of_sum_w - tol(h.p_rms_of_sum_w));
    }

    /// Energy balance of the loss model: drawn − returned = shaft + losses (1e-9 relative) for
    /// a calibrated catalog motor over any mission that motors, brakes and reverses.
    #[test]
    fn mission_energy_balances(
        i in 0usize..1_000,
        samples in prop::collection::vec((1e-3..10.0f64, -1.0..=1.0f64, -1.0..=1.0f64), 2..40),
        temp in 20.0..150.0f64,
    ) {
        let (motor, model) = &calibrated()[i % calibrated().len()];
        let mut t = 0.0;
        let points: Vec<OperatingPoint> = samples
            .iter()
            .map(|&(dt, tq, w)| {
                t += dt;
                OperatingPoint::new(t, tq * motor.peak_torque_nm, w * motor.max_speed_rad_s)
            })
            .collect();
        let e = mission_energy(model, &points, temp).unwrap();
        let scale = e.dc_drawn_j + e.dc_returned_j + e.shaft_motoring_j + e.shaft_braking_j + e.losses_j;
        let imbalance = e.dc_net_j() - (e.shaft_j + e.losses_j);
        prop_assert!(imbalance.abs() <= 1e-9 * scale, "imbalance {imbalance} J of {scale} J");
        prop_assert!(e.losses_j >= 0.0 && e.dc_drawn_j >= 0.0 && e.dc_returned_j >= 0.0);
        prop_assert!((e.shaft_motoring_j - e.shaft_braking_j - e.shaft_j).abs() <= 1e-9 * scale);
    }

    /// Pareto front: no point of the front dominates another, every finite input is matched or
    /// dominated by a front point, the front is a subset of the input, and it does not depend
    /// on the input order.
    #[test]
    fn pareto_front_is_non_dominated_complete_and_order_free(
        (v, shuffled) in prop::collection::vec(objective(), 0..60)
            .prop_flat_map(|v| (Just(v.clone()), Just(v).prop_shuffle()))
    ) {
        let points = |v: &[(f64, f64, usize)]| -> Vec<Point<usize>> {
            v.iter().map(|&(a, b, key)| Point::two(a, b, key)).collect()
        };
        let f = front(points(&v));
        let dominates = |x: &Point<usize>, y: &Point<usize>| {
            x.v[0] <= y.v[0] && x.v[1] <= y.v[1] && (x.v[0] < y.v[0] || x.v[1] < y.v[1])
        };
        for x in &f {
            prop_assert!(x.v[0].is_finite() && x.v[1].is_finite());
            prop_assert!(v.iter().any(|&(a, b, key)| key == x.key && a.total_cmp(&x.v[0]).is_eq() && b.total_cmp(&x.v[1]).is_eq()));
            for y in &f {
                prop_assert!(!dominates(x, y), "{x:?} dominates {y:?} on the front");
            }
        }
        for &(a, b, _) in v.iter().filter(|p| p.0.is_finite() && p.1.is_finite()) {
            prop_assert!(f.iter().any(|x| x.v[0] <= a && x.v[1] <= b), "({a}, {b}) is not covered");
        }
        prop_assert_eq!(&f, &front(points(&shuffled)));
        prop_assert_eq!(&f, &front(f.clone()));
    }
}

/// Objectives on a coarse grid (so ties and duplicates happen), sometimes NaN or infinite, with
/// keys drawn from a small set (so equal points with equal keys happen too). No `-0.0`: see
/// [`pareto_front_with_signed_zero`].
fn objective() -> impl Strategy<Value = (f64, f64, usize)> {
    let coord = prop_oneof![
        20 => (0u8..12).prop_map(f64::from),
        2 => -1e3..1e3f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
    ];
    (coord.clone(), coord, 0usize..80)
}

/// Found by the property above when `-0.0` was among the objectives: `front` sorted by
/// `total_cmp`, which puts `-0.0` before `0.0`, so `(0, 0)` did not remove `(-0, 1)`, which it
/// dominates. Fixed by normalising `-0.0` to `0.0` before sorting.
#[test]
fn pareto_front_with_signed_zero() {
    let f = front(vec![Point::two(-0.0, 1.0, 1), Point::two(0.0, 0.0, 0)]);
    let keys: Vec<usize> = f.iter().map(|p| p.key).collect();
    assert_eq!(keys, [0], "(0, 0) dominates (-0, 1)");
}

/// A valid hydraulic scenario: continuous consumers and intermittent ones whose pulses do not
/// overlap and lie inside the period.
fn scenario() -> impl Strategy<Value = HydraulicScenario> {
    let continuous = (0.0..5_000.0f64).prop_map(|power_w| ConsumerLoad::Continuous { power_w });
    let intermittent =
        prop::collection::vec((0.0..1.0f64, 0.0..5_000.0f64), 1..8).prop_map(|cuts| {
            // Sorted cut points in [0, 1] taken in pairs (start, end) as fractions of the period.
            let mut xs: Vec<f64> = cuts.iter().map(|c| c.0).collect();
            xs.sort_by(f64::total_cmp);
            let pulses = xs
                .chunks_exact(2)
                .zip(&cuts)
                .filter(|(p, _)| p[1] > p[0])
                .map(|(p, &(_, power_w))| Pulse {
                    start_s: p[0],
                    duration_s: p[1] - p[0],
                    power_w,
                })
                .collect::<Vec<_>>();
            ConsumerLoad::Intermittent { pulses }
        });
    (
        1.0..1_000.0f64,
        prop::collection::vec(prop_oneof![continuous, intermittent], 1..10),
    )
        .prop_map(|(period_s, loads)| HydraulicScenario {
            name: "prop".into(),
            period_s,
            consumers: loads
                .into_iter()
                .enumerate()
                .map(|(i, load)| Consumer {
                    name: format!("c{i}"),
                    load: scale_pulses(load, period_s),
                })
                .collect(),
        })
        .prop_filter("at least one pulse per intermittent consumer", |s| {
            s.consumers.iter().all(|c| match &c.load {
                ConsumerLoad::Intermittent { pulses } => !pulses.is_empty(),
                ConsumerLoad::Continuous { .. } => true,
            })
        })
}

fn scale_pulses(load: ConsumerLoad, period_s: f64) -> ConsumerLoad {
    match load {
        ConsumerLoad::Intermittent { pulses } => {
            // Rounding may make a scaled pulse end past the period or past the next start:
            // drop those.
            let mut last_end = 0.0;
            let mut out = Vec::new();
            for p in pulses {
                let q = Pulse {
                    start_s: p.start_s * period_s,
                    duration_s: p.duration_s * period_s,
                    power_w: p.power_w,
                };
                if q.duration_s > 0.0 && q.start_s >= last_end && q.end_s() <= period_s {
                    last_end = q.end_s();
                    out.push(q);
                }
            }
            ConsumerLoad::Intermittent { pulses: out }
        }
        other => other,
    }
}

/// Every motor of the shipped catalog whose losses calibrate, with its loss model.
fn calibrated() -> &'static [(Motor, LossModel)] {
    static MODELS: OnceLock<Vec<(Motor, LossModel)>> = OnceLock::new();
    MODELS.get_or_init(|| {
        let catalog = Catalog::load(Path::new("catalogs/motors.csv")).unwrap();
        let out: Vec<(Motor, LossModel)> = catalog
            .motors()
            .iter()
            .filter_map(|m| {
                LossModel::from_motor(m, &CalibrationSettings::default())
                    .ok()
                    .map(|c| (m.clone(), c.model))
            })
            .collect();
        assert!(out.len() >= 10, "only {} motors calibrate", out.len());
        out
    })
}

/// The catalog (loaded once).
fn motors() -> &'static Catalog {
    static C: OnceLock<Catalog> = OnceLock::new();
    C.get_or_init(|| Catalog::load(Path::new("catalogs/motors.csv")).unwrap())
}

proptest! {
    #![proptest_config(config(48))]

    /// The shaft torque of a simulated traction drive never leaves its peak envelope at the
    /// present speed (motoring or regenerating), whatever the motor, ratio, mass and random
    /// road (the 500.007 N·m on a 500 N·m motor was a lag overshooting its command).
    #[test]
    fn traction_torque_stays_in_the_envelope(
        k in 0usize..1000,
        ratio in 4.0..20.0f64,
        mass in 1500.0..9000.0f64,
        seed in 0u64..1000,
    ) {
        use motorsizer::sim::{RandomRoadSettings, RoadProfile, TractionLoopParams,
            TractionLoopSettings, TractionRunOptions, run_traction};
        let c = motors();
        let m = &c.motors()[k % c.motors().len()];
        let vehicle = Vehicle { mass_kg: mass, ..Vehicle::paper_sweeper() };
        let gearbox = Gearbox { ratio, ..Gearbox::paper_sweeper() };
        let p = TractionLoopParams::from_motor(m, vehicle, gearbox, &TractionLoopSettings {
            max_regen_force_n: Some(0.3 * vehicle.weight_n()),
            ..Default::default()
        }).unwrap();
        let road = RoadProfile::random(&RandomRoadSettings {
            mission_s: 120.0,
            seed,
            change_interval_s: 5.0,
            ..Default::default()
        }).unwrap();
        let run = run_traction(&p, &road, &TractionRunOptions {
            keep_trace: true,
            ..Default::default()
        });
        // A motor too small to hold the vehicle on the grade lets it run away backwards: the
        // run ends as `Diverged` (a design's numerical verdict), with no trace to check.
        prop_assume!(!matches!(run, Err(motorsizer::sim::SimError::Diverged { .. })));
        let run = run.unwrap();
        let env = m.peak_envelope();
        for r in run.trace.as_ref().unwrap() {
            let lim = env.torque_at(motorsizer::units::rpm_to_rad_s(r.motor_speed_rpm));
            prop_assert!(r.torque_nm.abs() <= lim * (1.0 + 1e-12),
                "{}: {} N·m at {} rpm, envelope {} N·m", m.id, r.torque_nm,
                r.motor_speed_rpm, lim);
        }
        prop_assert!(run.summary.peak_torque_nm <= env.torque_nm * (1.0 + 1e-12));
    }

    /// The same for the fan loop on a motor's peak envelope: the shaft torque never exceeds
    /// the limit at the present speed, for any set-point, inertia and acceleration limit.
    #[test]
    fn fan_torque_stays_in_the_envelope(
        k in 0usize..1000,
        setpoint_rpm in 1000.0..4500.0f64,
        inertia in 0.05..5.0f64,
    ) {
        use motorsizer::sim::{FanLoopParams, FanRunOptions, TorqueLimit, run_fan};
        let c = motors();
        let m = &c.motors()[k % c.motors().len()];
        let env = m.peak_envelope();
        let paper = FanLoopParams::paper();
        let p = FanLoopParams {
            inertia_kgm2: inertia,
            speed_setpoint_rad_s: motorsizer::units::rpm_to_rad_s(setpoint_rpm),
            torque_limit: TorqueLimit { fixed_nm: None, envelope: Some(env) },
            startup_s: Some(30.0),
            duty: FanDuty { period_s: 60.0, ..paper.duty },
            ..paper
        };
        let run = run_fan(&p, &FanRunOptions { keep_trace: true, ..Default::default() }).unwrap();
        for r in run.trace.as_ref().unwrap() {
            let lim = env.torque_at(motorsizer::units::rpm_to_rad_s(r.motor_speed_rpm));
            prop_assert!(r.torque_nm.abs() <= lim * (1.0 + 1e-12),
                "{}: {} N·m at {} rpm, envelope {} N·m", m.id, r.torque_nm,
                r.motor_speed_rpm, lim);
        }
    }
}
