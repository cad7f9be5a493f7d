//! The pictures and the report page of a run: every figure of the paper (Figs. 1–9) for the
//! drives the study has, the Pareto front of the drive sets, and per member of the
//! minimum-mass set its operating points on the envelope and its winding temperature over
//! the periodic steady state; all as SVG under `DIR/plots/`, and one self-contained
//! `DIR/report.html`.
//!
//! Nothing is simulated here: the traces, operating points and winding temperatures are the
//! ones the evaluation judged ([`crate::run::JudgedDesign`]), so a figure shows what
//! `designs.csv` says.

use std::path::{Path, PathBuf};

use crate::check::Check;
use crate::plots::figures::{self, Figure};
use crate::plots::{EnvelopePoints, TractionTrace};
use crate::report::{self, CheckRow, DriveChecks, PaperRow, Report, Table};
use crate::run::{JudgedDesign, RunResult};
use crate::sim::TractionTraceRow;
use crate::study::{DriveKind, Study};
use crate::sweep::Outcome;
use crate::units::{m_s_to_kmh, rad_s_to_rpm};

use super::OutputError;
use super::summary::{Summary, set_members};

fn render(e: impl std::fmt::Display) -> OutputError {
    OutputError::Serialize {
        path: "plots".into(),
        message: e.to_string(),
    }
}

fn traction_trace(rows: &[TractionTraceRow], mission: String) -> TractionTrace {
    let mut t = TractionTrace {
        mission,
        ..TractionTrace::default()
    };
    for r in rows {
        t.time_s.push(r.time_s);
        t.grade_pct.push(r.grade_pct);
        t.speed_ref_kmh.push(r.speed_ref_kmh);
        t.speed_kmh.push(r.speed_kmh);
        t.torque_nm.push(r.torque_nm);
    }
    t
}

/// Names figure `f` after its drive: the title says which drive, and the id (the plot's
/// file name) gets the drive's name unless it is the first drive of its kind (so the paper's
/// `fig1` … `fig9` keep their names).
fn for_drive(mut f: Figure, drive: &str, first_of_kind: bool) -> Figure {
    f.title = format!("{} · drive {drive}", f.title.replace("Sweeper ", ""));
    if !first_of_kind {
        f.id = format!("{}-{drive}", f.id);
    }
    f
}

/// The Pareto figure: every feasible set (as far as kept, at most 60 000) in grey, the front
/// on top.
fn pareto(r: &RunResult) -> Result<Option<Figure>, OutputError> {
    if r.sets.front.is_empty() {
        return Ok(None);
    }
    let mut points: Vec<(f64, f64)> = vec![(0.0, 0.0)];
    for d in &r.sweep.drives {
        let mut next = Vec::new();
        'outer: for a in &points {
            for b in &d.feasible_points {
                if next.len() >= 60_000 {
                    break 'outer;
                }
                next.push((a.0 + b[0], a.1 + b[1]));
            }
        }
        points = next;
    }
    let first = points.len();
    points.extend(r.sets.front.iter().map(|p| (p.v[0], p.v[1])));
    let front: Vec<usize> = (first..points.len()).collect();
    let mut labels = vec![(first, "min mass".to_string())];
    if points.len() - 1 != first {
        labels.push((points.len() - 1, "min energy".to_string()));
    }
    Ok(Some(
        figures::pareto(&points, &front, &labels).map_err(render)?,
    ))
}

/// The judged design of drive `d`: the minimum-mass set's member, else (traction) the
/// reference design.
fn judged_of(r: &RunResult, d: usize) -> Option<&JudgedDesign> {
    r.chosen_judged
        .iter()
        .find(|j| j.outcome.spec.drive == d)
        .or(r.reference_designs.get(d).and_then(Option::as_ref))
}

