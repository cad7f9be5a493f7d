//! The pictures and the report page of a run: every figure of the paper (Figs. 1–9) for the
//! study, the Pareto front of the drive sets, and per motor of the minimum-mass set its
//! operating points on the envelope and its winding temperature over the periodic steady
//! state; all as SVG under `DIR/plots/`, and one self-contained `DIR/report.html`.
//!
//! The traces behind Figs. 3–4 and 7–8 and the operating points are re-simulated here with
//! `keep_trace` (the sweep itself keeps none).

use std::path::{Path, PathBuf};

use crate::catalog::{Catalog, Motor};
use crate::check::Check;
use crate::plots::figures::{self, Figure};
use crate::plots::{EnvelopePoints, TractionTrace, write_svg};
use crate::report::{self, CheckRow, DriveChecks, PaperRow, Report, Table};
use crate::run::RunResult;
use crate::sim::{
    DormandPrince45, FanRunOptions, Tolerance, TractionRunOptions, TractionTraceRow, run_fan_with,
    run_traction,
};
use crate::simulate;
use crate::study::Study;
use crate::sweep::evaluate::pump_segments;
use crate::sweep::mission::{Sample, bin, samples};
use crate::sweep::{DesignSpec, Outcome};
use crate::thermal::{LoadSegment, Periodic, ThermalModel, ThermalSettings};
use crate::units::{m_s_to_kmh, rad_s_to_rpm};

use super::OutputError;
use super::summary::{Summary, set_members};

fn render(e: impl std::fmt::Display) -> OutputError {
    OutputError::Serialize {
        path: "plots".into(),
        message: e.to_string(),
    }
}

fn traction_trace(rows: &[TractionTraceRow]) -> TractionTrace {
    let mut t = TractionTrace::default();
    for r in rows {
        t.time_s.push(r.time_s);
        t.grade_pct.push(r.grade_pct);
        t.speed_ref_kmh.push(r.speed_ref_kmh);
        t.speed_kmh.push(r.speed_kmh);
        t.torque_nm.push(r.torque_nm);
    }
    t
}

/// Winding temperature over one cycle at the periodic steady state, `(time s, °C)`.
fn winding_cycle(m: &Motor, segments: &[LoadSegment]) -> Option<(Vec<(f64, f64)>, f64)> {
    let model = ThermalModel::from_motor(m, &ThermalSettings::default()).ok()?;
    match model.periodic_steady_state(segments, true, 4).ok()? {
        Periodic::Settled(p) => Some((
            p.cycle
                .samples
                .iter()
                .map(|s| (s.time_s, s.winding_c))
                .collect(),
            model.params.limit_c,
        )),
        Periodic::Runaway { .. } => None,
    }
}

/// A chosen motor's operating points `(min⁻¹, N·m)` and its thermal load cycle.
type MotorCycle = (Vec<(f64, f64)>, Vec<LoadSegment>);

/// Operating points `(min⁻¹, N·m)` of mission samples.
fn points(samples: &[Sample]) -> Vec<(f64, f64)> {
    samples
        .iter()
        .map(|s| (rad_s_to_rpm(s.speed_rad_s), s.torque_nm))
        .collect()
}

fn traction_rows(study: &Study, m: &Motor, ratio: f64) -> Option<Vec<TractionTraceRow>> {
    let p = simulate::traction_params(study, m, Some(ratio)).ok()?;
    let profile = simulate::road_profile(study, simulate::profile_seed(study, 0)).ok()?;
    let options = TractionRunOptions {
        keep_trace: true,
        ..TractionRunOptions::default()
    };
    run_traction(&p, &profile, &options).ok()?.trace
}

fn fan_run(
    study: &Study,
    m: Option<&Motor>,
    spec: Option<&DesignSpec>,
) -> Option<crate::sim::FanRun> {
    let p = match spec {
        Some(&DesignSpec::Fan {
            set_point_rad_s,
            open_fraction,
            period_s,
            ..
        }) => simulate::fan_params_with_duty(study, m, set_point_rad_s, open_fraction, period_s),
        _ => simulate::fan_params(study, m, None),
    }
    .ok()?;
    let options = FanRunOptions {
        keep_trace: true,
        adaptive: Some(Tolerance::default()),
        ..FanRunOptions::default()
    };
    run_fan_with(&p, &options, &DormandPrince45).ok()
}

