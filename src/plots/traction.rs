//! Traction figures: Fig. 1 (required torque against grade), Fig. 2 (required torque against
//! speed), Figs. 3–4 (mission responses).

use plotters::prelude::SeriesLabelPosition;

use super::chart::{ChartSpec, Note, Place, Series, check_value, render};
use super::style::{CONTEXT, LIMIT, palette};
use super::{Curve, Mark, PlotError, TorqueRatings};

/// The traction closed loop's trace over a mission (Figs. 3–4): equal-length columns, one row
/// per sample.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TractionTrace {
    /// Time, s (non-decreasing).
    pub time_s: Vec<f64>,
    /// Road grade, %.
    pub grade_pct: Vec<f64>,
    /// Speed reference, km/h.
    pub speed_ref_kmh: Vec<f64>,
    /// Vehicle speed, km/h.
    pub speed_kmh: Vec<f64>,
    /// Motor torque, N·m.
    pub torque_nm: Vec<f64>,
    /// What the mission is, for the subtitles (empty: "Mission").
    pub mission: String,
}

impl TractionTrace {
    /// The columns of a simulated trace, `mission` its name for the subtitles.
    pub fn from_rows(rows: &[crate::sim::TractionTraceRow], mission: String) -> TractionTrace {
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

    /// The mission's name for a subtitle.
    pub fn mission_name(&self) -> &str {
        if self.mission.is_empty() {
            "Mission"
        } else {
            &self.mission
        }
    }

    /// The grade axis: from the lower of 0 and the lowest grade to the higher of 0 and the
    /// highest, with 10 % of the span as headroom (`None` for a flat road).
    pub fn grade_range(&self) -> Option<(f64, f64)> {
        let finite = self.grade_pct.iter().copied().filter(|v| v.is_finite());
        let (lo, hi) = finite.fold((0.0_f64, 0.0_f64), |(a, b), g| (a.min(g), b.max(g)));
        let pad = 0.1 * (hi - lo);
        (hi > lo).then_some((lo - if lo < 0.0 { pad } else { 0.0 }, hi + pad))
    }

    /// Checks that the columns are non-empty and of equal length.
    pub fn validate(&self) -> Result<(), PlotError> {
        let n = self.time_s.len();
        if n == 0 {
            return Err(PlotError::Empty {
                what: "traction trace".into(),
            });
        }
        for (name, len) in [
            ("grade_pct", self.grade_pct.len()),
            ("speed_ref_kmh", self.speed_ref_kmh.len()),
            ("speed_kmh", self.speed_kmh.len()),
            ("torque_nm", self.torque_nm.len()),
        ] {
            if len != n {
                return Err(PlotError::Invalid {
                    what: format!("traction trace column {name}"),
                    reason: format!("{len} rows where time_s has {n}"),
                });
            }
        }
        Ok(())
    }

    fn column(&self, ys: &[f64]) -> Vec<(f64, f64)> {
        self.time_s
            .iter()
            .copied()
            .zip(ys.iter().copied())
            .collect()
    }
}

fn marks_to_notes(marks: &[Mark]) -> Vec<Note> {
    marks
        .iter()
        .map(|m| Note {
            x: m.x,
            y: m.y,
            text: m.label.clone(),
            color: LIMIT,
            place: Place::BelowRight,
            marker: true,
        })
        .collect()
}

fn rating_lines(
    spec: &mut ChartSpec,
    ratings: &TorqueRatings,
    x0: f64,
    x1: f64,
) -> Result<(), PlotError> {
    check_value("continuous torque", ratings.cont_torque_nm)?;
    check_value("peak torque", ratings.peak_torque_nm)?;
    spec.series.push(Series::dashed(
        &format!(
            "{} continuous {:.0} N·m",
            ratings.motor, ratings.cont_torque_nm
        ),
        vec![(x0, ratings.cont_torque_nm), (x1, ratings.cont_torque_nm)],
        palette(2),
    ));
    spec.series.push(Series::dashed(
        &format!("{} peak {:.0} N·m", ratings.motor, ratings.peak_torque_nm),
        vec![(x0, ratings.peak_torque_nm), (x1, ratings.peak_torque_nm)],
        LIMIT,
    ));
    Ok(())
}

fn x_span(points: &[(f64, f64)]) -> (f64, f64) {
    points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        })
}

