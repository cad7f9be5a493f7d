//! Section 2 of the paper as worked examples: the Table 1 sweeper (with the corrected c_rr)
//! and the chosen EMRAX 268 MV CC motor (250 N·m continuous, 500 N·m peak) at i = 10.
//!
//! Reference numbers were computed independently (bisection in Python on the same force
//! balance); tolerances are stated next to each assertion.

use std::f64::consts::FRAC_PI_2;

use motorsizer::PhysicsError;
use motorsizer::envelope::Envelope;
use motorsizer::optim::scalar::find_root;
use motorsizer::traction::{
    Gearbox, RatioBinding, Requirements, TopSpeedLimit, Vehicle, aero_drag_n,
    gradeability_closed_form_rad, gradeability_envelope_rad, gradeability_numeric_rad,
    gradeability_pct, motor_torque_for_force_nm, required_motor_torque_nm, road_load, sensitivity,
    top_speed_m_s, torque_vs_grade, torque_vs_speed, traction_force_n, usable_ratio_range,
};
use motorsizer::units::{
    grade_pct_to_rad, kmh_to_m_s, kw_to_w, m_s_to_kmh, rad_to_grade_pct, rpm_to_rad_s,
};

/// Table 1 of the paper, with c_rr = 0.015 instead of the misprinted 0.317, four wheels of
/// 2 kg·m² each, and standard gravity.
fn table1_vehicle() -> Vehicle {
    Vehicle {
        mass_kg: 4500.0,
        c_rr: 0.015,
        c_d: 0.65,
        frontal_area_m2: 2.5,
        air_density_kg_m3: 1.2,
        wheel_radius_m: 0.317,
        wheels_inertia_kgm2: 8.0,
        gravity_m_s2: 9.806_65,
    }
}

/// The existing gearbox, i = 10, with the assumed η = 0.95.
fn gearbox() -> Gearbox {
    Gearbox {
        ratio: 10.0,
        efficiency: 0.95,
    }
}

const ROTOR_INERTIA_KGM2: f64 = 0.0922;

/// EMRAX 268 MV CC, continuous: 250 N·m up to 107 kW / 250 N·m = 428 rad/s, 4500 rpm max.
fn emrax_cont() -> Envelope {
    Envelope {
        torque_nm: 250.0,
        corner_speed_rad_s: kw_to_w(107.0) / 250.0,
        max_speed_rad_s: rpm_to_rad_s(4500.0),
    }
}

/// EMRAX 268 MV CC, peak: 500 N·m up to 200 kW / 500 N·m = 400 rad/s, 4500 rpm max.
fn emrax_peak() -> Envelope {
    Envelope {
        torque_nm: 500.0,
        corner_speed_rad_s: kw_to_w(200.0) / 500.0,
        max_speed_rad_s: rpm_to_rad_s(4500.0),
    }
}

/// The paper's requirements: 15 % continuously, 30 % intermittently at 5 km/h, 50 km/h top.
fn paper_requirements() -> Requirements {
    Requirements {
        cont_grade_rad: grade_pct_to_rad(15.0),
        peak_grade_rad: grade_pct_to_rad(30.0),
        cleaning_speed_m_s: kmh_to_m_s(5.0),
        top_speed_m_s: kmh_to_m_s(50.0),
    }
}

#[test]
fn library_constructors_match_the_table1_fixture() {
    assert_eq!(Vehicle::paper_sweeper(), table1_vehicle());
    assert_eq!(Gearbox::paper_sweeper(), gearbox());
}

