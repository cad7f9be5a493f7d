//! `motorsizer simulate STUDY --drive NAME ... --out DIR`: one design of any drive of the
//! study. Traction and fan drives run their closed loop (trace.csv with the loop's columns);
//! pump and duty drives are evaluated on their exact load cycle (trace.csv of the motor's
//! operating points), with the design's checks in summary.json.

use std::path::PathBuf;

use clap::Args;
use motorsizer::catalog::{Catalog, Motor, Role};
use motorsizer::numfmt;
use motorsizer::output::{
    self,
    simulation::{FanSimulation, TractionSimulation},
};
use motorsizer::reference::motor_for;
use motorsizer::sim::{self, DormandPrince45, FanRunOptions, Rk4, Tolerance};
use motorsizer::study::{DriveKind, FanStudy, RoadSource, Study, TractionStudy};
use motorsizer::sweep::Params;
use motorsizer::units::rpm_to_rad_s;

use super::Failure;

#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The study TOML file.
    pub study: PathBuf,
    /// The study's drive to simulate, by name (the paper and default studies name theirs
    /// `traction`, `fan` and `hydraulic`).
    #[arg(long)]
    pub drive: String,
    /// Catalog motor id (default: the study's reference motor; for the fan, none: the
    /// study's inertia and acceleration-torque limit alone).
    #[arg(long)]
    pub motor: Option<String>,
    /// Gear ratio of a traction or duty drive (default: the drive's gearbox ratio).
    #[arg(long, allow_negative_numbers = true)]
    pub ratio: Option<f64>,
    /// Fan speed set-point, min^-1 (default: the study's set_point_rpm).
    #[arg(long, allow_negative_numbers = true)]
    pub speed_rpm: Option<f64>,
    /// Seed of the random road profile (default: the study's sweep.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// A cycle file for a traction drive, in place of the study's load case: a time-based CSV
    /// (`time_s, speed_kmh, grade_pct`), a distance-based CSV (`distance_m, speed_kmh,
    /// grade_pct[, stop_s]`) or a VECTO driving cycle (`.vdri`); the format is chosen by the
    /// extension (`.vdri`) or the CSV header. summary.json then gives the cycle's wheel, shaft
    /// and DC energies, the steps taken and the design's checks on it.
    #[arg(long)]
    pub cycle: Option<PathBuf>,
    /// Fixed RK4 step, s (default: adaptive Dormand-Prince, checked against a 1 ms RK4
    /// reference).
    #[arg(long, allow_negative_numbers = true)]
    pub step_s: Option<f64>,
    /// Output folder for trace.csv and summary.json.
    #[arg(long)]
    pub out: PathBuf,
}

fn positive(name: &str, v: Option<f64>) -> Result<(), Failure> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => Err(Failure::bad_input(format!(
            "--{name} {x}: expected a finite number > 0"
        ))),
        _ => Ok(()),
    }
}

pub fn run(args: SimulateArgs) -> Result<(), Failure> {
    positive("ratio", args.ratio)?;
    positive("speed-rpm", args.speed_rpm)?;
    positive("step-s", args.step_s)?;
    let study = Study::load(&args.study).map_err(Failure::bad_input)?;
    let catalog = Catalog::load(&study.catalog_path).map_err(Failure::bad_input)?;
    let Some(d) = study.drives.iter().position(|d| d.name == args.drive) else {
        return Err(Failure::bad_input(format!(
            "--drive {:?}: the study {} has the drives {}",
            args.drive,
            args.study.display(),
            study
                .drives
                .iter()
                .map(|d| format!("{:?} ({})", d.name, d.kind().as_str()))
                .collect::<Vec<_>>()
                .join(", ")
        )));
    };
    if args.cycle.is_some() && !matches!(study.drives[d].kind, DriveKind::Traction(_)) {
        return Err(Failure::bad_input(format!(
            "--cycle drives a traction drive, and {} is a {} drive (a cycle's power columns \
             reach a pump drive through a shift phase's pto_drive)",
            args.drive,
            study.drives[d].kind().as_str()
        )));
    }
    match &study.drives[d].kind {
        DriveKind::Fan(f) => fan(&args, &study, f, &catalog),
        DriveKind::Traction(t) => traction(&args, &study, t, &catalog),
        DriveKind::Pump(_) | DriveKind::Duty(_) => cycle(&args, &study, d, &catalog),
    }
}

