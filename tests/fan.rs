//! Section 3 of the paper, worked through: the centrifugal fan drive.
//!
//! Paper data: open-damper shaft power 14.5 kW at 3500 min⁻¹, 70 % of it with the damper
//! closed; damper open 20 % of the cycle; acceleration 2 % of the cycle at 150 % of the
//! open-damper load torque at the set-point; motor rated torque 30 N·m; J_tot ≈ 1 kg·m².

use motorsizer::PhysicsError;
use motorsizer::duty::{self, Segment};
use motorsizer::fan::{
    FanDuty, FanGeometry, FanLoad, Ring, SpeedRegime, accel_time_numeric_s, accel_time_s,
    allowed_speed, allowed_speed_numeric, duty_segments, inertia_kgm2, load_torque_nm,
    n_max_field_weakening_numeric_rad_s, n_max_field_weakening_rad_s, n_max_numeric_rad_s,
    n_max_rad_s, rms_torque_nm, speed_constant, ventilation_factor,
};
use motorsizer::optim::scalar::find_root;
use motorsizer::units::{rad_s_to_rpm, rpm_to_rad_s};
use std::f64::consts::PI;

const RATED_POWER_W: f64 = 14_500.0;
const RATED_SPEED_RPM: f64 = 3500.0;
const MOTOR_RATED_TORQUE_NM: f64 = 30.0;

