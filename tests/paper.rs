//! The paper's published numbers, reproduced by `studies/paper-2018.toml`, through the library
//! and through the binary. Tolerances are the paper's printed precision unless stated.

use std::path::Path;
use std::process::Command;

use motorsizer::catalog::Catalog;
use motorsizer::fan;
use motorsizer::output::summary::Summary;
use motorsizer::run;
use motorsizer::study::Study;
use motorsizer::traction::{self, Gearbox, Vehicle};
use motorsizer::units::rpm_to_rad_s;

fn paper() -> (Study, Catalog) {
    let study = Study::load(Path::new("studies/paper-2018.toml")).expect("paper study");
    let catalog = Catalog::load(&study.catalog_path).expect("catalog");
    (study, catalog)
}

/// The paper study's summary, computed once for all tests of this file.
fn summary() -> Summary {
    static SUMMARY: std::sync::OnceLock<Summary> = std::sync::OnceLock::new();
    SUMMARY
        .get_or_init(|| {
            let (study, catalog) = paper();
            let result = run::run::<motorsizer::reference::SizingError>(
                &study,
                &catalog,
                &mut |_| Ok(()),
                &|_| {},
            )
            .expect("paper study runs");
            let ctx = motorsizer::sweep::Context::new(&study, &catalog).expect("context");
            Summary::new(&ctx, &result)
        })
        .clone()
}

/// Rounds to `n` significant figures.
fn sig(x: f64, n: i32) -> f64 {
    let e = x.abs().log10().floor() as i32;
    let f = 10f64.powi(n - 1 - e);
    (x * f).round() / f
}

#[test]
fn the_study_is_the_library_fixture() {
    // The study file and the traction module's paper fixture must not drift apart.
    let (s, _) = paper();
    assert_eq!(s.vehicle, Some(Vehicle::paper_sweeper()));
    assert_eq!(s.traction().unwrap().gearbox, Gearbox::paper_sweeper());
}

#[test]
fn eq5_ventilation_factors_to_three_significant_figures() {
    let s = summary();
    assert!((sig(s.fan_reference().unwrap().k1_nms2_per_rad2, 3) - 2.94e-4).abs() < 1e-12);
    assert!((sig(s.fan_reference().unwrap().k2_nms2_per_rad2, 3) - 2.06e-4).abs() < 1e-12);
}

#[test]
fn section_3_3_rms_torque_at_3300_rpm() {
    let s = summary();
    assert!((s.fan_reference().unwrap().set_point_rpm - 3300.0).abs() < 1e-9);
    assert!(
        (s.fan_reference().unwrap().rms_torque_nm - 27.85).abs() <= 0.05,
        "{}",
        s.fan_reference().unwrap().rms_torque_nm
    );
}

#[test]
fn eq10_highest_speed_for_a_30_nm_motor() {
    let s = summary();
    let n = s
        .fan_reference()
        .unwrap()
        .n_max_rpm
        .expect("the paper study has a [fan.rating]");
    assert!((n - 3424.0).abs() <= 2.0, "{n}");
    // The closed form of eq. (10) equals its numeric twin (Brent root of RMS(n) = M_rm).
    let (study, _) = paper();
    let f = study.fan().unwrap();
    let closed = fan::n_max_rad_s(&f.load, &f.duty, 30.0, f.rated_speed_rad_s).unwrap();
    let numeric = fan::n_max_numeric_rad_s(
        &f.load,
        &f.duty,
        30.0,
        s.fan_reference().unwrap().inertia_kgm2,
    )
    .unwrap();
    assert!((closed / numeric - 1.0).abs() < 1e-9);
    // Eq. (11) with the study's 3000 rpm corner: field weakening lowers the allowed speed.
    let fw = s
        .fan_reference()
        .unwrap()
        .n_max_field_weakening_rpm
        .unwrap();
    assert!(fw < n && fw > 3000.0, "{fw}");
}

#[test]
fn eq9_inertia_is_around_one_kgm2() {
    let s = summary();
    assert!(
        (s.fan_reference().unwrap().inertia_kgm2 - 1.0).abs() <= 0.05,
        "{}",
        s.fan_reference().unwrap().inertia_kgm2
    );
}