/// A pump or duty design on its exact load cycle.
fn cycle(args: &SimulateArgs, study: &Study, d: usize, catalog: &Catalog) -> Result<(), Failure> {
    let drive = &study.drives[d];
    let Some(id) = &args.motor else {
        return Err(Failure::bad_input(format!(
            "simulate --drive {}: give --motor ID (a {} drive has no reference motor)",
            drive.name,
            drive.kind().as_str()
        )));
    };
    let motor = catalog.index_of(id).ok_or_else(|| {
        Failure::bad_input(format!(
            "--motor {id:?}: not in the catalog {}",
            catalog.name()
        ))
    })?;
    let params = match &drive.kind {
        DriveKind::Duty(u) => Params::Duty {
            ratio: args.ratio.unwrap_or(u.gearbox.ratio),
        },
        _ => Params::Pump,
    };
    let ctx = motorsizer::sweep::Context::new(study, catalog).map_err(Failure::bad_input)?;
    let spec = motorsizer::sweep::DesignSpec {
        drive: d,
        motor,
        params,
        inverter: (!drive.inverters.is_empty()).then_some(0),
    };
    let (o, judged) = ctx.evaluate_judged(spec, None);
    let mut trace = String::from("time_s,torque_nm,motor_speed_rpm\n");
    for p in &judged.points {
        trace.push_str(&format!(
            "{},{},{}\n",
            numfmt::fmt_time(p.time_s),
            numfmt::fmt(p.torque_nm),
            numfmt::fmt(motorsizer::units::rad_s_to_rpm(p.speed_rad_s))
        ));
    }
    let trace_path = args.out.join("trace.csv");
    output::atomic_write(&trace_path, trace.as_bytes()).map_err(Failure::other)?;
    let summary = output::simulation::CycleSimulation::new(&study.name, &drive.name, &o);
    let summary_path = args.out.join("summary.json");
    output::write_json(&summary_path, &summary).map_err(Failure::other)?;
    println!(
        "{} ({}) with {}: RMS torque {:.2} N m, peak {:.2} N m, winding {:.1} C, {:.3} kWh DC per shift, {}",
        drive.name,
        drive.kind().as_str(),
        o.motor_id,
        o.metrics.rms_torque_nm,
        o.metrics.peak_torque_nm,
        o.metrics.thermal_peak_winding_c,
        o.metrics.energy_dc_kwh,
        if o.feasible() {
            "feasible".to_string()
        } else {
            format!("infeasible ({})", o.binding_check())
        }
    );
    println!("wrote {}", trace_path.display());
    println!("wrote {}", summary_path.display());
    Ok(())
}

fn fan(args: &SimulateArgs, study: &Study, f: &FanStudy, catalog: &Catalog) -> Result<(), Failure> {
    let motor = match &args.motor {
        Some(id) => {
            Some(motor_for(catalog, "--motor", id, &[Role::Fan]).map_err(Failure::bad_input)?)
        }
        None => None,
    };
    let params = motorsizer::simulate::fan_params(
        f,
        &study.simulation,
        motor,
        args.speed_rpm.map(rpm_to_rad_s),
    )
    .map_err(Failure::other)?;
    let mut options = FanRunOptions {
        keep_trace: true,
        cont_torque_nm: motor.map(|m| m.cont_torque_nm),
        ..FanRunOptions::default()
    };
    let (run, integrator) = match args.step_s {
        Some(h) => {
            options.step_s = Some(h);
            (sim::run_fan_with(&params, &options, &Rk4), "rk4")
        }
        None => {
            options.adaptive = Some(Tolerance::default());
            (
                sim::run_fan_with(&params, &options, &DormandPrince45),
                "dormand-prince-45",
            )
        }
    };
    let run = run.map_err(Failure::other)?;
    let mut trace = Vec::new();
    sim::write_trace_csv(run.trace.as_deref().unwrap_or(&[]), &mut trace)
        .map_err(Failure::other)?;
    let trace_path = args.out.join("trace.csv");
    output::atomic_write(&trace_path, &trace).map_err(Failure::other)?;
    let (f7, f8) = motorsizer::plots::figures::fig7_8(&run).map_err(Failure::other)?;
    write_plots(&args.out, &[f7, f8])?;
    let summary = FanSimulation::new(
        &study.name,
        motor.map(|m| m.id.as_str()),
        &params,
        &run,
        integrator,
    );
    let summary_path = args.out.join("summary.json");
    output::write_json(&summary_path, &summary).map_err(Failure::other)?;
    let r = &summary.results;
    println!(
        "fan at {:.0} rpm, J = {:.4} kg m2: start-up {:.2} s, peak torque {:.2} N m at {:.2} s, \
         RMS torque {:.2} N m over {:.1} s, largest speed error after start-up {:.2} rpm, \
         shaft energy {:.3} kWh",
        summary.parameters.set_point_rpm,
        summary.parameters.inertia_kgm2,
        r.startup_s,
        r.accumulated.peak_torque_nm,
        r.accumulated.peak_torque_time_s,
        r.accumulated.rms_torque_nm,
        r.accumulated.duration_s,
        r.max_speed_error_rpm,
        r.accumulated.energy_motoring_kwh,
    );
    println!("wrote {}", trace_path.display());
    println!("wrote {}", summary_path.display());
    Ok(())
}