/// Fig. 1 — sweeper gradeability: required motor torque against road grade at constant speed,
/// with the motor's continuous and peak torque and labelled marks (e.g. the grades the motor
/// climbs).
///
/// *Inputs.* `required`: `(grade %, torque N·m)`; `speed_kmh`: the constant speed (subtitle);
/// `motor`: rating lines, if any; `marks` in (%, N·m).
pub fn gradeability_svg(
    required: &[(f64, f64)],
    speed_kmh: f64,
    motor: Option<&TorqueRatings>,
    marks: &[Mark],
) -> Result<String, PlotError> {
    check_value("speed_kmh", speed_kmh)?;
    let mut spec = ChartSpec::new(
        "Fig. 1 — Sweeper gradeability",
        "road grade [%]",
        "motor torque [N·m]",
    );
    spec.subtitle = Some(format!(
        "Required motor torque at a constant {speed_kmh:.1} km/h (no acceleration)"
    ));
    spec.series.push(Series::line(
        "required torque",
        required.to_vec(),
        palette(0),
    ));
    if let Some(m) = motor {
        let (x0, x1) = x_span(required);
        rating_lines(&mut spec, m, x0, x1)?;
    }
    spec.notes = marks_to_notes(marks);
    render(&spec)
}

/// Fig. 2 — required motor torque against vehicle speed, one curve per road grade, at a
/// constant acceleration, with the motor's envelopes (referred to vehicle speed) if given.
///
/// *Inputs.* `curves`: `(speed km/h, torque N·m)` named by grade; `accel_m_s2` for the
/// subtitle; `envelopes`: dashed limit curves in the same units.
pub fn required_torque_svg(
    curves: &[Curve],
    accel_m_s2: f64,
    envelopes: &[Curve],
) -> Result<String, PlotError> {
    check_value("accel_m_s2", accel_m_s2)?;
    if curves.is_empty() {
        return Err(PlotError::Empty {
            what: "required torque curves".into(),
        });
    }
    let mut spec = ChartSpec::new(
        "Fig. 2 — Required motor torque",
        "vehicle speed [km/h]",
        "motor torque [N·m]",
    );
    spec.subtitle = Some(format!(
        "Torque against speed at a constant acceleration of {accel_m_s2:.1} m/s², one curve per road grade"
    ));
    spec.legend = SeriesLabelPosition::LowerRight;
    // The grade curves are labelled at their left end (a legend would hide them).
    for (i, c) in curves.iter().enumerate() {
        spec.series.push(Series {
            name: None,
            ..Series::line(&c.name, c.points.clone(), palette(i))
        });
        if let Some(&(x, y)) = c.points.first() {
            spec.notes.push(Note {
                x,
                y,
                text: c.name.clone(),
                color: palette(i),
                place: Place::AboveRight,
                marker: false,
            });
        }
    }
    let mut y_max = curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.1))
        .fold(0.0_f64, f64::max);
    for (i, e) in envelopes.iter().enumerate() {
        let color = if i == 0 { palette(7) } else { LIMIT };
        spec.series
            .push(Series::dashed(&e.name, e.points.clone(), color).width(2));
        y_max = e.points.iter().map(|p| p.1).fold(y_max, f64::max);
    }
    if y_max.is_finite() && y_max > 0.0 {
        spec.y_range = Some((0.0, 1.08 * y_max));
    }
    spec.x_range = curves
        .iter()
        .flat_map(|c| c.points.iter())
        .fold(None, |acc: Option<(f64, f64)>, p| {
            Some(acc.map_or((p.0, p.0), |(a, b)| (a.min(p.0), b.max(p.0))))
        })
        .filter(|(a, b)| b > a);
    render(&spec)
}

