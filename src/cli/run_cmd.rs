//! `motorsizer run STUDY [--out DIR] [--jobs N]`.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use motorsizer::output::designs_csv::{self, DesignsWriter};
use motorsizer::output::identity::{MARKER, RunMarker};
use motorsizer::output::{self, OutputError, summary::Summary};
use motorsizer::paper::Relation;
use motorsizer::reference::SizingError;

use super::{Failure, common};

#[derive(Debug, Args)]
pub struct RunArgs {
    /// The study TOML file.
    #[arg(default_value = super::DEFAULT_STUDY)]
    pub study: PathBuf,
    /// Output folder (default: results/<study name>/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores). The results are the same for any number.
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Continue an interrupted run of the same study in the output folder from its last
    /// completed design; the results are byte-identical to an uninterrupted run.
    #[arg(long)]
    pub resume: bool,
    /// Overwrite an output folder that holds results of another study (or of this one).
    #[arg(long, conflicts_with = "resume")]
    pub force: bool,
    /// Evaluate only shard I of N (`I/N`, or `auto` from the batch scheduler's environment)
    /// and write the shard's designs.csv and manifest.json, as `motorsizer shard` does; merge
    /// the shards with `motorsizer merge` (docs/cluster.md).
    #[arg(long, conflicts_with_all = ["resume", "force"], requires = "out")]
    pub shard: Option<String>,
    /// The shard count for `--shard auto` where the scheduler does not set one.
    #[arg(long, requires = "shard")]
    pub shard_count: Option<usize>,
}

/// What can stop a run after its inputs were read.
enum RunFailure {
    Sizing(SizingError),
    Output(OutputError),
}

impl From<SizingError> for RunFailure {
    fn from(e: SizingError) -> Self {
        RunFailure::Sizing(e)
    }
}

fn opt(v: Option<f64>, prec: usize) -> String {
    v.map_or("-".into(), |x| format!("{x:.prec$}"))
}