/// The figures of the paper for drive `d`.
fn paper_figures(
    study: &Study,
    catalog: &crate::catalog::Catalog,
    r: &RunResult,
    d: usize,
) -> Result<Vec<Figure>, OutputError> {
    let drive = &study.drives[d];
    let first = study.drives.iter().position(|x| x.kind() == drive.kind()) == Some(d);
    let judged = judged_of(r, d);
    let motor = judged.map(|j| &catalog.motors()[j.outcome.spec.motor]);
    let mut out = Vec::new();
    match &drive.kind {
        DriveKind::Traction(t) => {
            let v = study
                .vehicle
                .as_ref()
                .expect("a traction study has a vehicle");
            let reference = t.reference_motor.as_deref().and_then(|id| catalog.get(id));
            let speed = m_s_to_kmh(t.requirements.cleaning_speed_m_s);
            out.push(figures::fig1(v, &t.gearbox, reference, speed).map_err(render)?);
            let grades = [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0];
            let top = m_s_to_kmh(t.requirements.top_speed_m_s);
            let f2 = figures::fig2(v, &t.gearbox, reference, &grades, t.demand_accel_m_s2, top);
            out.push(f2.map_err(render)?);
            if let Some(rows) = judged.and_then(|j| j.judged.traction_trace.as_deref()) {
                let (f3, f4) = figures::fig3_4(&traction_trace(rows, mission_name(t)), motor)
                    .map_err(render)?;
                out.extend([f3, f4]);
            }
        }
        DriveKind::Fan(f) => {
            let rated = rad_s_to_rpm(f.rated_speed_rad_s);
            let (f5, f6) = figures::fig5_6(&f.load, rated, motor).map_err(render)?;
            out.extend([f5, f6]);
            if let Some(run) = judged.and_then(|j| j.judged.fan_run.as_ref()) {
                let (f7, f8) = figures::fig7_8(run).map_err(render)?;
                out.extend([f7, f8]);
            }
        }
        DriveKind::Pump(p) => {
            out.push(figures::fig9(p.reference_scenario()).map_err(render)?);
        }
        DriveKind::Duty(_) => {}
    }
    Ok(out
        .into_iter()
        .map(|f| for_drive(f, &drive.name, first))
        .collect())
}

/// Per member of the minimum-mass set: operating points on the envelope and the winding
/// temperature over the periodic cycle, both as judged.
fn member_figures(
    study: &Study,
    catalog: &crate::catalog::Catalog,
    j: &JudgedDesign,
) -> Result<Vec<Figure>, OutputError> {
    let m = &catalog.motors()[j.outcome.spec.motor];
    let drive = &study.drives[j.outcome.spec.drive].name;
    let points = j
        .judged
        .points
        .iter()
        .map(|p| (rad_s_to_rpm(p.speed_rad_s), p.torque_nm))
        .collect();
    let mut out = vec![
        figures::operating_points(
            &format!("envelope-{drive}"),
            &EnvelopePoints {
                motor: m.id.clone(),
                drive: drive.clone(),
                continuous: m.continuous_envelope(),
                peak: m.peak_envelope(),
                points,
            },
        )
        .map_err(render)?,
    ];
    if !j.judged.winding.is_empty() {
        out.push(
            figures::winding_temperature(
                &format!("winding-{drive}"),
                &m.id,
                &j.judged.winding,
                j.judged.winding_limit_c,
            )
            .map_err(render)?,
        );
    }
    Ok(out)
}

/// Every figure of the run, in report order (the Pareto figure first, if any).
pub fn figures(
    study: &Study,
    catalog: &crate::catalog::Catalog,
    r: &RunResult,
) -> Result<Vec<Figure>, OutputError> {
    let mut out: Vec<Figure> = pareto(r)?.into_iter().collect();
    out.extend(route_figure(study)?);
    for d in 0..study.drives.len() {
        out.extend(paper_figures(study, catalog, r, d)?);
    }
    for j in &r.chosen_judged {
        out.extend(member_figures(study, catalog, j)?);
    }
    Ok(out)
}