#[test]
fn flat_road_at_constant_speed_needs_only_rolling_and_aero() {
    // 20 km/h on the flat: c_rr·m·g = 662.0 N, ½·1.2·2.5·0.65·5.556² = 30.09 N.
    let v = table1_vehicle();
    let speed = kmh_to_m_s(20.0);
    let load = road_load(&v, &gearbox(), ROTOR_INERTIA_KGM2, speed, 0.0, 0.0).unwrap();
    assert!(load.grade_n.abs() < 1e-12 && load.inertia_n.abs() < 1e-12);
    assert!(
        (load.rolling_n - 661.948_875).abs() < 1e-6,
        "{}",
        load.rolling_n
    );
    assert!((load.aero_n - 30.092_592_6).abs() < 1e-6, "{}", load.aero_n);
    let t = required_motor_torque_nm(&v, &gearbox(), ROTOR_INERTIA_KGM2, speed, 0.0, 0.0).unwrap();
    // (662.0 + 30.1) N · 0.317 m / (10 · 0.95) = 23.09 N·m; 1e-9 N·m.
    let expected = (661.948_875 + 30.092_592_592_6) * 0.317 / 9.5;
    assert!((t - expected).abs() < 1e-9, "{t} vs {expected}");
}

#[test]
fn without_rolling_resistance_and_drag_gradeability_is_asin_f_over_mg() {
    let v = Vehicle {
        c_rr: 0.0,
        c_d: 0.0,
        ..table1_vehicle()
    };
    for frac in [-0.9, -0.3, 0.0, 0.05, 0.17, 0.5, 0.99] {
        let f = frac * v.weight_n();
        let exact = frac.asin();
        let closed = gradeability_closed_form_rad(&v, f, 3.0).unwrap();
        let numeric = gradeability_numeric_rad(&v, f, 3.0).unwrap();
        // 1e-14 rad is a few ulps (closed) and the root tolerance (numeric).
        assert!(
            (closed - exact).abs() < 1e-14,
            "{frac}: {closed} vs {exact}"
        );
        assert!(
            (numeric - exact).abs() < 1e-13,
            "{frac}: {numeric} vs {exact}"
        );
    }
}

#[test]
fn closed_form_and_numeric_gradeability_agree_from_breakaway_to_peak_torque() {
    // At 5 km/h, from the torque that just holds speed on the flat to the 500 N·m peak, in
    // 0.05 N·m steps. Tolerance 1e-9 on the grade as a fraction (tan α), i.e. 1e-7 in percent.
    let v = table1_vehicle();
    let g = gearbox();
    let speed = kmh_to_m_s(5.0);
    let flat_n = v.weight_n() * v.c_rr + aero_drag_n(&v, speed).unwrap();
    let t_min = motor_torque_for_force_nm(flat_n, &g, v.wheel_radius_m).unwrap();
    // The breakaway torque holds exactly zero grade (1e-12 rad).
    let f_min = traction_force_n(t_min, &g, v.wheel_radius_m).unwrap();
    assert!(
        gradeability_closed_form_rad(&v, f_min, speed)
            .unwrap()
            .abs()
            < 1e-12
    );
    let steps = ((500.0 - t_min) / 0.05).floor() as usize;
    let mut previous = f64::NEG_INFINITY;
    for k in 0..=steps + 1 {
        let t = (t_min + k as f64 * 0.05).min(500.0);
        let f = traction_force_n(t, &g, v.wheel_radius_m).unwrap();
        let closed = gradeability_closed_form_rad(&v, f, speed).unwrap();
        let numeric = gradeability_numeric_rad(&v, f, speed).unwrap();
        assert!(
            (closed.tan() - numeric.tan()).abs() < 1e-9,
            "T = {t} N·m: closed {closed} rad, numeric {numeric} rad"
        );
        // More torque never lowers the gradeability.
        assert!(closed >= previous, "T = {t} N·m: gradeability fell");
        previous = closed;
    }
}

#[test]
fn more_torque_never_lowers_gradeability_including_regeneration() {
    let v = table1_vehicle();
    let mut previous = f64::NEG_INFINITY;
    for k in -200..=200 {
        let t = 2.5 * k as f64;
        let p = gradeability_pct(&v, &gearbox(), t, kmh_to_m_s(5.0)).unwrap();
        assert!(p > previous, "T = {t} N·m: {p} % after {previous} %");
        previous = p;
    }
}