pub fn run(args: RunArgs) -> Result<(), Failure> {
    if let Some(shard) = args.shard {
        return super::shard_cmd::run(super::shard_cmd::ShardArgs {
            study: args.study,
            shard,
            shard_count: args.shard_count,
            out: args
                .out
                .ok_or_else(|| Failure::bad_input("--shard needs --out DIR"))?,
            jobs: args.jobs,
        });
    }
    if args.jobs == Some(0) {
        return Err(Failure::bad_input("--jobs 0: expected at least 1 thread"));
    }
    let (study, catalog) = common::load(&args.study)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&study.name));
    let ctx = motorsizer::sweep::Context::new(&study, &catalog)
        .map_err(|e| Failure::bad_input(format!("{}: {e}", args.study.display())))?;
    let designs_path = dir.join("designs.csv");
    let partial = designs_csv::partial_path(&designs_path);
    let marker = RunMarker::of(&study.name, &args.study, &study.catalog_path)
        .map_err(|e| Failure::bad_input(format!("{}: {e}", args.study.display())))?;
    let resume = decide(&args, &dir, &marker, &partial, &designs_path)?;
    if !resume {
        let _ = std::fs::remove_file(&partial);
    }
    output::write_json(&dir.join(MARKER), &marker).map_err(Failure::other)?;
    let pool = common::pool(args.jobs)?;
    let started = Instant::now();
    let bar = common::progress_bar()?;
    // An interrupted run's complete rows are read back (bit-identical) and the sweep goes on
    // after them.
    let mut initial = motorsizer::sweep::SweepResult::default();
    let mut start = 0;
    let mut writer = if resume {
        let (done, bytes) = designs_csv::read_outcomes_with_length(
            &partial,
            &ctx.space,
            &catalog,
            study.sweep.required_seed_fraction,
        )
        .map_err(|e| {
            Failure::bad_input(format!(
                "{e}\n(the partial results cannot be resumed; use --force to start over)"
            ))
        })?;
        for o in &done {
            initial.add(o);
        }
        eprintln!(
            "resuming {}: {} of {} designs already done",
            dir.display(),
            done.len(),
            ctx.space.len()
        );
        start = done.len();
        DesignsWriter::resume(&designs_path, bytes).map_err(Failure::other)?
    } else {
        DesignsWriter::create(&designs_path).map_err(Failure::other)?
    };
    let mut phases = Phases::default();
    let result = pool.install(|| {
        let t = Instant::now();
        let sweep = motorsizer::sweep::run_sweep(
            &ctx,
            start..ctx.space.len(),
            initial,
            &mut |o| writer.write(o).map_err(RunFailure::Output),
            &|p| {
                bar.set_length(p.total as u64);
                bar.set_position(p.done as u64);
            },
        )?;
        phases.sweep_s = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let r = motorsizer::run::finish(&ctx, sweep).map_err(RunFailure::Sizing);
        phases.finish_s = t.elapsed().as_secs_f64();
        r
    });
    bar.finish_and_clear();
    let result = result.map_err(|e| match e {
        RunFailure::Sizing(e @ SizingError::Physics { .. })
        | RunFailure::Sizing(e @ SizingError::Simulation { .. }) => Failure::other(e),
        RunFailure::Sizing(e) => Failure::bad_input(format!("{}: {e}", args.study.display())),
        RunFailure::Output(e) => Failure::other(e),
    })?;
    writer.finish().map_err(Failure::other)?;
    let t = Instant::now();
    let (summary, mut written) =
        output::write_run(&dir, &study, &result).map_err(Failure::other)?;
    // The figures re-simulate the chosen designs: on the run's pool, so `--jobs` holds for
    // the whole run.
    let pictures = pool
        .install(|| output::pictures::write(&dir, &study, &catalog, &result, &summary))
        .map_err(Failure::other)?;
    phases.outputs_s = t.elapsed().as_secs_f64();
    let wall_s = started.elapsed().as_secs_f64();
    let timing = serde_json::json!({
        "wall_time_s": wall_s,
        "designs": result.designs,
        "designs_per_s": result.designs as f64 / wall_s.max(1e-9),
        "threads": pool.current_num_threads(),
        "phases_s": {
            "sweep": phases.sweep_s,
            "sets_refinement_bound": phases.finish_s,
            "files_plots_report": phases.outputs_s,
        },
    });
    let timing_path = dir.join("timing.json");
    output::write_json(&timing_path, &timing).map_err(Failure::other)?;
    print_summary(&summary);
    println!(
        "\n{} designs in {:.1} s ({:.0} designs/s on {} threads)",
        result.designs,
        wall_s,
        result.designs as f64 / wall_s.max(1e-9),
        pool.current_num_threads()
    );
    written.push(timing_path);
    for p in &written {
        println!("wrote {}", p.display());
    }
    println!(
        "wrote {} plots under {}",
        pictures.len() - 1,
        dir.join("plots").display()
    );
    println!("report: {}", dir.join("report.html").display());
    Ok(())
}

/// Wall time of the run's phases, s (for `timing.json`).
#[derive(Debug, Default)]
struct Phases {
    sweep_s: f64,
    finish_s: f64,
    outputs_s: f64,
}

/// Whether to resume, after checking that the output folder may be written: results of
/// another study (or changed inputs) need `--force`; an interrupted run of this study needs
/// `--resume` (or `--force`); complete results of this study need `--force` to be recomputed.
fn decide(
    args: &RunArgs,
    dir: &std::path::Path,
    marker: &RunMarker,
    partial: &std::path::Path,
    designs: &std::path::Path,
) -> Result<bool, Failure> {
    if args.force {
        return Ok(false);
    }
    let shown = dir.display();
    let has_results = designs.exists() || dir.join("summary.json").exists();
    match RunMarker::read(dir) {
        Some(m) if &m != marker => Err(Failure::bad_input(format!(
            "{shown} holds results of study {:?} (study {}, catalog {}, motorsizer {}), not of \
             this one (study {}, catalog {}, motorsizer {}); use --force to overwrite them or \
             --out to write elsewhere",
            m.study,
            m.study_hash,
            m.catalog_hash,
            m.tool_version,
            marker.study_hash,
            marker.catalog_hash,
            marker.tool_version
        ))),
        Some(_) if partial.exists() => {
            if args.resume {
                Ok(true)
            } else {
                Err(Failure::bad_input(format!(
                    "{shown} holds an interrupted run of this study ({} exists); use --resume to \
                     continue it or --force to start over",
                    partial.display()
                )))
            }
        }
        Some(_) if has_results && args.resume && designs.exists() => {
            // Nothing left to evaluate: the complete rows are read back and the results
            // written again, byte for byte the same.
            std::fs::rename(designs, partial).map_err(|e| {
                Failure::other(format!("{}: cannot reopen: {e}", designs.display()))
            })?;
            Ok(true)
        }
        Some(_) if has_results => Err(Failure::bad_input(format!(
            "{shown} already holds the complete results of this study; use --force to \
             compute them again"
        ))),
        None if has_results || partial.exists() => Err(Failure::bad_input(format!(
            "{shown} holds results that are not marked as this study's ({MARKER} is missing); \
             use --force to overwrite them or --out to write elsewhere"
        ))),
        _ => Ok(false),
    }
}