fn check_rows(o: &Outcome) -> Vec<CheckRow> {
    let fmt = |c: &Check, v: f64| format!("{v:.3} {}", c.unit().typeset());
    o.checks
        .iter()
        .map(|c| CheckRow {
            assumed: (o.assumed.iter())
                .filter(|a| c.kind.rests_on().contains(&a.as_str()))
                .cloned()
                .collect::<Vec<_>>()
                .join(", "),
            check: c.name().to_string(),
            required: fmt(c, c.required),
            available: fmt(c, c.available),
            margin: format!("{:+.1} %", 100.0 * c.margin()),
            passed: c.passed(),
        })
        .collect()
}

/// The leaves of a JSON value as (dotted key, text), in order.
fn leaves(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, String)>) {
    match v {
        serde_json::Value::Object(o) => {
            for (k, x) in o {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaves(&key, x, out);
            }
        }
        serde_json::Value::Null => {}
        x => out.push((
            prefix.to_string(),
            x.to_string().trim_matches('"').to_string(),
        )),
    }
}

/// A member's parameters as text: ratio, set-point and governing duty, or nothing.
fn member_parameters(m: &super::summary::Member) -> String {
    let opt = |v: Option<f64>, p: usize| v.map(|x| format!("{x:.p$}"));
    match (
        opt(m.gear_ratio, 2),
        opt(m.set_point_rpm, 0),
        m.open_fraction,
        m.period_s,
    ) {
        (Some(r), _, _, _) => format!("i = {r}"),
        (None, Some(sp), Some(o), Some(p)) => format!("{sp} min⁻¹, duty {o:.2} / {p:.0} s"),
        _ => "-".into(),
    }
}

/// The table of the best sets: the totals, then per drive its motor and parameters.
fn best_sets_table(study: &Study, s: &Summary) -> Table {
    let mut headers: Vec<String> = [
        "set",
        "mass [kg]",
        "energy [kWh/shift]",
        "motors [kg]",
        "battery [kg]",
    ]
    .map(String::from)
    .to_vec();
    for d in &study.drives {
        headers.push(format!("{} ({})", d.name, d.kind().as_str()));
        headers.push(format!("{} parameters", d.name));
    }
    let rows = (s.best_sets.by_objective.iter())
        .filter_map(|best| {
            let b = best.set.as_ref()?;
            let mut row = vec![
                format!("least {}", best.objective.replace('_', " ")),
                format!("{:.1}", b.mass_kg),
                format!("{:.2}", b.energy_kwh),
                format!("{:.1}", b.motor_mass_kg),
                format!("{:.1}", b.battery_mass_kg),
            ];
            for m in &b.members {
                row.push(m.motor_id.clone());
                row.push(member_parameters(m));
            }
            Some(row)
        })
        .collect();
    Table { headers, rows }
}

/// The shift's route figure: each phase's cycle once, from the study's cycle files (`None`
/// without a route).
fn route_figure(study: &Study) -> Result<Option<Figure>, OutputError> {
    if study.shift.phases.is_empty() {
        return Ok(None);
    }
    let mut route = crate::plots::RouteTrace::default();
    let mut offset = 0.0;
    for p in &study.shift.phases {
        let prof = &p.cycle.profile;
        let (t, v, g) = (prof.times_s(), prof.speeds_m_s(), prof.grades_pct());
        let t0 = t.first().copied().unwrap_or(0.0);
        for k in 0..t.len() {
            let at = offset + t[k] - t0;
            route.speed_ref_kmh.push((at, m_s_to_kmh(v[k])));
            if k > 0 {
                route.grade_pct.push((at, g[k - 1]));
            }
            route.grade_pct.push((at, g[k]));
        }
        offset += p.cycle.duration_s;
        route.phases.push(p.name.clone());
    }
    let svg = crate::plots::route_svg(&route).map_err(render)?;
    Ok(Some(Figure::new(
        "route",
        "The shift's route (each phase once)",
        svg,
    )))
}