#[test]
fn regeneration_and_motoring_invert_each_other() {
    let g = gearbox();
    for k in -40..=40 {
        let f = 500.0 * k as f64;
        let t = motor_torque_for_force_nm(f, &g, 0.317).unwrap();
        let back = traction_force_n(t, &g, 0.317).unwrap();
        // Relative 1e-13.
        assert!(
            (back - f).abs() <= 1e-13 * f.abs().max(1.0),
            "{f} -> {t} -> {back}"
        );
        // Driving needs more motor torque than lossless, braking returns less to the motor.
        let lossless_nm = f * 0.317 / 10.0;
        if f > 0.0 {
            assert!(t > lossless_nm, "{f}");
        } else if f < 0.0 {
            assert!(t > lossless_nm && t < 0.0, "{f}");
        }
    }
}

#[test]
fn required_torque_at_the_gradeability_is_the_torque_used() {
    let v = table1_vehicle();
    let g = gearbox();
    for speed_kmh in [0.0, 5.0, 12.0, 50.0] {
        let speed = kmh_to_m_s(speed_kmh);
        for t in [-300.0, 0.0, 30.0, 250.0, 444.0, 500.0] {
            let f = traction_force_n(t, &g, v.wheel_radius_m).unwrap();
            let alpha = gradeability_closed_form_rad(&v, f, speed).unwrap();
            let back =
                required_motor_torque_nm(&v, &g, ROTOR_INERTIA_KGM2, speed, alpha, 0.0).unwrap();
            // 1e-9 N·m: the closed form's few-ulp error times m·g·r/(i·η).
            assert!((back - t).abs() < 1e-9, "{speed_kmh} km/h, {t} N·m: {back}");
        }
    }
}

#[test]
fn paper_motor_meets_the_grade_requirements_at_5_kmh() {
    // The paper: "more than 14 % continuously and more than 30 % intermittently".
    let v = table1_vehicle();
    let g = gearbox();
    let speed = kmh_to_m_s(5.0);
    let cont_pct =
        rad_to_grade_pct(gradeability_envelope_rad(&v, &g, &emrax_cont(), speed).unwrap());
    let peak_pct =
        rad_to_grade_pct(gradeability_envelope_rad(&v, &g, &emrax_peak(), speed).unwrap());
    // Python reference 15.6805 % and 34.4036 %; 1e-3 % grade.
    assert!((cont_pct - 15.680_5).abs() < 1e-3, "{cont_pct}");
    assert!((peak_pct - 34.403_6).abs() < 1e-3, "{peak_pct}");
    assert!(cont_pct > 15.0 && peak_pct > 30.0);

    // Required torque at the two requirement grades (Fig. 1 at 5 km/h), reference
    // 240.345 N·m and 444.352 N·m; 1e-3 N·m.
    let t15 = required_motor_torque_nm(&v, &g, 0.0, speed, grade_pct_to_rad(15.0), 0.0).unwrap();
    let t30 = required_motor_torque_nm(&v, &g, 0.0, speed, grade_pct_to_rad(30.0), 0.0).unwrap();
    assert!((t15 - 240.345).abs() < 1e-3, "{t15}");
    assert!((t30 - 444.352).abs() < 1e-3, "{t30}");
}

#[test]
fn fig1_series_is_increasing_and_hardly_depends_on_speed() {
    let v = table1_vehicle();
    let at_5 = torque_vs_grade(&v, &gearbox(), kmh_to_m_s(5.0), 30.0, 0.5).unwrap();
    let at_0 = torque_vs_grade(&v, &gearbox(), 0.0, 30.0, 0.5).unwrap();
    assert_eq!(at_5.len(), 61);
    assert!((at_5[60].grade_pct - 30.0).abs() < 1e-12);
    assert!((at_5[30].torque_nm - 240.345).abs() < 1e-3);
    for w in at_5.windows(2) {
        assert!(w[1].torque_nm > w[0].torque_nm);
    }
    // Drag at 5 km/h is 1.9 N: the "5 km/h" of Fig. 1 shifts it by only 0.063 N·m.
    for (a, b) in at_5.iter().zip(&at_0) {
        let d = a.torque_nm - b.torque_nm;
        assert!(d > 0.06 && d < 0.07, "{}: {d}", a.grade_pct);
    }
}