#[test]
fn eq8_run_up_is_two_percent_of_the_period() {
    let s = summary();
    // 9.37 s of the 460 s period with J = 1.0185 kg m²; 9.196 s with exactly 1 kg m².
    assert!(
        (s.fan_reference().unwrap().accel_time_fraction - 0.02).abs() <= 0.001,
        "{}",
        s.fan_reference().unwrap().accel_time_fraction
    );
    let (study, _) = paper();
    let f = study.fan().unwrap();
    let w = rpm_to_rad_s(3300.0);
    let m = 1.5 * f.load.k_open * w * w;
    let closed = fan::accel_time_s(1.0, m, f.load.k_open, 0.0, w).unwrap();
    let numeric = fan::accel_time_numeric_s(1.0, m, f.load.k_open, 0.0, w).unwrap();
    assert!((closed - 9.196).abs() < 0.001, "{closed}");
    assert!((closed / numeric - 1.0).abs() < 1e-6);
}

#[test]
fn eq12_hydraulic_powers() {
    let h = summary().hydraulic_reference().unwrap().clone();
    for (got, paper) in [
        (h.p_rms_intermittent_kw, 0.63),
        (h.p_peak_intermittent_kw, 4.59),
        (h.p_rms_continuous_kw, 7.74),
        (h.p_rms_total_kw, 8.37),
    ] {
        assert!((got - paper).abs() <= 0.01, "{got} vs {paper}");
    }
    // Minkowski: the true RMS of the summed profile never exceeds eq. (12)'s sum.
    assert!(h.p_rms_of_sum_kw <= h.p_rms_total_kw);
}

#[test]
fn section_2_1_gradeability_of_the_250_500_nm_motor() {
    let s = summary();
    let t = s
        .traction_reference()
        .expect("the paper study names its traction motor")
        .clone();
    assert_eq!(t.motor_id, "emrax-268-mv-cc");
    assert!(
        t.gradeability_cont_pct > 14.0,
        "{}",
        t.gradeability_cont_pct
    );
    assert!(
        t.gradeability_peak_pct > 30.0,
        "{}",
        t.gradeability_peak_pct
    );
    // and the requirement the text says it meets: 15 % continuously.
    assert!(t.gradeability_cont_pct > 15.0);
    assert!(t.top_speed_kmh >= 50.0, "{}", t.top_speed_kmh);
    // The torque needed on 15 % lies below the continuous rating, on 30 % below the peak.
    assert!(t.required_torque_nm_at_15pct < 250.0 && t.required_torque_nm_at_30pct < 500.0);
    // Closed-form eq. (3) (corrected) against the numeric root of the force balance.
    let (study, catalog) = paper();
    let m = catalog.get("emrax-268-mv-cc").unwrap();
    let (vehicle, ts) = (study.vehicle.unwrap(), study.traction().unwrap());
    let f = traction::traction_force_n(m.cont_torque_nm, &ts.gearbox, 0.317).unwrap();
    let v = ts.requirements.cleaning_speed_m_s;
    let a = traction::gradeability_closed_form_rad(&vehicle, f, v).unwrap();
    let b = traction::gradeability_numeric_rad(&vehicle, f, v).unwrap();
    assert!((a.tan() - b.tan()).abs() < 1e-9);
    assert!((100.0 * a.tan() - t.gradeability_cont_pct).abs() < 1e-9);
    // i = 10 lies inside the motor's usable gear-ratio range.
    assert!(t.usable_ratio_min.unwrap() < 10.0 && 10.0 < t.usable_ratio_max.unwrap());
    // The sensitivity table keeps the paper's conclusion in every cell.
    assert_eq!(t.sensitivity.len(), 9);
    assert!(
        t.sensitivity
            .iter()
            .all(|c| c.gradeability_cont_pct > 14.0 && c.gradeability_peak_pct > 30.0)
    );
}

#[test]
fn every_paper_value_agrees_in_the_comparison() {
    let rows = summary()
        .paper_comparison
        .expect("compare_with_paper = true");
    assert!(rows.len() >= 13);
    for r in rows {
        assert!(
            r.agrees,
            "{} = {:?} vs paper {}",
            r.key, r.computed, r.paper
        );
    }
}