/// Every figure of the run, in report order (the Pareto figure first, if any).
pub fn figures(
    study: &Study,
    catalog: &Catalog,
    r: &RunResult,
) -> Result<Vec<Figure>, OutputError> {
    let mut out = Vec::new();
    // The Pareto front of the sets, every feasible set (as far as kept) in grey.
    if !r.sets.front.is_empty() {
        let [t, f, h] = &r.sweep.feasible_points;
        let mut points = Vec::with_capacity(t.len() * f.len() * h.len().min(1));
        'outer: for a in t {
            for b in f {
                for c in h {
                    if points.len() >= 60_000 {
                        break 'outer;
                    }
                    points.push((a.0 + b.0 + c.0, a.1 + b.1 + c.1));
                }
            }
        }
        let first = points.len();
        points.extend(r.sets.front.iter().map(|p| (p.a, p.b)));
        let front: Vec<usize> = (first..points.len()).collect();
        let mut labels = vec![(first, "min mass".to_string())];
        if points.len() - 1 != first {
            labels.push((points.len() - 1, "min energy".to_string()));
        }
        out.push(figures::pareto(&points, &front, &labels).map_err(render)?);
    }
    let reference = study
        .traction
        .reference_motor
        .as_deref()
        .and_then(|id| catalog.get(id));
    let (v, g) = (&study.vehicle, &study.gearbox);
    out.push(
        figures::fig1(
            v,
            g,
            reference,
            m_s_to_kmh(study.requirements.cleaning_speed_m_s),
        )
        .map_err(render)?,
    );
    out.push(
        figures::fig2(
            v,
            g,
            reference,
            &[0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0],
            study.traction.demand_accel_m_s2,
            m_s_to_kmh(study.requirements.top_speed_m_s),
        )
        .map_err(render)?,
    );
    let min_mass = r.sets.min_mass().and_then(|p| set_members(r, &p.key));
    let traction_motor =
        reference.or_else(|| min_mass.map(|m| &catalog.motors()[m[0].spec.motor()]));
    if let Some(m) = traction_motor
        && let Some(rows) = traction_rows(study, m, g.ratio)
    {
        let (f3, f4) = figures::fig3_4(&traction_trace(&rows), Some(m)).map_err(render)?;
        out.push(f3);
        out.push(f4);
    }
    let fan_outcome = min_mass.map(|m| m[1]);
    let fan_motor = fan_outcome.map(|o| &catalog.motors()[o.spec.motor()]);
    let (f5, f6) = figures::fig5_6(
        &study.fan.load,
        rad_s_to_rpm(study.fan.rated_speed_rad_s),
        fan_motor,
    )
    .map_err(render)?;
    out.push(f5);
    out.push(f6);
    if let Some(run) = fan_run(study, fan_motor, fan_outcome.map(|o| &o.spec)) {
        let (f7, f8) = figures::fig7_8(&run).map_err(render)?;
        out.push(f7);
        out.push(f8);
    }
    out.push(figures::fig9(study.hydraulic.reference_scenario()).map_err(render)?);
    // Per motor of the minimum-mass set: operating points and winding temperature.
    if let Some(members) = min_mass {
        for o in members {
            let m = &catalog.motors()[o.spec.motor()];
            let drive = o.spec.drive().as_str();
            // The operating points and the thermal load cycle the evaluation judged: binned
            // simulated missions for traction and fan, the exact pump cycle for hydraulic.
            let cycle: Option<MotorCycle> = match o.spec {
                DesignSpec::Traction { ratio, .. } => traction_rows(study, m, ratio).map(|r| {
                    let s = samples(&r);
                    (
                        points(&s),
                        bin(&s, crate::sweep::evaluate::TRACTION_THERMAL_WINDOW_S),
                    )
                }),
                DesignSpec::Fan { .. } => fan_run(study, Some(m), Some(&o.spec))
                    .and_then(|r| r.trace)
                    .map(|r| {
                        let s = samples(&r);
                        (
                            points(&s),
                            bin(&s, crate::sweep::evaluate::FAN_THERMAL_WINDOW_S),
                        )
                    }),
                DesignSpec::Hydraulic { .. } => crate::hydraulic::summed_profile(
                    study.hydraulic.reference_scenario(),
                    crate::hydraulic::Selection::All,
                )
                .ok()
                .map(|p| {
                    let seg = pump_segments(&p, study.hydraulic.pump_speed_rad_s);
                    let pts = seg
                        .iter()
                        .map(|g| (rad_s_to_rpm(g.speed_rad_s), g.torque_nm))
                        .collect();
                    (pts, seg)
                }),
            };
            let Some((pts, segments)) = cycle else {
                continue;
            };
            out.push(
                figures::operating_points(
                    &format!("envelope-{drive}"),
                    &EnvelopePoints {
                        motor: m.id.clone(),
                        drive: drive.to_string(),
                        continuous: m.continuous_envelope(),
                        peak: m.peak_envelope(),
                        points: pts,
                    },
                )
                .map_err(render)?,
            );
            if let Some((pts, limit)) = winding_cycle(m, &segments) {
                out.push(
                    figures::winding_temperature(&format!("winding-{drive}"), &m.id, &pts, limit)
                        .map_err(render)?,
                );
            }
        }
    }
    Ok(out)
}