fn traction(
    args: &SimulateArgs,
    study: &Study,
    t: &TractionStudy,
    catalog: &Catalog,
) -> Result<(), Failure> {
    let motor = traction_motor(args, t, catalog)?;
    let v = study
        .vehicle
        .as_ref()
        .expect("a traction study has a vehicle");
    let params = motorsizer::simulate::traction_params(v, t, &study.simulation, motor, args.ratio)
        .map_err(Failure::other)?;
    let seed = args
        .seed
        .unwrap_or_else(|| motorsizer::simulate::profile_seed(study.seed, 0));
    let cycle = match &args.cycle {
        Some(path) => Some(
            motorsizer::sim::cycle_file::load(path, &Default::default())
                .map_err(Failure::bad_input)?,
        ),
        None => None,
    };
    let profile = match &cycle {
        Some(c) => c.profile.clone(),
        None => traction_profile(t, seed)?,
    };
    let (run, integrator) = run_traction_loop(args, &params, &profile)?;
    let mut trace = Vec::new();
    sim::write_traction_trace_csv(run.trace.as_deref().unwrap_or(&[]), &mut trace)
        .map_err(Failure::other)?;
    let trace_path = args.out.join("trace.csv");
    output::atomic_write(&trace_path, &trace).map_err(Failure::other)?;
    traction_plots(args, &run, motor)?;
    let seed_used = match (&t.road, &cycle) {
        (RoadSource::Random(_), None) => Some(seed),
        _ => None,
    };
    let mut summary =
        TractionSimulation::new(&study.name, &motor.id, seed_used, &params, &run, integrator);
    if let (Some(c), Some(path)) = (&cycle, &args.cycle) {
        summary.cycle = Some(cycle_run(args, study, catalog, (path, c), &run, motor)?);
    }
    let summary_path = args.out.join("summary.json");
    output::write_json(&summary_path, &summary).map_err(Failure::other)?;
    let r = &summary.results;
    println!(
        "traction {} at i = {}: {:.0} s mission, peak torque {:.1} N m at {:.1} s (rating {:.0} N m), \
         RMS torque {:.1} N m, largest speed error {:.4} km/h, shaft energy {:.3} kWh",
        motor.id,
        params.gearbox.ratio,
        summary.parameters.mission_s,
        r.accumulated.peak_torque_nm,
        r.accumulated.peak_torque_time_s,
        r.peak_torque_rating_nm,
        r.accumulated.rms_torque_nm,
        r.max_speed_error_kmh,
        r.accumulated.energy_motoring_kwh,
    );
    println!("wrote {}", trace_path.display());
    println!("wrote {}", summary_path.display());
    Ok(())
}

/// The design judged with the cycle at `path` as its load case (the study's traction drive
/// with that road, one run), and the cycle's energies from the loop's run.
fn cycle_run(
    args: &SimulateArgs,
    study: &Study,
    catalog: &Catalog,
    (path, c): (&PathBuf, &motorsizer::sim::cycle_file::CycleFile),
    run: &sim::TractionRun,
    motor: &Motor,
) -> Result<output::simulation::CycleRun, Failure> {
    let mut s = study.clone();
    let d = (s.drives.iter())
        .position(|x| x.name == args.drive)
        .expect("the drive was found");
    let DriveKind::Traction(t) = &mut s.drives[d].kind else {
        unreachable!("checked to be a traction drive")
    };
    t.road = RoadSource::Csv(path.clone());
    t.road_profiles = 1;
    let ratio = args.ratio.unwrap_or(t.gearbox.ratio);
    let ctx = motorsizer::sweep::Context::new(&s, catalog).map_err(Failure::bad_input)?;
    let o = ctx.evaluate_spec(motorsizer::sweep::DesignSpec {
        drive: d,
        motor: catalog.index_of(&motor.id).expect("a catalog motor"),
        params: Params::Traction { ratio },
        inverter: (!s.drives[d].inverters.is_empty()).then_some(0),
    });
    let settings = motorsizer::sweep::evaluate::thermal_settings(study, motor);
    let thermal =
        motorsizer::thermal::ThermalModel::from_motor(motor, &settings).map_err(Failure::other)?;
    let winding = o
        .metrics
        .thermal_peak_winding_c
        .clamp(thermal.params.sink_temp_c, thermal.params.limit_c);
    let rows = run.trace.as_deref().unwrap_or(&[]);
    let points = motorsizer::sweep::mission::samples(rows);
    let e = motorsizer::losses::mission_energy(&thermal.losses, &points, winding)
        .map_err(Failure::other)?;
    Ok(output::simulation::CycleRun {
        file: path.display().to_string(),
        format: c.format.as_str(),
        duration_s: c.duration_s,
        distance_m: c.distance_m,
        net_elevation_m: c.net_elevation_m,
        shaft_energy_kwh: motorsizer::units::j_to_kwh(e.shaft_j),
        dc_energy_kwh: motorsizer::units::j_to_kwh(e.dc_net_j()),
        checks: output::simulation::CheckSummary::of(&o),
        feasible: o.feasible(),
        binding_check: o.binding_check(),
        message: o.message(),
    })
}