/// The load cases of every traction drive, and the shift's route with the energy per phase
/// of the minimum-mass set's first traction design.
fn duty_tables(study: &Study, r: &RunResult) -> Vec<(String, Table)> {
    let mut out: Vec<(String, Table)> = load_case_table(study).into_iter().collect();
    out.push(shift_table(study, r));
    out
}

/// The load cases of every traction drive (`None` without one).
fn load_case_table(study: &Study) -> Option<(String, Table)> {
    let rows: Vec<Vec<String>> = (study.drives.iter())
        .filter_map(|d| match &d.kind {
            DriveKind::Traction(t) => Some(vec![
                d.name.clone(),
                load_case_name(t),
                match t.road_repeat {
                    crate::study::LoadCaseRepeat::Shift => {
                        "all shift long (periodic steady state)".into()
                    }
                    crate::study::LoadCaseRepeat::Once => {
                        "once, from the shift's thermal state".into()
                    }
                },
            ]),
            _ => None,
        })
        .collect();
    (!rows.is_empty()).then(|| {
        (
            "Load cases (what every design must survive)".into(),
            Table {
                headers: ["drive", "load case", "thermal check"]
                    .map(String::from)
                    .to_vec(),
                rows,
            },
        )
    })
}

/// The shift's route with the energy per phase of the minimum-mass set's first traction
/// design (a titled empty table without a route).
fn shift_table(study: &Study, r: &RunResult) -> (String, Table) {
    let sh = &study.shift;
    if sh.phases.is_empty() {
        let note = format!(
            "No route: each drive's judged cycle is repeated for the {} h shift",
            sh.hours
        );
        return (note, Table::default());
    }
    let driven = r.chosen_judged.iter().find(|j| !j.judged.phases.is_empty());
    let mut rows = Vec::new();
    for (k, p) in sh.phases.iter().enumerate() {
        let e = driven.and_then(|j| j.judged.phases.get(k));
        let mut names: Vec<String> = (p.auxiliaries.iter())
            .map(|&d| study.drives[d].name.clone())
            .collect();
        if let Some(d) = p.pto_drive {
            names.push(format!(
                "{} (the cycle's power columns)",
                study.drives[d].name
            ));
        }
        rows.push(vec![
            p.name.clone(),
            format!("{} ({})", file_name(&p.cycle_path), p.cycle.format.as_str()),
            p.repeat.to_string(),
            format!("{:.2}", p.duration_s() / 3600.0),
            format!("{:.1}", p.cycle.distance_m * f64::from(p.repeat) / 1e3),
            format!("{:+.1}", p.cycle.net_elevation_m * f64::from(p.repeat)),
            if names.is_empty() {
                "-".into()
            } else {
                names.join(", ")
            },
            e.map_or("-".into(), |e| format!("{:.2}", e.dc_kwh)),
        ]);
    }
    let title = format!(
        "The shift: {:.2} h, net elevation {:+.1} m{}",
        sh.hours,
        sh.net_elevation_m(),
        driven.map_or(String::new(), |j| format!(
            "; traction energy of the minimum-mass set's {} at i = {}",
            j.outcome.motor_id,
            crate::output::designs_csv::parameters(&j.outcome.spec)
                .0
                .map_or("-".into(), |i| format!("{i}"))
        ))
    );
    (
        title,
        Table {
            headers: [
                "phase",
                "cycle",
                "repeat",
                "time [h]",
                "distance [km]",
                "net elevation [m]",
                "auxiliaries on",
                "traction DC energy [kWh]",
            ]
            .map(String::from)
            .to_vec(),
            rows,
        },
    )
}