fn rel_err(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn paper_load() -> FanLoad {
    FanLoad::from_rated(RATED_POWER_W, rpm_to_rad_s(RATED_SPEED_RPM), 0.7).unwrap()
}

/// The paper's cycle. The period is not printed; 460 s is what makes the eq. (8) run-up to
/// 3300 min⁻¹ at J = 1 kg·m² last 2 % of it. With a fixed fraction the period does not matter.
fn paper_duty() -> FanDuty {
    FanDuty {
        period_s: 460.0,
        open_fraction: 0.2,
        accel_torque_factor: 1.5,
        accel_fraction: Some(0.02),
    }
}

/// A plausible impeller: 4 mm steel back plate of radius 0.30 m, a 3 mm front shroud with a
/// 0.16 m inlet eye, and the blades smeared into a 4 mm-equivalent ring from 0.20 m outwards,
/// on an EMRAX 208 rotor (0.023 kg·m²).
fn impeller() -> FanGeometry {
    FanGeometry {
        motor_inertia_kgm2: 0.023,
        steel_density_kg_m3: 7850.0,
        outer_radius_m: 0.30,
        sheet_thickness_m: 0.004,
        rings: vec![
            Ring {
                length_m: 0.003,
                inner_radius_m: 0.16,
            },
            Ring {
                length_m: 0.004,
                inner_radius_m: 0.20,
            },
        ],
    }
}

// ---------------------------------------------------------------- eq. (4)–(5)

#[test]
fn eq5_ventilation_factors_match_the_paper_to_three_figures() {
    let load = paper_load();
    assert_eq!(format!("{:.2e}", load.k_open), "2.94e-4");
    assert_eq!(format!("{:.2e}", load.k_damped), "2.06e-4");
    // And the exact value P·30³/(n³·π³).
    let exact = RATED_POWER_W * 30f64.powi(3) / (RATED_SPEED_RPM.powi(3) * PI.powi(3));
    assert!(rel_err(load.k_open, exact) < 1e-12);
    assert!(rel_err(load.k_damped, 0.7 * exact) < 1e-12);
}

#[test]
fn eq4_rated_point_gives_back_the_rated_power() {
    let w = rpm_to_rad_s(RATED_SPEED_RPM);
    let k = ventilation_factor(RATED_POWER_W, w).unwrap();
    // Rated fan torque P/ω_r = 39.56 N·m.
    assert!((load_torque_nm(k, w) - 39.561).abs() < 1e-3);
    assert!(rel_err(load_torque_nm(k, w) * w, RATED_POWER_W) < 1e-12);
}

// ---------------------------------------------------------------- eq. (6)

#[test]
fn section_3_3_rms_torque_at_3300_rpm_is_27_85_nm() {
    let rms = rms_torque_nm(&paper_load(), &paper_duty(), rpm_to_rad_s(3300.0), f64::NAN).unwrap();
    assert!((rms - 27.85).abs() < 0.05, "{rms}");
    // Hand value: sqrt(0.02·52.754² + 0.20·35.169² + 0.78·24.618²).
    assert!((rms - 27.8526).abs() < 1e-3, "{rms}");
}

#[test]
fn reading_150_percent_as_of_the_rated_fan_torque_does_not_give_27_85() {
    // 150 % of P/ω_r = 39.56 N·m during acceleration instead of 150 % of k₁·ω_sp².
    let load = paper_load();
    let w = rpm_to_rad_s(3300.0);
    let rated_fan_torque_nm = RATED_POWER_W / rpm_to_rad_s(RATED_SPEED_RPM);
    let rms = duty::rms(&[
        Segment::new(0.02, 1.5 * rated_fan_torque_nm),
        Segment::new(0.20, load_torque_nm(load.k_open, w)),
        Segment::new(0.78, load_torque_nm(load.k_damped, w)),
    ])
    .unwrap();
    assert!((rms - 28.12).abs() < 0.01, "{rms}");
    assert!((rms - 27.85).abs() > 0.2);
}

#[test]
fn rms_torque_scales_with_speed_squared_and_with_k() {
    let (load, duty) = (paper_load(), paper_duty());
    let w = rpm_to_rad_s(2000.0);
    let r1 = rms_torque_nm(&load, &duty, w, f64::NAN).unwrap();
    let r2 = rms_torque_nm(&load, &duty, 2.0 * w, f64::NAN).unwrap();
    assert!(rel_err(r2, 4.0 * r1) < 1e-12);
    let scaled = FanLoad {
        k_open: 3.0 * load.k_open,
        k_damped: 3.0 * load.k_damped,
    };
    let r3 = rms_torque_nm(&scaled, &duty, w, f64::NAN).unwrap();
    assert!(rel_err(r3, 3.0 * r1) < 1e-12);
}

#[test]
fn constant_torque_cycle_has_rms_equal_to_the_torque() {
    // No acceleration, k₂ = k₁: the torque is k·ω² all the time.
    let load = FanLoad {
        k_open: 2e-4,
        k_damped: 2e-4,
    };
    let duty = FanDuty {
        accel_fraction: Some(0.0),
        ..paper_duty()
    };
    let w = 300.0;
    let rms = rms_torque_nm(&load, &duty, w, f64::NAN).unwrap();
    assert!(rel_err(rms, 2e-4 * w * w) < 1e-12);
}

#[test]
fn segments_follow_the_paper_cycle() {
    let w = rpm_to_rad_s(3300.0);
    let s = duty_segments(&paper_load(), &paper_duty(), w, f64::NAN).unwrap();
    let k1w2 = paper_load().k_open * w * w;
    assert_eq!(s.len(), 3);
    assert!(rel_err(s[0].duration_s, 0.02 * 460.0) < 1e-12);
    assert!(rel_err(s[0].value, 1.5 * k1w2) < 1e-12);
    assert!(rel_err(s[1].duration_s, 0.20 * 460.0) < 1e-12);
    assert!(rel_err(s[2].duration_s, 0.78 * 460.0) < 1e-12);
    assert!(rel_err(s[2].value, 0.7 * k1w2) < 1e-12);
}

// ---------------------------------------------------------------- eq. (7)–(8)

#[test]
fn eq8_run_up_to_3300_rpm_takes_9_2_s_so_the_period_is_about_460_s() {
    let load = paper_load();
    let w = rpm_to_rad_s(3300.0);
    let m = 1.5 * load_torque_nm(load.k_open, w);
    let dt = accel_time_s(1.0, m, load.k_open, 0.0, w).unwrap();
    assert!((dt - 9.196).abs() < 1e-3, "{dt}");
    let period = dt / 0.02;
    assert!((period - 459.8).abs() < 0.1, "{period}");
}

#[test]
fn eq8_closed_form_equals_its_quadrature_twin_over_a_range_of_cases() {
    let mut cases = 0;
    for &j in &[0.05, 1.0, 7.0] {
        for &k in &[1e-6, 2.94e-4, 5e-2] {
            for &w2 in &[10.0, 150.0, 400.0] {
                for &factor in &[1.01, 1.2, 1.5, 3.0, 20.0] {
                    for &start in &[0.0, 0.3, 0.9] {
                        let m = factor * k * w2 * w2;
                        let w1 = start * w2;
                        let closed = accel_time_s(j, m, k, w1, w2).unwrap();
                        let numeric = accel_time_numeric_s(j, m, k, w1, w2).unwrap();
                        assert!(
                            rel_err(numeric, closed) < 1e-6,
                            "J={j} k={k} w2={w2} f={factor} w1={w1}: {closed} vs {numeric}"
                        );
                        cases += 1;
                    }
                }
            }
        }
    }
    assert_eq!(cases, 405);
}

/// One classical RK4 step of eq. (7), J·dω/dt = M − k·ω².
fn rk4_step(j: f64, m: f64, k: f64, w: f64, h: f64) -> f64 {
    let f = |w: f64| (m - k * w * w) / j;
    let k1 = f(w);
    let k2 = f(w + 0.5 * h * k1);
    let k3 = f(w + 0.5 * h * k2);
    let k4 = f(w + h * k3);
    w + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
}

#[test]
fn eq8_agrees_with_integrating_eq7_in_time() {
    // Integrate ω(t) with RK4 and locate the crossing of the set-point inside the last step.
    let load = paper_load();
    let (j, k, target) = (1.0, load.k_open, rpm_to_rad_s(3300.0));
    let m = 1.5 * k * target * target;
    let h = 1e-3;
    let (mut t, mut w) = (0.0, 0.0);
    loop {
        let next = rk4_step(j, m, k, w, h);
        if next >= target {
            let tau = find_root(&|s| rk4_step(j, m, k, w, s) - target, 0.0, h, 1e-14).unwrap();
            t += tau;
            break;
        }
        (t, w) = (t + h, next);
    }
    let closed = accel_time_s(j, m, k, 0.0, target).unwrap();
    assert!(rel_err(t, closed) < 1e-6, "{t} vs {closed}");
}

#[test]
fn eq8_rejects_an_unreachable_speed() {
    let k = paper_load().k_open;
    let w = rpm_to_rad_s(3300.0);
    let m = k * w * w; // exactly the load: only approached asymptotically
    assert!(matches!(
        accel_time_s(1.0, m, k, 0.0, w),
        Err(PhysicsError::Unreachable(_))
    ));
    assert!(matches!(
        accel_time_numeric_s(1.0, 0.5 * m, k, 0.0, w),
        Err(PhysicsError::Unreachable(_))
    ));
}

// ---------------------------------------------------------------- eq. (9)

#[test]
fn eq9_impeller_inertia_is_about_1_kgm2() {
    let j = inertia_kgm2(&impeller()).unwrap();
    assert!((j - 1.0).abs() < 0.05, "{j}");
}

#[test]
fn eq9_equals_sum_of_half_m_r_squared_terms() {
    // Disc: ½·m·r²; annulus: ½·m·(r_o² + r_i²), with m = ρ·π·l·(r_o² − r_i²).
    let g = impeller();
    let rho = g.steel_density_kg_m3;
    let ro = g.outer_radius_m;
    let disc_mass = rho * PI * ro * ro * g.sheet_thickness_m;
    let mut j = g.motor_inertia_kgm2 + 0.5 * disc_mass * ro * ro;
    for ring in &g.rings {
        let ri = ring.inner_radius_m;
        let mass = rho * PI * ring.length_m * (ro * ro - ri * ri);
        j += 0.5 * mass * (ro * ro + ri * ri);
    }
    assert!(rel_err(inertia_kgm2(&g).unwrap(), j) < 1e-12);
}

#[test]
fn eq9_equals_a_numeric_radial_integral() {
    // J = ∫ r²·dm = ∫ 2π·ρ·l(r)·r³ dr, with l(r) the total axial steel length at radius r;
    // composite Simpson on a grid aligned with the ring edges.
    let g = impeller();
    let axial_length_m = |r: f64| {
        g.sheet_thickness_m
            + g.rings
                .iter()
                .filter(|ring| r >= ring.inner_radius_m)
                .map(|ring| ring.length_m)
                .sum::<f64>()
    };
    let mut edges: Vec<f64> = vec![0.0, g.outer_radius_m];
    edges.extend(g.rings.iter().map(|r| r.inner_radius_m));
    edges.sort_by(f64::total_cmp);
    let mut j = g.motor_inertia_kgm2;
    for pair in edges.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let n = 200;
        let h = (b - a) / n as f64;
        let mid = 0.5 * (a + b);
        let f = |r: f64| 2.0 * PI * g.steel_density_kg_m3 * axial_length_m(mid) * r.powi(3);
        let mut s = f(a) + f(b);
        for i in 1..n {
            s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(a + i as f64 * h);
        }
        j += s * h / 3.0;
    }
    assert!(rel_err(inertia_kgm2(&g).unwrap(), j) < 1e-10, "{j}");
}