#[test]
fn the_binary_writes_the_summary_keys_and_prints_the_comparison() {
    let dir = std::env::temp_dir().join(format!("motorsizer-paper-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_motorsizer"))
        .args(["run", "studies/paper-2018.toml", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("fan.rms_torque_nm") && stdout.contains("27.85"),
        "{stdout}"
    );
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    let num = |p: &str| {
        json.pointer(p)
            .and_then(|v| v.as_f64())
            .unwrap_or_else(|| panic!("{p}"))
    };
    for key in [
        "/traction/gradeability_cont_pct",
        "/traction/gradeability_peak_pct",
        "/traction/top_speed_kmh",
        "/traction/required_torque_nm_at_15pct",
        "/traction/required_torque_nm_at_30pct",
        "/fan/k1_nms2_per_rad2",
        "/fan/k2_nms2_per_rad2",
        "/fan/rms_torque_nm",
        "/fan/n_max_rpm",
        "/fan/n_max_field_weakening_rpm",
        "/fan/accel_time_s",
        "/fan/inertia_kgm2",
        "/hydraulic/p_rms_continuous_kw",
        "/hydraulic/p_rms_intermittent_kw",
        "/hydraulic/p_peak_intermittent_kw",
        "/hydraulic/p_rms_total_kw",
        "/hydraulic/p_rms_of_sum_kw",
        "/inputs/vehicle/c_rr",
        "/inputs/vehicle/mass_kg",
        "/drives/0/gradeability_cont_pct",
        "/drives/1/rms_torque_nm",
        "/drives/2/p_rms_total_kw",
        // Losses, energy and the thermal check of the three drives, and the battery.
        "/traction/rms_torque_nm",
        "/traction/thermal_peak_winding_c",
        "/traction/thermal_margin_k",
        "/traction/energy_shaft_kwh",
        "/traction/energy_dc_kwh",
        "/fan/thermal_peak_winding_c",
        "/fan/thermal_margin_k",
        "/fan/energy_shaft_kwh",
        "/fan/energy_dc_kwh",
        "/hydraulic/rms_torque_nm",
        "/hydraulic/thermal_peak_winding_c",
        "/hydraulic/thermal_margin_k",
        "/hydraulic/energy_shaft_kwh",
        "/hydraulic/energy_dc_kwh",
        "/battery/battery_kwh",
        "/battery/battery_mass_kg",
    ] {
        num(key);
    }
    assert!((num("/fan/rms_torque_nm") - 27.85).abs() <= 0.05);
    assert!((num("/hydraulic/p_rms_total_kw") - 8.37).abs() <= 0.01);
    assert!((num("/inputs/vehicle/c_rr") - 0.015).abs() < 1e-12);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn energy_and_thermal_figures_of_the_paper_drives_are_consistent() {
    let s = summary();
    let t = s.traction.as_ref().unwrap().design.as_ref().unwrap();
    let hr = s.hydraulic_reference().unwrap();
    // DC energy exceeds shaft energy by the losses (motoring missions).
    assert!(
        t.energy_dc_kwh > t.energy_shaft_kwh && t.energy_shaft_kwh > 0.0,
        "{t:?}"
    );
    // The thermal margin is the limit minus the peak (the EMRAX limit is 120 C), both rounded
    // to six significant digits (a peak near 100 C to 1e-3 K).
    assert!((t.thermal_margin_k - (120.0 - t.thermal_peak_winding_c)).abs() < 1e-3);
    let h = s.hydraulic.as_ref().unwrap().design.as_ref().unwrap();
    // The pump motor delivers eq. (12)'s RMS power at the pump speed: RMS torque = P/omega.
    let w = motorsizer::units::rpm_to_rad_s(hr.pump_speed_rpm);
    let rms = h.rms_torque_nm.unwrap();
    // Values of the summary are rounded to six significant digits: 1e-5 relative.
    assert!((rms - 1e3 * hr.p_rms_total_kw / w).abs() < 1e-5 * rms);
    // Shaft energy per shift: the mean of the summed power profile over the 8 h shift
    // (the pump motor's shaft power is the consumers' hydraulic power).
    let (study, _) = paper();
    let profile = motorsizer::hydraulic::summed_profile(
        study.pump().unwrap().reference_scenario(),
        motorsizer::hydraulic::Selection::All,
    )
    .unwrap();
    let mean_kw = motorsizer::duty::mean(&profile).unwrap() / 1e3;
    assert!(
        (h.energy_shaft_kwh - mean_kw * 8.0).abs() < 1e-5 * h.energy_shaft_kwh,
        "{h:?}"
    );
    let b = s.battery.as_ref().unwrap();
    assert!(b.battery_kwh > b.zero_emission_energy_kwh && b.battery_mass_kg > 0.0);
    // battery mass = zero-emission energy / (specific energy x usable depth of discharge)
    let expected = 1e3 * b.zero_emission_energy_kwh / (140.0 * 0.8);
    assert!((b.battery_mass_kg - expected).abs() < 1e-5 * expected);
}
