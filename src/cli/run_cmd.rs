//! `motorsizer run STUDY [--out DIR]`.

use std::path::PathBuf;

use clap::Args;
use motorsizer::catalog::Catalog;
use motorsizer::output::{self, summary::Summary};
use motorsizer::paper::Relation;
use motorsizer::screen::Drive;
use motorsizer::study::Study;

use super::Failure;

#[derive(Debug, Args)]
pub struct RunArgs {
    /// The study TOML file.
    #[arg(default_value = super::DEFAULT_STUDY)]
    pub study: PathBuf,
    /// Output folder (default: results/<study name>/).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

fn opt(v: Option<f64>, prec: usize) -> String {
    v.map_or("-".into(), |x| format!("{x:.prec$}"))
}

pub fn run(args: RunArgs) -> Result<(), Failure> {
    let study = Study::load(&args.study).map_err(Failure::bad_input)?;
    let catalog = Catalog::load(&study.catalog_path).map_err(Failure::bad_input)?;
    for w in catalog.warnings() {
        eprintln!("warning: {w}");
    }
    // A study naming an unknown motor is bad input; a physics failure is not.
    let result = motorsizer::run::run(&study, &catalog).map_err(|e| match e {
        motorsizer::reference::SizingError::Physics { .. } => Failure::other(e),
        _ => Failure::bad_input(format!("{}: {e}", args.study.display())),
    })?;
    let dir = args
        .out
        .unwrap_or_else(|| PathBuf::from("results").join(&study.name));
    let written = output::write_run(&dir, &study, &result).map_err(Failure::other)?;
    print_summary(&Summary::new(&study, &result));
    println!();
    for p in written {
        println!("wrote {}", p.display());
    }
    Ok(())
}

fn print_summary(s: &Summary) {
    println!("study {} with catalog {}", s.study, s.inputs.catalog);
    if let Some(t) = &s.traction {
        println!(
            "traction  {} at i = {}: gradeability {:.2} % continuous, {:.2} % peak at {} km/h; \
             top speed {:.1} km/h; usable ratios {} .. {}",
            t.motor_id,
            t.gear_ratio,
            t.gradeability_cont_pct,
            t.gradeability_peak_pct,
            s.inputs.cleaning_speed_kmh,
            t.top_speed_kmh,
            opt(t.usable_ratio_min, 3),
            opt(t.usable_ratio_max, 3),
        );
    }
    let f = &s.fan;
    println!(
        "fan       k1 = {:.4e}, k2 = {:.4e} N m s2/rad2; RMS {:.2} N m at {:.0} rpm; run-up {:.2} s; \
         J = {:.4} kg m2{}",
        f.k1_nms2_per_rad2,
        f.k2_nms2_per_rad2,
        f.rms_torque_nm,
        f.set_point_rpm,
        f.accel_time_s,
        f.inertia_kgm2,
        match (f.n_max_rpm, f.n_max_field_weakening_rpm) {
            (Some(n), Some(fw)) => format!(
                "; n_max {n:.1} rpm ({fw:.1} rpm with field weakening) for the [fan.rating] motor"
            ),
            _ => String::new(),
        },
    );
    let h = &s.hydraulic;
    println!(
        "hydraulic P_RMS,C {:.2} kW, P_RMS,I {:.2} kW, P_MAX,I {:.2} kW, eq. (12) P_RMS {:.2} kW \
         (true RMS of the sum {:.2} kW), peak {:.2} kW at {:.0} rpm",
        h.p_rms_continuous_kw,
        h.p_rms_intermittent_kw,
        h.p_peak_intermittent_kw,
        h.p_rms_total_kw,
        h.p_rms_of_sum_kw,
        h.p_peak_total_kw,
        h.pump_speed_rpm,
    );
    println!();
    println!("screening ({})", s.screening.method);
    for (drive, c) in [
        (Drive::Traction, &s.screening.traction),
        (Drive::Fan, &s.screening.fan),
        (Drive::Hydraulic, &s.screening.hydraulic),
    ] {
        match &c.lightest_feasible {
            Some(b) => println!(
                "  {:<9} {:>5} designs, {:>5} feasible; lightest: {} ({:.1} kg{}{}), binding {} ({:+.1} %)",
                drive.as_str(),
                c.designs,
                c.feasible,
                b.motor_id,
                b.mass_kg,
                b.gear_ratio.map_or(String::new(), |i| format!(", i = {i}")),
                b.set_point_rpm.map_or(String::new(), |n| format!(
                    ", {n:.0} rpm, open {}",
                    b.open_fraction.unwrap_or(0.0)
                )),
                b.binding_check,
                100.0 * b.binding_margin,
            ),
            None => println!(
                "  {:<9} {:>5} designs, none feasible",
                drive.as_str(),
                c.designs
            ),
        }
    }
    if let Some(rows) = &s.paper_comparison {
        println!();
        println!(
            "{:<36} {:>12} {:>12} {:>11}  agrees",
            "paper value", "paper", "computed", "difference"
        );
        for r in rows {
            let paper = match r.relation {
                Relation::GreaterThan => format!("> {}", r.paper),
                Relation::Within { .. } if r.paper.abs() < 0.01 => format!("{:.2e}", r.paper),
                Relation::Within { .. } => format!("{}", r.paper),
            };
            println!(
                "{:<36} {:>12} {:>12} {:>11}  {}",
                r.key,
                paper,
                r.computed.map_or("-".into(), |c| if c.abs() < 0.01 {
                    format!("{c:.5e}")
                } else {
                    format!("{c:.4}")
                }),
                r.difference.map_or("-".into(), |d| format!("{d:+.3e}")),
                if r.agrees { "yes" } else { "NO" }
            );
        }
    }
}
