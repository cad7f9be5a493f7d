//! The closed-loop fan drive against the paper's closed forms (eq. (6), eq. (8)).

use motorsizer::sim::{
    DormandPrince45, Euler, FanLoopParams, FanRun, FanRunOptions, PiGains, Tolerance, run_fan,
    run_fan_with, write_trace_csv,
};
use motorsizer::units::rpm_to_rad_s;

/// The paper's fan: k₁ = 14500/(3500π/30)³, k₂ = 0.7 k₁, J = 1 kg·m², 3300 min⁻¹,
/// 460 s period open 20 %, limit 1.5·k₁·ω_sp².
fn paper() -> FanLoopParams {
    let p = FanLoopParams::paper();
    let k1 = 14_500.0 / (3500.0 * std::f64::consts::PI / 30.0_f64).powi(3);
    assert!((p.load.k_open - k1).abs() < 1e-15 && (p.load.k_damped - 0.7 * k1).abs() < 1e-15);
    assert!((p.speed_setpoint_rad_s - rpm_to_rad_s(3300.0)).abs() < 1e-12);
    p
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Eq. (8) of the paper, written out: Δt = J·(artanh(√(k/M)·ω₂) − artanh(√(k/M)·ω₁))/√(M·k).
fn eq8(j: f64, k: f64, m: f64, w1: f64, w2: f64) -> f64 {
    let r = (k / m).sqrt();
    j * ((r * w2).atanh() - (r * w1).atanh()) / (m * k).sqrt()
}

/// First time the motor speed reaches `w_rad_s` (linear interpolation in the trace).
fn time_to_reach(run: &FanRun, w_rad_s: f64) -> f64 {
    let tr = run.trace.as_ref().unwrap();
    let w_rpm = motorsizer::units::rad_s_to_rpm(w_rad_s);
    for pair in tr.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        if b.motor_speed_rpm >= w_rpm {
            let th = (w_rpm - a.motor_speed_rpm) / (b.motor_speed_rpm - a.motor_speed_rpm);
            return a.time_s + th * (b.time_s - a.time_s);
        }
    }
    f64::INFINITY
}

#[test]
fn startup_at_the_torque_limit_matches_eq8() {
    let mut p = paper();
    // Small lag, large gain: the command saturates all the way up.
    p.lag.tau_s = 0.001;
    p.controller.gains = PiGains {
        kp: 200.0,
        ki: 200.0 / 0.05,
        tracking_time_s: 0.05,
    };
    p.startup_s = Some(12.0);
    p.periods = 0;
    let run = run_fan(
        &p,
        &FanRunOptions {
            keep_trace: true,
            ..Default::default()
        },
    )
    .unwrap();
    let w_sp = p.speed_setpoint_rad_s;
    let m = 1.5 * p.load.k_open * w_sp * w_sp;
    let want = eq8(1.0, p.load.k_open, m, 0.0, w_sp);
    let got = time_to_reach(&run, w_sp);
    eprintln!("start-up {got} s vs eq. (8) {want} s");
    assert!(
        rel(got, want) < 0.005,
        "start-up {got} s vs eq. (8) {want} s"
    );
    // Saturated at the limit during the start-up, never above it.
    assert!((run.summary.peak_torque_nm - m).abs() / m < 1e-3);
    assert!(run.summary.time_at_limit_s > 0.95 * want);
}

#[test]
fn rms_over_whole_cycles_matches_eq6() {
    let mut p = paper();
    p.periods = 3;
    let probe = run_fan(&p, &FanRunOptions::default()).unwrap();
    let run = run_fan(
        &p,
        &FanRunOptions {
            window_from_s: Some(probe.startup_s),
            ..Default::default()
        },
    )
    .unwrap();
    let w = p.speed_setpoint_rad_s;
    let (m1, m2) = (p.load.k_open * w * w, p.load.k_damped * w * w);
    let f = p.duty.open_fraction;
    // Eq. (6) with T₁ = f·period at k₁ω², T₂ = (1 − f)·period at k₂ω².
    let eq6 = ((f * m1 * m1 + (1.0 - f) * m2 * m2) / 1.0).sqrt();
    let got = run.summary.rms_torque_nm;
    // The residual is the transients at each damper switch: the load steps by 0.3·k₁ω²
    // (≈ 10.6 N·m) and the PI needs a few T_i (≈ 0.5 s) to restore the speed, a fraction of
    // about 10⁻³ of a 460 s period; plus the small offset left by the start-up.
    eprintln!("RMS {got} N·m vs eq. (6) {eq6} N·m, steps {}", run.steps);
    assert!(rel(got, eq6) < 0.01, "RMS {got} N·m vs eq. (6) {eq6} N·m");
    assert!((run.summary.duration_s - 3.0 * p.duty.period_s).abs() < 1e-6);
}