#[test]
fn eq9_rejects_an_inner_radius_at_or_beyond_the_outer_radius() {
    let mut g = impeller();
    g.rings.push(Ring {
        length_m: 0.01,
        inner_radius_m: 0.30,
    });
    assert!(matches!(
        inertia_kgm2(&g),
        Err(PhysicsError::Invalid { .. })
    ));
}

// ---------------------------------------------------------------- eq. (10)

#[test]
fn eq10_maximum_set_point_for_30_nm_is_3424_rpm() {
    let n = rad_s_to_rpm(
        n_max_rad_s(
            &paper_load(),
            &paper_duty(),
            MOTOR_RATED_TORQUE_NM,
            rpm_to_rad_s(RATED_SPEED_RPM),
        )
        .unwrap(),
    );
    assert!((n - 3424.0).abs() < 2.0, "{n}");
    // The unrounded value: 3300·sqrt(30/27.8526).
    assert!((n - 3424.85).abs() < 0.01, "{n}");
}

#[test]
fn eq10_closed_form_equals_the_root_of_rms_minus_rated_torque() {
    let (load, duty) = (paper_load(), paper_duty());
    for &m_rm in &[5.0, 30.0, 120.0] {
        let closed = n_max_rad_s(&load, &duty, m_rm, rpm_to_rad_s(RATED_SPEED_RPM)).unwrap();
        let numeric = n_max_numeric_rad_s(&load, &duty, m_rm, f64::NAN).unwrap();
        assert!(
            rel_err(numeric, closed) < 1e-9,
            "{m_rm}: {closed} vs {numeric}"
        );
        let rms = rms_torque_nm(&load, &duty, closed, f64::NAN).unwrap();
        assert!(rel_err(rms, m_rm) < 1e-12);
    }
}