#[test]
fn fig2_series_and_the_peak_torque_it_would_need() {
    let v = table1_vehicle();
    let grades = [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0];
    let curves =
        torque_vs_speed(&v, &gearbox(), ROTOR_INERTIA_KGM2, &grades, 1.0, 50.0, 1.0).unwrap();
    assert_eq!(curves.len(), 7);
    for c in &curves {
        assert_eq!(c.points.len(), 51);
        for w in c.points.windows(2) {
            assert!(w[1].torque_nm > w[0].torque_nm, "grade {}", c.grade_pct);
        }
    }
    for pair in curves.windows(2) {
        for (a, b) in pair[0].points.iter().zip(&pair[1].points) {
            assert!(b.torque_nm > a.torque_nm);
        }
    }
    // 1 m/s² on 30 % from rest asks for 600.0 N·m (Python reference 600.012), beyond the
    // chosen motor's 500 N·m peak; 1e-3 N·m.
    let t = curves[6].points[0].torque_nm;
    assert!((t - 600.012).abs() < 1e-3, "{t}");
}

#[test]
fn paper_motor_top_speed_is_set_by_its_maximum_speed() {
    let v = table1_vehicle();
    let top = top_speed_m_s(&v, &gearbox(), &emrax_cont()).unwrap();
    assert_eq!(top.limit, TopSpeedLimit::MotorSpeed);
    // 4500 rpm · 0.317 m / 10 = 14.938 m/s = 53.778 km/h; 1e-6 km/h.
    assert!((m_s_to_kmh(top.speed_m_s) - 53.777_783_044).abs() < 1e-6);
    assert!(top.speed_m_s > paper_requirements().top_speed_m_s);
}

/// Numeric top speed: root of available force minus flat road load on [0, v_max].
fn numeric_top_speed_m_s(v: &Vehicle, g: &Gearbox, e: &Envelope) -> f64 {
    let r = v.wheel_radius_m;
    let v_max = e.max_speed_rad_s * r / g.ratio;
    let excess = |s: f64| {
        let f = g.efficiency * e.torque_at(s * g.ratio / r) * g.ratio / r;
        f - (v.weight_n() * v.c_rr + aero_drag_n(v, s).unwrap())
    };
    if excess(v_max) >= 0.0 {
        v_max
    } else {
        find_root(&excess, 0.0, v_max, 1e-13).unwrap()
    }
}

#[test]
fn top_speed_closed_form_matches_a_numeric_root_in_every_regime() {
    let v = table1_vehicle();
    let cases = [
        // (torque, corner, max, ratio, expected limit)
        (250.0, 428.0, 471.24, 10.0, TopSpeedLimit::MotorSpeed),
        (250.0, 428.0, 2000.0, 10.0, TopSpeedLimit::Power),
        (30.0, 1000.0, 2000.0, 10.0, TopSpeedLimit::Torque),
        (250.0, 60.0, 1000.0, 10.0, TopSpeedLimit::Power),
        (80.0, 900.0, 200.0, 5.0, TopSpeedLimit::MotorSpeed),
        (100.0, 900.0, 800.0, 3.0, TopSpeedLimit::Torque),
    ];
    for (torque_nm, corner, max, ratio, limit) in cases {
        let e = Envelope {
            torque_nm,
            corner_speed_rad_s: corner,
            max_speed_rad_s: max,
        };
        let g = Gearbox {
            ratio,
            efficiency: 0.95,
        };
        let top = top_speed_m_s(&v, &g, &e).unwrap();
        let numeric = numeric_top_speed_m_s(&v, &g, &e);
        assert_eq!(top.limit, limit, "{e:?} i = {ratio}");
        // 1e-9 m/s: the cubic is Newton-polished, the root tolerance is 1e-13.
        assert!(
            (top.speed_m_s - numeric).abs() < 1e-9,
            "{e:?} i = {ratio}: {} vs {numeric}",
            top.speed_m_s
        );
    }
}

