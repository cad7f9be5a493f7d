//! Fig. 9: the hydraulic consumers' power over their cycle.

use plotters::prelude::SeriesLabelPosition;

use super::PlotError;
use super::chart::{ChartSpec, Series, check_value, render};
use super::style::palette;
use crate::duty::Segment;

/// The data of Fig. 9: piecewise-constant power profiles over one period (W per segment).
#[derive(Debug, Clone, PartialEq)]
pub struct HydraulicPowers {
    /// The consumers drawn, each with its profile from t = 0.
    pub consumers: Vec<(String, Vec<Segment>)>,
    /// Their summed profile from t = 0 (drawn thick), if any.
    pub total: Option<(String, Vec<Segment>)>,
    /// Time window drawn, s (`None`: the whole profile).
    pub window_s: Option<(f64, f64)>,
    /// Subtitle (e.g. the RMS and peak values).
    pub subtitle: String,
}

/// Step-line points of a piecewise-constant profile, `(s, kW)`.
fn steps_kw(what: &str, segments: &[Segment]) -> Result<Vec<(f64, f64)>, PlotError> {
    if segments.is_empty() {
        return Err(PlotError::Empty {
            what: what.to_owned(),
        });
    }
    let mut t = 0.0;
    let mut out = Vec::with_capacity(2 * segments.len());
    for (i, s) in segments.iter().enumerate() {
        check_value(&format!("{what} segment {i} duration"), s.duration_s)?;
        check_value(&format!("{what} segment {i} power"), s.value)?;
        out.push((t, s.value / 1e3));
        t += s.duration_s;
        out.push((t, s.value / 1e3));
    }
    Ok(out)
}

/// Fig. 9 — peak powers of intermittent hydraulic drives: each consumer's power (kW) over the
/// cycle as a step line, and their sum.
pub fn hydraulic_powers_svg(data: &HydraulicPowers) -> Result<String, PlotError> {
    if data.consumers.is_empty() {
        return Err(PlotError::Empty {
            what: "hydraulic consumers".into(),
        });
    }
    let mut spec = ChartSpec::new(
        "Fig. 9 — Peak powers of intermittent hydraulic drives",
        "time in the cycle [s]",
        "hydraulic power [kW]",
    );
    spec.subtitle = Some(data.subtitle.clone());
    spec.legend = SeriesLabelPosition::UpperRight;
    let mut y_max: f64 = 0.0;
    for (i, (name, segs)) in data.consumers.iter().enumerate() {
        let pts = steps_kw(name, segs)?;
        y_max = pts.iter().map(|p| p.1).fold(y_max, f64::max);
        spec.series.push(Series::line(name, pts, palette(i)));
    }
    if let Some((name, segs)) = &data.total {
        let pts = steps_kw(name, segs)?;
        y_max = pts.iter().map(|p| p.1).fold(y_max, f64::max);
        spec.series
            .push(Series::line(name, pts, palette(7)).width(3));
    }
    if let Some((a, b)) = data.window_s {
        spec.x_range = Some((a, b));
    }
    spec.y_range = Some((0.0, if y_max > 0.0 { 1.45 * y_max } else { 1.0 }));
    render(&spec)
}