/// The hottest load-case mission's name in the subtitles of Figs. 3–4.
fn mission_name(t: &crate::study::TractionStudy) -> String {
    match &t.road {
        crate::study::RoadSource::Random(s) if s.bands == crate::sim::table2_bands() => {
            "Random road-grade mission (Table 2)".into()
        }
        crate::study::RoadSource::Random(_) => {
            "Random road-grade mission (the study's bands)".into()
        }
        crate::study::RoadSource::Csv(p) => format!("Load-case cycle {}", file_name(p)),
    }
}

/// A traction drive's load case, as a person reads it.
fn load_case_name(t: &crate::study::TractionStudy) -> String {
    match &t.road {
        crate::study::RoadSource::Random(s) => format!(
            "random road-grade missions (Table 2 bands unless the study sets them): {} seed(s) of {} s at {} km/h",
            t.road_profiles, s.mission_s, s.speed_kmh
        ),
        crate::study::RoadSource::Csv(p) => format!("cycle {}", file_name(p)),
    }
}

fn file_name(p: &Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// The report page of a run.
pub fn report(study: &Study, r: &RunResult, s: &Summary, figures: Vec<Figure>) -> Report {
    let mut figures = figures;
    let pareto = match figures.first() {
        Some(f) if f.id == "pareto" => Some(figures.remove(0)),
        _ => None,
    };
    let mut inputs = Vec::new();
    if let Ok(v) = serde_json::to_value(&s.inputs) {
        leaves("", &v, &mut inputs);
    }
    let mut checks = Vec::new();
    for (d, j) in r.reference_designs.iter().enumerate() {
        if let Some(j) = j {
            checks.push(DriveChecks {
                drive: format!(
                    "{} (reference motor at the nominal ratio)",
                    study.drives[d].name
                ),
                motor: j.outcome.motor_id.clone(),
                rows: check_rows(&j.outcome),
            });
        }
    }
    if let Some(members) = r.sets.chosen().and_then(|p| set_members(r, &p.key)) {
        for o in members {
            checks.push(DriveChecks {
                drive: format!("{} (chosen set)", study.drives[o.spec.drive].name),
                motor: o.motor_id.clone(),
                rows: check_rows(o),
            });
        }
    }
    let paper = s.paper_comparison.as_ref().map(|rows| {
        rows.iter()
            .map(|c| PaperRow {
                key: c.key.to_string(),
                paper: match c.relation {
                    crate::paper::Relation::GreaterThan => format!("> {}", c.paper),
                    crate::paper::Relation::Within { tolerance } => {
                        format!("{} ± {tolerance}", c.paper)
                    }
                },
                computed: c.computed.map_or("-".into(), |x| format!("{x:.6}")),
                difference: c.difference.map_or("-".into(), |x| format!("{x:+.4}")),
                agrees: c.agrees,
            })
            .collect()
    });
    Report {
        title: study.name.clone(),
        description: study.description.clone(),
        inputs,
        duty: duty_tables(study, r),
        best_sets: best_sets_table(study, s),
        pareto,
        checks,
        figures,
        paper,
        footer: format!(
            "motorsizer {} · {} designs · the paper's errata are in docs/paper-errata.md",
            env!("CARGO_PKG_VERSION"),
            r.designs
        ),
    }
}

/// Writes every figure to `DIR/plots/<id>.svg` and the report to `DIR/report.html`.
pub fn write(
    dir: &Path,
    study: &Study,
    catalog: &crate::catalog::Catalog,
    r: &RunResult,
    s: &Summary,
) -> Result<Vec<PathBuf>, OutputError> {
    let figs = figures(study, catalog, r)?;
    let mut written = Vec::new();
    for f in &figs {
        let p = dir.join("plots").join(format!("{}.svg", f.id));
        super::atomic_write(&p, f.svg.as_bytes())?;
        written.push(p);
    }
    let page = report::html(&report(study, r, s, figs));
    let p = dir.join("report.html");
    super::atomic_write(&p, page.as_bytes())?;
    written.push(p);
    Ok(written)
}
