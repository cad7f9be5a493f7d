//! The traction loop's exact propagator (`run_traction`) against the reference integrators
//! (`run_traction_with`: RK4 at a fixed 1 ms step, and ROS34PW2 adaptive on every step):
//! peak torque, RMS torque, shaft and wheel energy, the DC energy of the trace (through the
//! motor's loss model, as the energy check reads it) and the winding peak of the thermal check
//! within 0.1 % on the paper study's missions, on missions of the default study
//! (`studies/sweeper.toml`), and on a user cycle with limit events (the top speed's sliding
//! mode on the 835 s urban cycle; torque saturation on a 14.2 % climb).

use std::path::Path;

use motorsizer::catalog::{Catalog, Motor};
use motorsizer::losses::{CalibrationSettings, LossModel, OperatingPoint, mission_energy};
use motorsizer::sim::{
    RandomRoadSettings, Rk4, RoadProfile, Ros34Pw2, TractionLoopParams, TractionLoopSettings,
    TractionRun, TractionRunOptions, run_traction, run_traction_with,
};
use motorsizer::simulate;
use motorsizer::study::{RoadSource, Study};
use motorsizer::sweep::mission::{bin, samples};
use motorsizer::thermal::{ThermalModel, ThermalSettings};
use motorsizer::traction::{Gearbox, Vehicle};
use motorsizer::units::rpm_to_rad_s;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn catalog() -> Catalog {
    Catalog::load(&root().join("catalogs/motors.csv")).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-12)
}

fn traced() -> TractionRunOptions {
    TractionRunOptions {
        keep_trace: true,
        ..Default::default()
    }
}

/// The 1 ms RK4 reference.
fn reference(p: &TractionLoopParams, profile: &RoadProfile) -> TractionRun {
    let o = TractionRunOptions {
        step_s: Some(1e-3),
        adaptive: None,
        ..traced()
    };
    run_traction_with(p, profile, &o, &Rk4).unwrap()
}

/// The winding peak of the thermal check of a run (10 s windows, periodic steady state), °C
/// above the sink.
fn winding_rise_k(motor: &Motor, run: &TractionRun) -> f64 {
    let model = ThermalModel::from_motor(motor, &ThermalSettings::default()).unwrap();
    let segments = bin(&samples(run.trace.as_ref().unwrap()), 10.0);
    let check = model.check_cycle(&segments).unwrap();
    check.peak_winding_c - model.params.sink_temp_c
}

/// Net DC energy of a run's trace through the motor's calibrated loss model (as the energy
/// check reads the trace), J.
fn dc_energy_j(motor: &Motor, run: &TractionRun) -> f64 {
    let losses = LossModel::from_motor(motor, &CalibrationSettings::default()).unwrap();
    let rows = run.trace.as_ref().unwrap().iter();
    let points: Vec<OperatingPoint> = rows
        .map(|r| OperatingPoint::new(r.time_s, r.torque_nm, rpm_to_rad_s(r.motor_speed_rpm)))
        .collect();
    mission_energy(&losses.model, &points, losses.eval_winding_temp_c)
        .unwrap()
        .dc_net_j()
}

/// Peak, RMS, shaft and wheel energy, the DC energy of the trace and the winding peak of
/// `run` within 0.1 % of `reference`.
fn assert_close(what: &str, motor: &Motor, run: &TractionRun, reference: &TractionRun) {
    let (s, q) = (run.summary, reference.summary);
    let pairs = [
        ("peak torque", s.peak_torque_nm, q.peak_torque_nm),
        ("RMS torque", s.rms_torque_nm, q.rms_torque_nm),
        ("shaft energy", s.energy_motoring_j, q.energy_motoring_j),
        (
            "wheel energy",
            run.energy.wheel_net_j(),
            reference.energy.wheel_net_j(),
        ),
        (
            "DC energy of the trace",
            dc_energy_j(motor, run),
            dc_energy_j(motor, reference),
        ),
        (
            "winding peak",
            winding_rise_k(motor, run),
            winding_rise_k(motor, reference),
        ),
    ];
    for (name, a, b) in pairs {
        eprintln!("{what}: {name} {a} vs {b} ({:.2e})", rel(a, b));
    }
    for (name, a, b) in pairs {
        assert!(rel(a, b) < 1e-3, "{what}: {name} {a} vs reference {b}");
    }
    // The regenerated energy is small or zero on uphill missions: against the larger of it
    // and the motoring energy.
    let regen = (s.energy_regen_j - q.energy_regen_j).abs();
    let scale = q.energy_regen_j.abs().max(q.energy_motoring_j);
    assert!(regen < 1e-3 * scale, "{what}: regen {regen} of {scale}");
}