/// Fig. 3 — sweeper speed response over a mission: speed reference and speed (left axis,
/// km/h) with the road grade (right axis, %).
pub fn traction_speed_svg(trace: &TractionTrace) -> Result<String, PlotError> {
    trace.validate()?;
    let mut spec = ChartSpec::new(
        "Fig. 3 — Sweeper speed response",
        "time [s]",
        "vehicle speed [km/h]",
    );
    spec.subtitle = Some(format!(
        "{}: speed reference, speed and grade",
        trace.mission_name()
    ));
    spec.y2_label = Some("road grade [%]".into());
    spec.legend = SeriesLabelPosition::LowerRight;
    spec.series.push(
        Series::line("road grade", trace.column(&trace.grade_pct), CONTEXT)
            .width(1)
            .on_secondary(),
    );
    spec.series.push(Series::line(
        "speed",
        trace.column(&trace.speed_kmh),
        palette(0),
    ));
    spec.series.push(Series::dashed(
        "speed reference",
        trace.column(&trace.speed_ref_kmh),
        palette(7),
    ));
    let v_max = trace
        .speed_kmh
        .iter()
        .chain(&trace.speed_ref_kmh)
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0_f64, f64::max);
    if v_max > 0.0 {
        spec.y_range = Some((0.0, 1.5 * v_max));
    }
    spec.y2_range = trace.grade_range();
    render(&spec)
}

/// Fig. 4 — motor torque response over a mission: torque (left axis, N·m) with the road grade
/// (right axis, %) and the motor's continuous and peak torque if given.
pub fn traction_torque_svg(
    trace: &TractionTrace,
    motor: Option<&TorqueRatings>,
) -> Result<String, PlotError> {
    trace.validate()?;
    let mut spec = ChartSpec::new(
        "Fig. 4 — Motor torque response",
        "time [s]",
        "motor torque [N·m]",
    );
    spec.subtitle = Some(format!("{}: motor torque and grade", trace.mission_name()));
    spec.y2_label = Some("road grade [%]".into());
    spec.legend = SeriesLabelPosition::UpperRight;
    spec.series.push(
        Series::line("road grade", trace.column(&trace.grade_pct), CONTEXT)
            .width(1)
            .on_secondary(),
    );
    spec.series
        .push(Series::line("motor torque", trace.column(&trace.torque_nm), palette(0)).width(1));
    let t_end = trace
        .time_s
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let t_start = trace.time_s.iter().copied().fold(f64::INFINITY, f64::min);
    if let Some(m) = motor {
        rating_lines(&mut spec, m, t_start, t_end)?;
        spec.y_range = Some((
            trace
                .torque_nm
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .fold(0.0_f64, f64::min)
                * 1.1,
            1.45 * m.peak_torque_nm.max(m.cont_torque_nm),
        ));
    }
    spec.y2_range = trace.grade_range();
    render(&spec)
}

/// The shift's route as the study gives it: each phase's cycle once, one after the other.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RouteTrace {
    /// The speed reference, (s, km/h), linear between points.
    pub speed_ref_kmh: Vec<(f64, f64)>,
    /// The road grade, (s, %), as the cycle files hold it (a held grade is two points at one
    /// time).
    pub grade_pct: Vec<(f64, f64)>,
    /// Each phase's name.
    pub phases: Vec<String>,
}

/// The shift's route: the speed reference (left axis, km/h) and the grade (right axis, %,
/// its whole range, negative grades included) of each phase's cycle once.
pub fn route_svg(route: &RouteTrace) -> Result<String, PlotError> {
    if route.speed_ref_kmh.is_empty() {
        return Err(PlotError::Empty {
            what: "shift route".into(),
        });
    }
    let mut spec = ChartSpec::new(
        "The shift's route",
        "time [s] (each phase's cycle once)",
        "speed reference [km/h]",
    );
    spec.subtitle = Some(format!("Phases: {}", route.phases.join(" · ")));
    spec.y2_label = Some("road grade [%]".into());
    spec.legend = SeriesLabelPosition::UpperRight;
    spec.series.push(
        Series::line("road grade", route.grade_pct.clone(), CONTEXT)
            .width(1)
            .on_secondary(),
    );
    spec.series.push(Series::line(
        "speed reference",
        route.speed_ref_kmh.clone(),
        palette(0),
    ));
    let grades = TractionTrace {
        grade_pct: route.grade_pct.iter().map(|p| p.1).collect(),
        ..TractionTrace::default()
    };
    spec.y2_range = grades.grade_range();
    let v_max = (route.speed_ref_kmh.iter())
        .map(|p| p.1)
        .filter(|v| v.is_finite())
        .fold(0.0_f64, f64::max);
    if v_max > 0.0 {
        spec.y_range = Some((0.0, 1.3 * v_max));
    }
    render(&spec)
}