/// The traction motor: `--motor`, else the study's reference motor.
fn traction_motor<'a>(
    args: &SimulateArgs,
    t: &TractionStudy,
    catalog: &'a Catalog,
) -> Result<&'a Motor, Failure> {
    let id = match (&args.motor, &t.reference_motor) {
        (Some(id), _) | (None, Some(id)) => id.clone(),
        (None, None) => {
            return Err(Failure::bad_input(
                "simulate --drive traction: give --motor ID (the study names no \
                 traction.reference_motor)",
            ));
        }
    };
    let key = if args.motor.is_some() {
        "--motor"
    } else {
        "traction.reference_motor"
    };
    motor_for(catalog, key, &id, &[Role::Traction]).map_err(Failure::bad_input)
}

/// The road profile of the drive (a bad or missing CSV file is bad input).
fn traction_profile(t: &TractionStudy, seed: u64) -> Result<sim::RoadProfile, Failure> {
    motorsizer::simulate::road_profile(t, seed).map_err(|e| match &e {
        motorsizer::simulate::SimulateError::Sim(sim::SimError::BadRows { .. })
        | motorsizer::simulate::SimulateError::Sim(sim::SimError::Io { .. }) => {
            Failure::bad_input(e)
        }
        _ => Failure::other(e),
    })
}

/// The traction loop with its trace: RK4 with `--step-s`, else adaptive ROS34PW2 (with the
/// integrator's name).
fn run_traction_loop(
    args: &SimulateArgs,
    params: &sim::TractionLoopParams,
    profile: &sim::RoadProfile,
) -> Result<(sim::TractionRun, &'static str), Failure> {
    let mut options = sim::TractionRunOptions {
        keep_trace: true,
        ..sim::TractionRunOptions::default()
    };
    let (run, integrator) = match args.step_s {
        Some(h) => {
            options.step_s = Some(h);
            options.adaptive = None;
            (
                sim::run_traction_with(params, profile, &options, &Rk4),
                "rk4",
            )
        }
        None => (sim::run_traction(params, profile, &options), "ros34pw2"),
    };
    Ok((run.map_err(Failure::other)?, integrator))
}

/// Figs. 3 and 4 and the operating points on the motor's envelopes, from the run's trace.
fn traction_plots(
    args: &SimulateArgs,
    run: &sim::TractionRun,
    motor: &Motor,
) -> Result<(), Failure> {
    let rows = run.trace.as_deref().unwrap_or(&[]);
    let mut tt = motorsizer::plots::TractionTrace::default();
    for r in rows {
        tt.time_s.push(r.time_s);
        tt.grade_pct.push(r.grade_pct);
        tt.speed_ref_kmh.push(r.speed_ref_kmh);
        tt.speed_kmh.push(r.speed_kmh);
        tt.torque_nm.push(r.torque_nm);
    }
    let (f3, f4) = motorsizer::plots::figures::fig3_4(&tt, Some(motor)).map_err(Failure::other)?;
    let env = motorsizer::plots::figures::operating_points(
        "envelope-traction",
        &motorsizer::plots::EnvelopePoints {
            motor: motor.id.clone(),
            drive: args.drive.clone(),
            continuous: motor.continuous_envelope(),
            peak: motor.peak_envelope(),
            points: rows
                .iter()
                .map(|r| (r.motor_speed_rpm, r.torque_nm))
                .collect(),
        },
    )
    .map_err(Failure::other)?;
    write_plots(&args.out, &[f3, f4, env])
}

fn write_plots(dir: &std::path::Path, figs: &[motorsizer::plots::Figure]) -> Result<(), Failure> {
    for f in figs {
        let p = dir.join("plots").join(format!("{}.svg", f.id));
        output::atomic_write(&p, f.svg.as_bytes()).map_err(Failure::other)?;
        println!("wrote {}", p.display());
    }
    Ok(())
}