fn paper_params(motor: &Motor) -> TractionLoopParams {
    TractionLoopParams::from_motor(
        motor,
        Vehicle::paper_sweeper(),
        Gearbox::paper_sweeper(),
        &TractionLoopSettings::default(),
    )
    .unwrap()
}

#[test]
fn paper_missions_match_the_1ms_reference() {
    let c = catalog();
    let motor = c.get("emrax-268-mv-cc").unwrap();
    let p = paper_params(motor);
    for seed in [0, 1] {
        let profile = RoadProfile::random(&RandomRoadSettings {
            seed,
            ..Default::default()
        })
        .unwrap();
        let run = run_traction(&p, &profile, &traced()).unwrap();
        let rosenbrock = run_traction_with(&p, &profile, &traced(), &Ros34Pw2).unwrap();
        eprintln!(
            "seed {seed}: {} steps, ROS34PW2 {}",
            run.steps, rosenbrock.steps
        );
        assert!(
            run.steps < rosenbrock.steps,
            "fewer steps than the integrator"
        );
        assert_close(
            &format!("paper seed {seed}"),
            motor,
            &run,
            &reference(&p, &profile),
        );
    }
}

/// A design of the default study at the study's lowest bus voltage.
fn sweeper_design(
    motor_id: &str,
    ratio: f64,
    road: Option<&str>,
) -> (Motor, TractionLoopParams, RoadProfile) {
    let mut s = Study::load(&root().join("studies/sweeper.toml")).unwrap();
    let c = Catalog::load(&s.catalog_path).unwrap();
    let m = c.get(motor_id).unwrap();
    let m = s
        .bus
        .as_ref()
        .map_or_else(|| m.clone(), |b| m.at_dc_voltage(b.min_v));
    let vehicle = s.vehicle.unwrap();
    let sim = s.simulation;
    let seed = s.seed;
    let t = s.traction_mut().unwrap();
    if let Some(r) = road {
        t.road = RoadSource::Csv(root().join(r));
    }
    let p = simulate::traction_params(&vehicle, t, &sim, &m, Some(ratio)).unwrap();
    let profile = simulate::road_profile(t, simulate::profile_seed(seed, 3)).unwrap();
    (m, p, profile)
}

#[test]
fn default_study_missions_match_the_1ms_reference() {
    // The chosen design of the default study, and a lighter one near its limits.
    for (motor, ratio) in [("emrax-348-lv-lc", 9.5), ("emrax-228-mv-lc", 12.0)] {
        let (m, p, profile) = sweeper_design(motor, ratio, None);
        let run = run_traction(&p, &profile, &traced()).unwrap();
        assert_close(
            &format!("sweeper {motor} i {ratio}"),
            &m,
            &run,
            &reference(&p, &profile),
        );
    }
}

#[test]
fn a_user_cycle_at_the_top_speed_matches_the_1ms_reference() {
    // The 835 s urban cycle on the EMRAX 348 HV LC at i = 7: its top speed (68 km/h) limits
    // the vehicle for three phases (the sliding mode and its events), with speed ramps.
    let (m, p, profile) = sweeper_design(
        "emrax-348-hv-lc",
        7.0,
        Some("tests/data/cycles/urban-835s.csv"),
    );
    let run = run_traction(&p, &profile, &traced()).unwrap();
    assert_close("urban 835 s", &m, &run, &reference(&p, &profile));
}