#[test]
fn eq10_constant_does_not_depend_on_the_reference_speed() {
    let (load, duty) = (paper_load(), paper_duty());
    let c1 = speed_constant(&load, &duty, rpm_to_rad_s(3500.0)).unwrap();
    let c2 = speed_constant(&load, &duty, rpm_to_rad_s(1234.0)).unwrap();
    assert!(rel_err(c1, c2) < 1e-12);
}

#[test]
fn eq10_numeric_twin_with_the_eq8_run_up_is_self_consistent() {
    // Period chosen so that the eq. (8) run-up to the eq. (10) answer lasts exactly 2 %:
    // then the set-point found with the run-up from eq. (8) must be the same.
    let load = paper_load();
    let j = inertia_kgm2(&impeller()).unwrap();
    let w_fixed = n_max_rad_s(
        &load,
        &paper_duty(),
        MOTOR_RATED_TORQUE_NM,
        rpm_to_rad_s(RATED_SPEED_RPM),
    )
    .unwrap();
    let dt = accel_time_s(
        j,
        1.5 * load.k_open * w_fixed * w_fixed,
        load.k_open,
        0.0,
        w_fixed,
    )
    .unwrap();
    let duty = FanDuty {
        period_s: dt / 0.02,
        accel_fraction: None,
        ..paper_duty()
    };
    let w_eq8 = n_max_numeric_rad_s(&load, &duty, MOTOR_RATED_TORQUE_NM, j).unwrap();
    assert!(rel_err(w_eq8, w_fixed) < 1e-9, "{w_eq8} vs {w_fixed}");
    // The closed form refuses this duty rather than silently assuming a fraction.
    assert!(n_max_rad_s(&load, &duty, MOTOR_RATED_TORQUE_NM, 1.0).is_err());
}

#[test]
fn eq10_numeric_twin_reports_an_impossible_limit() {
    // With the run-up from eq. (8), a short period forces a high minimum set-point whose RMS
    // torque already exceeds a tiny rated torque.
    let duty = FanDuty {
        period_s: 5.0,
        accel_fraction: None,
        ..paper_duty()
    };
    let r = n_max_numeric_rad_s(&paper_load(), &duty, 0.1, 1.0);
    assert!(matches!(r, Err(PhysicsError::Unreachable(_))), "{r:?}");
}

// ---------------------------------------------------------------- eq. (11)