/// Independent feasibility of one ratio: gradeability with each envelope at the cleaning
/// speed and the top speed with the continuous envelope, from the public check functions.
fn feasible_by_check(
    v: &Vehicle,
    cont: &Envelope,
    peak: &Envelope,
    req: &Requirements,
    i: f64,
) -> bool {
    let g = Gearbox {
        ratio: i,
        efficiency: 0.95,
    };
    let grade_ok = |e: &Envelope, need: f64| {
        // A force beyond m·g·√(1 + c_rr²) holds any grade: steady eq. (3) has no root there.
        let f = traction_force_n(e.torque_nm, &g, v.wheel_radius_m).unwrap();
        let beyond =
            f - aero_drag_n(v, req.cleaning_speed_m_s).unwrap() > v.weight_n() * v.c_rr.hypot(1.0);
        let motor_speed = req.cleaning_speed_m_s * i / v.wheel_radius_m;
        match gradeability_envelope_rad(v, &g, e, req.cleaning_speed_m_s) {
            Ok(a) => a >= need,
            Err(PhysicsError::Unreachable(_)) => beyond && motor_speed <= e.max_speed_rad_s,
            Err(other) => panic!("{other}"),
        }
    };
    let top_ok = match top_speed_m_s(v, &g, cont) {
        Ok(t) => t.speed_m_s >= req.top_speed_m_s,
        Err(PhysicsError::Unreachable(_)) => false,
        Err(other) => panic!("{other}"),
    };
    grade_ok(cont, req.cont_grade_rad) && grade_ok(peak, req.peak_grade_rad) && top_ok
}

/// Scans ratios 1…30 in 1e-3 steps and checks every one against the closed-form range, with a
/// margin of 1e-9 (relative) around its ends. Returns the scan's first and last feasible ratio.
fn scan_agrees(
    v: &Vehicle,
    cont: &Envelope,
    peak: &Envelope,
    req: &Requirements,
) -> Option<(f64, f64)> {
    let range = usable_ratio_range(v, 0.95, cont, peak, req, None).unwrap();
    let mut first_last: Option<(f64, f64)> = None;
    for k in 0..=29_000 {
        let i = 1.0 + k as f64 * 1e-3;
        let by_scan = feasible_by_check(v, cont, peak, req, i);
        let margin = 1e-9 * i;
        if i > range.lo + margin && i < range.hi - margin {
            assert!(
                by_scan,
                "i = {i} inside {range:?} but infeasible by the checks"
            );
        }
        if i < range.lo - margin || i > range.hi + margin {
            assert!(
                !by_scan,
                "i = {i} outside {range:?} but feasible by the checks"
            );
        }
        if by_scan {
            first_last = Some(first_last.map_or((i, i), |(a, _)| (a, i)));
        }
    }
    if let Some((a, b)) = first_last {
        // The scan's feasible set matches the interval within one scan step.
        assert!((a - range.lo.max(1.0)).abs() <= 1e-3 && (b - range.hi.min(30.0)).abs() <= 1e-3);
    } else {
        assert!(
            range.is_empty() || range.hi < 1.0 || range.lo > 30.0,
            "{range:?}"
        );
    }
    first_last
}