#[test]
fn torque_saturation_on_a_climb_matches_the_1ms_reference() {
    // 5 km/h up to a 14.2 % grade in 1 s, held 39 s, and down again, on a motor (peak
    // 230 N·m) that holds this grade only just: the climb's transient saturates the torque
    // for about 5 s (command clamped, anti-windup winding back, then released) before the
    // loop settles below the limit; the vehicle does not roll back.
    let c = catalog();
    let motor = c.get("emrax-228-mv-lc").unwrap();
    let p = paper_params(motor);
    let csv = "time_s,speed_kmh,grade_pct\n0,5,0\n20,5,0\n21,5,14.2\n60,5,14.2\n61,5,0\n100,5,0\n";
    let profile = RoadProfile::from_csv_reader(csv.as_bytes(), "ramp.csv").unwrap();
    let run = run_traction(&p, &profile, &traced()).unwrap();
    let r = reference(&p, &profile);
    let slowest = |x: &TractionRun| {
        let rows = x.trace.as_ref().unwrap().iter();
        rows.filter(|row| row.time_s > 20.0)
            .map(|row| row.speed_kmh)
            .fold(f64::INFINITY, f64::min)
    };
    eprintln!(
        "at the limit {} s; slowest after 20 s {} km/h",
        r.summary.time_at_limit_s,
        slowest(&r)
    );
    assert!(
        r.summary.time_at_limit_s > 6.0 && slowest(&r) > 1.0,
        "the climb saturates the torque, the vehicle holds"
    );
    assert_close("14.2 % ramp", motor, &run, &r);
    // Time at the limit is an indicator integral, resolved to a fraction of a step: 1 %.
    let (a, b) = (run.summary.time_at_limit_s, r.summary.time_at_limit_s);
    assert!(rel(a, b) < 1e-2, "time at the limit {a} vs {b} s");
}

/// The phases of the default study's shift (speed ramps, stops and the grades of a hilly
/// town): every figure within 0.1 % but the peak torque, which is at the end of a speed ramp,
/// in a stretch the adaptive integrator takes: there ROS34PW2 alone finds the same peak
/// (its steps, not the 1 ms grid), 0.14 % below the reference; within 0.2 %, and equal to
/// ROS34PW2's within 1e-6. (docs/performance.md.)
#[test]
fn the_default_studys_route_cycles_match_the_1ms_reference() {
    for cycle in [
        "studies/cycles/sweeper-transport-out.csv",
        "studies/cycles/sweeper-sweeping-loop.csv",
    ] {
        let (m, p, profile) = sweeper_design("emrax-348-lv-lc", 6.0, Some(cycle));
        let r = reference(&p, &profile);
        let ros = run_traction_with(&p, &profile, &traced(), &Ros34Pw2).unwrap();
        let run = run_traction(&p, &profile, &traced()).unwrap();
        let (peak, ros_peak, ref_peak) = (
            run.summary.peak_torque_nm,
            ros.summary.peak_torque_nm,
            r.summary.peak_torque_nm,
        );
        assert!(
            rel(peak, ref_peak) < 2e-3,
            "{cycle}: peak {peak} vs {ref_peak}"
        );
        assert!(
            rel(peak, ros_peak) < 1e-6 || rel(peak, ref_peak) < 1e-3,
            "{cycle}: peak {peak}, ROS34PW2 {ros_peak}"
        );
        let mut run = run;
        run.summary.peak_torque_nm = ref_peak;
        assert_close(cycle, &m, &run, &r);
    }
}

/// Steeper grade ramps than Table 2's 2 %/s (a study's `max_rate_pct_s`), whose kinks leave
/// the loop a sharper transient: the propagator's first step at a kink shortens where the
/// trace's straight line would miss it (unchecked 4 s first steps gave up to 4.5e-3 on the
/// winding peak at 20 %/s over seeds 100–105; these missions are now within 1.6e-4), and a
/// gentler ramp at a higher speed.
#[test]
fn steep_grade_ramps_match_the_1ms_reference() {
    let c = catalog();
    let motor = c.get("emrax-268-mv-cc").unwrap();
    let p = paper_params(motor);
    for (rate, kmh) in [(20.0, 5.0), (100.0, 10.0), (5.0, 30.0)] {
        let profile = RoadProfile::random(&RandomRoadSettings {
            max_rate_pct_s: rate,
            speed_kmh: kmh,
            mission_s: 900.0,
            ..Default::default()
        })
        .unwrap();
        let run = run_traction(&p, &profile, &traced()).unwrap();
        let what = format!("{rate} %/s at {kmh} km/h");
        assert_close(&what, motor, &run, &reference(&p, &profile));
    }
}