#[test]
fn halving_the_step_changes_peak_and_rms_below_0_1_percent() {
    let p = paper();
    let a = run_fan(&p, &FanRunOptions::default()).unwrap();
    let b = run_fan(
        &p,
        &FanRunOptions {
            step_s: Some(0.5 * a.step_s),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(rel(a.summary.peak_torque_nm, b.summary.peak_torque_nm) < 1e-3);
    assert!(rel(a.summary.rms_torque_nm, b.summary.rms_torque_nm) < 1e-3);
}

#[test]
fn default_step_is_within_0_1_percent_of_a_1ms_reference() {
    let p = paper();
    let d = run_fan(&p, &FanRunOptions::default()).unwrap();
    assert!(
        d.step_s > 0.001,
        "the default step {} s is not coarser than 1 ms",
        d.step_s
    );
    let r = run_fan(
        &p,
        &FanRunOptions {
            step_s: Some(0.001),
            ..Default::default()
        },
    )
    .unwrap();
    let (s, q) = (d.summary, r.summary);
    assert!(rel(s.peak_torque_nm, q.peak_torque_nm) < 1e-3);
    assert!(rel(s.rms_torque_nm, q.rms_torque_nm) < 1e-3);
    assert!(rel(s.energy_motoring_j, q.energy_motoring_j) < 1e-3);
}

#[test]
fn adaptive_dormand_prince_is_within_0_1_percent_of_the_1ms_reference() {
    let p = paper();
    let a = run_fan_with(
        &p,
        &FanRunOptions {
            adaptive: Some(Tolerance::default()),
            ..Default::default()
        },
        &DormandPrince45,
    )
    .unwrap();
    let r = run_fan(
        &p,
        &FanRunOptions {
            step_s: Some(0.001),
            ..Default::default()
        },
    )
    .unwrap();
    let (s, q) = (a.summary, r.summary);
    eprintln!("adaptive: {} steps; {:?} vs {:?}", a.steps, s, q);
    assert!(a.steps < r.steps / 20);
    assert!(rel(s.peak_torque_nm, q.peak_torque_nm) < 1e-3);
    assert!(rel(s.rms_torque_nm, q.rms_torque_nm) < 1e-3);
    assert!(rel(s.energy_motoring_j, q.energy_motoring_j) < 1e-3);
    assert!((s.max_speed_error - q.max_speed_error).abs() < 1e-2 * q.max_speed_error);
}

fn overshoot_rad_s(p: &FanLoopParams) -> f64 {
    let run = run_fan(
        p,
        &FanRunOptions {
            keep_trace: true,
            ..Default::default()
        },
    )
    .unwrap();
    let max_rpm = run
        .trace
        .unwrap()
        .iter()
        .filter(|r| r.time_s < run.startup_s)
        .map(|r| r.motor_speed_rpm)
        .fold(0.0, f64::max);
    rpm_to_rad_s(max_rpm) - p.speed_setpoint_rad_s
}

#[test]
fn anti_windup_reduces_overshoot() {
    let mut p = paper();
    p.periods = 0;
    let with = overshoot_rad_s(&p);
    p.controller.anti_windup = false;
    let without = overshoot_rad_s(&p);
    let w_sp = p.speed_setpoint_rad_s;
    eprintln!("overshoot: with {with} rad/s, without {without} rad/s");
    assert!(with < 0.01 * w_sp, "with anti-windup: {with} rad/s");
    assert!(without > 0.03 * w_sp, "wound up: {without} rad/s");
    assert!(without > 10.0 * with.max(1e-3));
}

#[test]
fn trace_is_byte_identical_between_runs() {
    let mut p = paper();
    p.duty.period_s = 20.0;
    let opts = FanRunOptions {
        keep_trace: true,
        ..Default::default()
    };
    let csv = |_: ()| {
        let mut buf = Vec::new();
        write_trace_csv(
            run_fan(&p, &opts).unwrap().trace.as_ref().unwrap(),
            &mut buf,
        )
        .unwrap();
        buf
    };
    let (a, b) = (csv(()), csv(()));
    assert_eq!(a, b);
    let header = String::from_utf8(a[..120].to_vec()).unwrap();
    assert!(header.starts_with(
        "time_s,speed_ref_rpm,motor_speed_rpm,torque_cmd_nm,torque_nm,load_torque_nm,damper_open,power_kw\n"
    ));
}

#[test]
fn euler_reference_agrees_roughly_and_energy_is_consistent() {
    let mut p = paper();
    p.duty.period_s = 30.0;
    let rk = run_fan(&p, &FanRunOptions::default()).unwrap();
    let eu = run_fan_with(
        &p,
        &FanRunOptions {
            step_s: Some(1e-4),
            ..Default::default()
        },
        &Euler,
    )
    .unwrap();
    assert!(rel(rk.summary.rms_torque_nm, eu.summary.rms_torque_nm) < 1e-2);
    assert!(rk.summary.energy_regen_j <= 0.0);
    // Shaft energy ≈ mean torque × speed × time at steady state: bounded by peak power × time.
    let bound = rk.summary.peak_torque_nm * p.speed_setpoint_rad_s * rk.summary.duration_s;
    assert!(rk.summary.energy_motoring_j > 0.0 && rk.summary.energy_motoring_j < bound);
}