fn print_summary(s: &Summary) {
    println!("study {} with catalog {}", s.study, s.inputs.catalog);
    if let Some(t) = &s.traction {
        let r = &t.reference;
        println!(
            "traction  {} at i = {}: gradeability {:.2} % continuous, {:.2} % peak at {} km/h; \
             top speed {:.1} km/h; usable ratios {} .. {}",
            r.motor_id,
            r.gear_ratio,
            r.gradeability_cont_pct,
            r.gradeability_peak_pct,
            s.inputs.cleaning_speed_kmh,
            r.top_speed_kmh,
            opt(r.usable_ratio_min, 3),
            opt(r.usable_ratio_max, 3),
        );
        if let Some(d) = &t.design {
            println!(
                "          simulated: RMS {:.1} N m, winding {:.1} C (margin {:.1} K), {:.2} kWh DC per shift, {}",
                d.sim_rms_torque_nm,
                d.thermal_peak_winding_c,
                d.thermal_margin_k,
                d.energy_dc_kwh,
                if d.design_feasible {
                    "feasible".to_string()
                } else {
                    format!("infeasible ({})", d.design_binding_check)
                }
            );
        }
    }
    let f = &s.fan.reference;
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
    let h = &s.hydraulic.reference;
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
    let sw = &s.sweep;
    println!(
        "sweep: {} designs (traction {} with {} road profiles each, fan {}, hydraulic {}); feasible: {} / {} / {}",
        sw.designs,
        sw.traction.designs,
        sw.road_profiles,
        sw.fan.designs,
        sw.hydraulic.designs,
        sw.traction.feasible,
        sw.fan.feasible,
        sw.hydraulic.feasible
    );
    println!(
        "fan: {} designs (motor x set-point) over {} damper duty scenarios each, {} feasible in every one",
        sw.fan_designs, sw.fan_duty_scenarios, sw.fan_designs_feasible_in_every_duty
    );
    println!(
        "\n{:<11} {:>8} {:>9}  {:<24} {:>6}  {:<20} {:>6} {:>10}  {:<20}",
        "best set",
        "mass_kg",
        "energy_kwh",
        "traction",
        "ratio",
        "fan",
        "rpm",
        "duty*",
        "hydraulic"
    );
    for (name, b) in [
        ("min mass", &s.best_sets.min_mass),
        ("min energy", &s.best_sets.min_energy),
    ] {
        match b {
            Some(b) => println!(
                "{:<11} {:>8.1} {:>9.2}  {:<24} {:>6}  {:<20} {:>6} {:>10}  {:<20}",
                name,
                b.mass_kg,
                b.energy_kwh,
                b.traction_motor_id,
                opt(b.gear_ratio, 2),
                b.fan_motor_id,
                opt(b.set_point_rpm, 0),
                match (b.open_fraction, b.period_s) {
                    (Some(o), Some(p)) => format!("{o:.2}/{p:.0}s"),
                    _ => "-".into(),
                },
                b.hydraulic_motor_id
            ),
            None => println!("{name:<11} no feasible set"),
        }
    }
    println!(
        "* the fan design's governing damper duty (open fraction / period): the one of most energy among every duty it passes"
    );
    println!("{} Pareto-optimal sets", s.best_sets.pareto_sets);
    if let (Some(b), Some(c)) = (
        s.lower_bound.total_motor_mass_kg,
        s.lower_bound.catalog_set_motor_mass_kg,
    ) {
        println!(
            "lower bound on the motors' mass {:.1} kg (scaling laws, convex program); the lightest set's motors {:.1} kg, {:+.1} %",
            b,
            c,
            s.lower_bound.gap_pct.unwrap_or(f64::NAN)
        );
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