fn check_rows(o: &Outcome) -> Vec<CheckRow> {
    let fmt = |c: &Check, v: f64| format!("{v:.3} {}", c.unit);
    o.checks
        .iter()
        .map(|c| CheckRow {
            check: c.name.to_string(),
            required: fmt(c, c.required),
            available: fmt(c, c.available),
            margin: format!("{:+.1} %", 100.0 * c.margin()),
            passed: c.passed(),
        })
        .collect()
}

/// The report page of a run.
pub fn report(study: &Study, r: &RunResult, s: &Summary, figures: Vec<Figure>) -> Report {
    let mut figures = figures;
    let pareto = match figures.first() {
        Some(f) if f.id == "pareto" => Some(figures.remove(0)),
        _ => None,
    };
    let inputs = serde_json::to_value(&s.inputs)
        .ok()
        .and_then(|v| v.as_object().cloned())
        .map(|o| {
            o.into_iter()
                .map(|(k, v)| (k, v.to_string().trim_matches('"').to_string()))
                .collect()
        })
        .unwrap_or_default();
    let headers = [
        "set",
        "mass [kg]",
        "energy [kWh/shift]",
        "motors [kg]",
        "battery [kg]",
        "traction",
        "ratio",
        "fan",
        "set-point [rpm]",
        "governing damper duty (open fraction / period)",
        "hydraulic",
    ]
    .map(String::from)
    .to_vec();
    let opt = |v: Option<f64>, p: usize| v.map_or("-".to_string(), |x| format!("{x:.p$}"));
    let rows = [
        ("min mass", &s.best_sets.min_mass),
        ("min energy", &s.best_sets.min_energy),
    ]
    .into_iter()
    .filter_map(|(n, b)| {
        b.as_ref().map(|b| {
            vec![
                n.to_string(),
                format!("{:.1}", b.mass_kg),
                format!("{:.2}", b.energy_kwh),
                format!("{:.1}", b.motor_mass_kg),
                format!("{:.1}", b.battery_mass_kg),
                b.traction_motor_id.clone(),
                opt(b.gear_ratio, 2),
                b.fan_motor_id.clone(),
                opt(b.set_point_rpm, 0),
                match (b.open_fraction, b.period_s) {
                    (Some(o), Some(p)) => format!("{o:.2} / {p:.0} s"),
                    _ => "-".into(),
                },
                b.hydraulic_motor_id.clone(),
            ]
        })
    })
    .collect();
    let mut checks = Vec::new();
    if let Some(o) = &r.traction_design {
        checks.push(DriveChecks {
            drive: "traction (reference motor at the nominal ratio)".into(),
            motor: o.motor_id.clone(),
            rows: check_rows(o),
        });
    }
    if let Some(members) = r.sets.min_mass().and_then(|p| set_members(r, &p.key)) {
        for o in members {
            checks.push(DriveChecks {
                drive: format!("{} (minimum-mass set)", o.spec.drive().as_str()),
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
        best_sets: Table { headers, rows },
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
    catalog: &Catalog,
    r: &RunResult,
    s: &Summary,
) -> Result<Vec<PathBuf>, OutputError> {
    let figs = figures(study, catalog, r)?;
    let mut written = Vec::new();
    for f in &figs {
        let p = dir.join("plots").join(format!("{}.svg", f.id));
        write_svg(&p, &f.svg).map_err(render)?;
        written.push(p);
    }
    let page = report::html(&report(study, r, s, figs));
    let p = dir.join("report.html");
    report::write_html(&p, &page)?;
    written.push(p);
    Ok(written)
}