#[test]
fn paper_motor_ratio_range_matches_a_dense_scan() {
    let v = table1_vehicle();
    let req = paper_requirements();
    let range = usable_ratio_range(&v, 0.95, &emrax_cont(), &emrax_peak(), &req, None).unwrap();
    // Closed form: 15 % grade needs i ≥ 9.6138 (continuous torque), top speed 50 km/h needs
    // i ≤ 4500 rpm · 0.317 / 13.889 m/s = 10.7556. The paper's i = 10 is inside.
    assert!(!range.is_empty() && range.contains(10.0));
    assert!((range.lo - 9.613_788).abs() < 1e-5, "{range:?}");
    assert!((range.hi - 10.755_557).abs() < 1e-5, "{range:?}");
    assert_eq!(range.lo_binding, RatioBinding::ContGradeTorque);
    assert_eq!(range.hi_binding, RatioBinding::TopSpeedMotorSpeed);
    assert!(scan_agrees(&v, &emrax_cont(), &emrax_peak(), &req).is_some());

    // A gearbox family offering 8…9.8 narrows it to [9.6138, 9.8].
    let boxed = usable_ratio_range(
        &v,
        0.95,
        &emrax_cont(),
        &emrax_peak(),
        &req,
        Some((8.0, 9.8)),
    )
    .unwrap();
    assert!((boxed.hi - 9.8).abs() < 1e-15 && boxed.hi_binding == RatioBinding::GearboxMax);
    assert_eq!(boxed.lo_binding, RatioBinding::ContGradeTorque);
}

#[test]
fn other_motors_ratio_ranges_match_dense_scans() {
    let v = table1_vehicle();
    let env = |t: f64, corner: f64, max: f64| Envelope {
        torque_nm: t,
        corner_speed_rad_s: corner,
        max_speed_rad_s: max,
    };
    let req = paper_requirements();
    // Too little torque: 15 % needs i ≥ 16.0 with 150 N·m but 50 km/h allows i ≤ 10.76.
    let (c, p) = (env(150.0, 500.0, 471.24), env(300.0, 500.0, 471.24));
    let weak = usable_ratio_range(&v, 0.95, &c, &p, &req, None).unwrap();
    assert!(weak.is_empty());
    assert!(scan_agrees(&v, &c, &p, &req).is_none());

    // Too little power at a fast cleaning speed: 40 kW at 18 km/h gives 7.6 kN < 9.5 kN.
    let fast = Requirements {
        cont_grade_rad: grade_pct_to_rad(20.0),
        cleaning_speed_m_s: kmh_to_m_s(18.0),
        ..req
    };
    let (c, p) = (env(400.0, 100.0, 600.0), env(800.0, 100.0, 600.0));
    let r = usable_ratio_range(&v, 0.95, &c, &p, &fast, None).unwrap();
    assert!(r.is_empty());
    assert_eq!(r.hi_binding, RatioBinding::ContGradePower);
    assert!(scan_agrees(&v, &c, &p, &fast).is_none());

    // Flat requirements and a fast top speed: the top-speed torque binds the low end.
    let flat_fast = Requirements {
        cont_grade_rad: 0.0,
        peak_grade_rad: 0.0,
        cleaning_speed_m_s: kmh_to_m_s(5.0),
        top_speed_m_s: kmh_to_m_s(80.0),
    };
    let (c, p) = (env(60.0, 1500.0, 2000.0), env(90.0, 1500.0, 2000.0));
    let r = usable_ratio_range(&v, 0.95, &c, &p, &flat_fast, None).unwrap();
    assert_eq!(r.lo_binding, RatioBinding::TopSpeedTorque);
    assert!(scan_agrees(&v, &c, &p, &flat_fast).is_some());

    // The peak grade binds the low end when the peak torque is only a little above continuous.
    let (c, p) = (env(250.0, 428.0, 700.0), env(300.0, 400.0, 700.0));
    let r = usable_ratio_range(&v, 0.95, &c, &p, &req, None).unwrap();
    assert_eq!(r.lo_binding, RatioBinding::PeakGradeTorque);
    assert!(scan_agrees(&v, &c, &p, &req).is_some());

    // A low-power motor at a high top speed: the constant-power force at 50 km/h falls short.
    let (c, p) = (env(700.0, 15.0, 2000.0), env(900.0, 15.0, 2000.0));
    let r = usable_ratio_range(&v, 0.95, &c, &p, &req, None).unwrap();
    assert!(r.is_empty());
    assert_eq!(r.hi_binding, RatioBinding::TopSpeedPower);
    assert!(scan_agrees(&v, &c, &p, &req).is_none());
}