#[test]
fn eq11_field_weakening_above_a_3000_rpm_corner() {
    let (load, duty) = (paper_load(), paper_duty());
    let ws = rpm_to_rad_s(3000.0);
    let wr = rpm_to_rad_s(RATED_SPEED_RPM);
    let closed = n_max_field_weakening_rad_s(&load, &duty, MOTOR_RATED_TORQUE_NM, wr, ws).unwrap();
    let numeric =
        n_max_field_weakening_numeric_rad_s(&load, &duty, MOTOR_RATED_TORQUE_NM, ws, f64::NAN)
            .unwrap();
    assert!(rel_err(numeric, closed) < 1e-9, "{closed} vs {numeric}");
    // n³ = n₁₀²·n_s: 3424.85²·3000 → 3276.8 min⁻¹, between the corner and eq. (10).
    let n = rad_s_to_rpm(closed);
    assert!(
        (n - (3424.85f64.powi(2) * 3000.0).cbrt()).abs() < 0.01,
        "{n}"
    );
    assert!(n > 3000.0 && n < 3424.85);
    // At that speed the RMS torque equals the field-weakening continuous torque M_rm·ω_s/ω.
    let rms = rms_torque_nm(&load, &duty, closed, f64::NAN).unwrap();
    assert!(rel_err(rms, MOTOR_RATED_TORQUE_NM * ws / closed) < 1e-12);
}

#[test]
fn allowed_speed_picks_eq10_or_eq11_and_matches_its_numeric_twin() {
    let (load, duty) = (paper_load(), paper_duty());
    let wr = rpm_to_rad_s(RATED_SPEED_RPM);
    for &(corner_rpm, regime) in &[
        (3000.0, SpeedRegime::FieldWeakening),
        (4000.0, SpeedRegime::ConstantTorque),
        (1000.0, SpeedRegime::FieldWeakening),
    ] {
        let ws = rpm_to_rad_s(corner_rpm);
        let closed = allowed_speed(&load, &duty, MOTOR_RATED_TORQUE_NM, wr, ws).unwrap();
        let numeric =
            allowed_speed_numeric(&load, &duty, MOTOR_RATED_TORQUE_NM, ws, f64::NAN).unwrap();
        assert_eq!(closed.regime, regime, "{corner_rpm}");
        assert_eq!(numeric.regime, regime, "{corner_rpm}");
        assert!(
            rel_err(numeric.speed_rad_s, closed.speed_rad_s) < 1e-9,
            "{corner_rpm}"
        );
    }
    let below = allowed_speed(
        &load,
        &duty,
        MOTOR_RATED_TORQUE_NM,
        wr,
        rpm_to_rad_s(4000.0),
    )
    .unwrap();
    let eq10 = n_max_rad_s(&load, &duty, MOTOR_RATED_TORQUE_NM, wr).unwrap();
    assert!(rel_err(below.speed_rad_s, eq10) < 1e-15);
}

// ---------------------------------------------------------------- bad input

#[test]
fn bad_inputs_are_errors_not_panics() {
    let (load, duty) = (paper_load(), paper_duty());
    let w = rpm_to_rad_s(3300.0);
    let overfull = FanDuty {
        open_fraction: 0.99,
        ..duty
    };
    assert!(rms_torque_nm(&load, &overfull, w, 1.0).is_err());
    assert!(rms_torque_nm(&load, &duty, -w, 1.0).is_err());
    assert!(
        rms_torque_nm(
            &load,
            &FanDuty {
                period_s: f64::NAN,
                ..duty
            },
            w,
            1.0
        )
        .is_err()
    );
    let no_k = FanLoad {
        k_open: 0.0,
        k_damped: 0.0,
    };
    assert!(rms_torque_nm(&no_k, &duty, w, 1.0).is_err());
    assert!(n_max_rad_s(&load, &duty, -30.0, w).is_err());
    assert!(n_max_rad_s(&load, &duty, 30.0, 0.0).is_err());
    assert!(n_max_numeric_rad_s(&load, &duty, f64::INFINITY, 1.0).is_err());
    assert!(n_max_field_weakening_rad_s(&load, &duty, 30.0, w, 0.0).is_err());
    assert!(allowed_speed_numeric(&load, &duty, 30.0, -1.0, 1.0).is_err());
    let eq8 = FanDuty {
        accel_fraction: None,
        ..duty
    };
    assert!(n_max_numeric_rad_s(&load, &eq8, 30.0, 0.0).is_err());
    assert!(FanLoad::from_rated(RATED_POWER_W, 0.0, 0.7).is_err());
}