#[test]
fn sensitivity_table_cells_equal_the_gradeability_and_are_monotone() {
    let v = table1_vehicle();
    let c_rrs = [0.01, 0.015, 0.02];
    let etas = [0.90, 0.95, 0.97];
    let speed = kmh_to_m_s(5.0);
    let cells = sensitivity(&v, 10.0, &emrax_cont(), &emrax_peak(), speed, &c_rrs, &etas).unwrap();
    assert_eq!(cells.len(), 9);
    for (n, cell) in cells.iter().enumerate() {
        let (c_rr, efficiency) = (c_rrs[n / 3], etas[n % 3]);
        assert!((cell.c_rr - c_rr).abs() < 1e-15 && (cell.efficiency - efficiency).abs() < 1e-15);
        let vc = Vehicle { c_rr, ..v };
        let g = Gearbox {
            ratio: 10.0,
            efficiency,
        };
        // At 5 km/h the motor is far below its corner, so the envelope gives the full torque;
        // 1e-12 % grade.
        let cont = gradeability_pct(&vc, &g, 250.0, speed).unwrap();
        let peak = gradeability_pct(&vc, &g, 500.0, speed).unwrap();
        assert!((cell.cont_grade_pct - cont).abs() < 1e-12);
        assert!((cell.peak_grade_pct - peak).abs() < 1e-12);
        if n % 3 > 0 {
            assert!(
                cell.cont_grade_pct > cells[n - 1].cont_grade_pct,
                "η up, grade up"
            );
            assert!(cell.peak_grade_pct > cells[n - 1].peak_grade_pct);
        }
        if n >= 3 {
            assert!(
                cell.cont_grade_pct < cells[n - 3].cont_grade_pct,
                "c_rr up, grade down"
            );
            assert!(cell.peak_grade_pct < cells[n - 3].peak_grade_pct);
        }
    }
    // The chosen cell (c_rr 0.015, η 0.95) and two corners, Python references; 1e-2 %.
    assert!((cells[4].cont_grade_pct - 15.68).abs() < 1e-2);
    assert!((cells[6].cont_grade_pct - 14.24).abs() < 1e-2);
    assert!((cells[2].peak_grade_pct - 35.82).abs() < 1e-2);
}

#[test]
fn the_printed_c_rr_cannot_be_a_rolling_coefficient() {
    // Table 1's c_rr = 0.317 would need 14.0 kN on the flat, more than the 7.9 kN (lossless)
    // continuous force of the chosen motor: the sweeper could not even move on level ground.
    let v = Vehicle {
        c_rr: 0.317,
        ..table1_vehicle()
    };
    let g = gearbox();
    let speed = kmh_to_m_s(5.0);
    assert!(gradeability_pct(&v, &g, 250.0, speed).unwrap() < 0.0);
    assert!(matches!(
        top_speed_m_s(&v, &g, &emrax_cont()),
        Err(PhysicsError::Unreachable(_))
    ));
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    let v = table1_vehicle();
    let g = gearbox();
    let nan_vehicle = Vehicle { c_d: f64::NAN, ..v };
    assert!(gradeability_pct(&nan_vehicle, &g, 100.0, 1.0).is_err());
    assert!(required_motor_torque_nm(&v, &g, 0.0, 1.0, FRAC_PI_2, 0.0).is_err());
    assert!(torque_vs_grade(&v, &g, 1.0, 30.0, -1.0).is_err());
    let bad_env = Envelope {
        torque_nm: 0.0,
        ..emrax_cont()
    };
    assert!(top_speed_m_s(&v, &g, &bad_env).is_err());
    let req = paper_requirements();
    assert!(usable_ratio_range(&v, 1.5, &emrax_cont(), &emrax_peak(), &req, None).is_err());
    let reversed = Some((5.0, 2.0));
    assert!(usable_ratio_range(&v, 0.95, &emrax_cont(), &emrax_peak(), &req, reversed).is_err());
}
