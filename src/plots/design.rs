//! Design plots: mission operating points on a motor's envelope, and the winding temperature
//! over the periodic steady-state cycle.

use plotters::prelude::SeriesLabelPosition;

use super::PlotError;
use super::chart::{ChartSpec, Kind, Series, check_points, check_value, render};
use super::style::{LIMIT, MAX_SCATTER_POINTS, palette};
use crate::envelope::Envelope;
use crate::units::rad_s_to_rpm;

/// Points of a motor envelope for drawing, `(min⁻¹, N·m)`, from 0 to the maximum speed.
fn envelope_curve(env: &Envelope) -> Vec<(f64, f64)> {
    const N: usize = 200;
    let w_max = env.max_speed_rad_s;
    let mut pts: Vec<(f64, f64)> = (0..=N)
        .map(|i| {
            let w = w_max * i as f64 / N as f64;
            (rad_s_to_rpm(w), env.torque_at(w))
        })
        .collect();
    // The corner exactly, and the drop to zero at the maximum speed.
    if env.corner_speed_rad_s < w_max {
        pts.push((rad_s_to_rpm(env.corner_speed_rad_s), env.torque_nm));
    }
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts.push((rad_s_to_rpm(w_max), 0.0));
    pts
}

/// Data of one motor's operating-point plot.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopePoints {
    /// Motor name (title).
    pub motor: String,
    /// Drive name (title), e.g. "traction".
    pub drive: String,
    /// Continuous envelope.
    pub continuous: Envelope,
    /// Peak envelope.
    pub peak: Envelope,
    /// Mission operating points `(speed min⁻¹, torque N·m)`; drawn as markers, or as a
    /// shaded density when there are more than [`MAX_SCATTER_POINTS`].
    pub points: Vec<(f64, f64)>,
}

/// Per motor: the continuous and peak torque–speed envelopes with the mission's operating
/// points.
pub fn envelope_points_svg(data: &EnvelopePoints) -> Result<String, PlotError> {
    for (name, e) in [("continuous", &data.continuous), ("peak", &data.peak)] {
        for (what, v) in [
            ("torque", e.torque_nm),
            ("corner speed", e.corner_speed_rad_s),
            ("max speed", e.max_speed_rad_s),
        ] {
            check_value(&format!("{name} envelope {what}"), v)?;
            if v <= 0.0 {
                return Err(PlotError::Invalid {
                    what: format!("{name} envelope {what}"),
                    reason: format!("{v} is not > 0"),
                });
            }
        }
    }
    check_points("operating points", &data.points)?;
    let mut spec = ChartSpec::new(
        &format!(
            "{} — {}: operating points on the envelope",
            data.drive, data.motor
        ),
        "motor speed [min⁻¹]",
        "motor torque [N·m]",
    );
    spec.subtitle = Some(format!("{} mission operating points", data.points.len()));
    spec.legend = SeriesLabelPosition::UpperRight;
    let kind = if data.points.len() > MAX_SCATTER_POINTS {
        Kind::Density
    } else {
        Kind::Points(2)
    };
    spec.series.push(Series {
        kind,
        ..Series::points("operating points", data.points.clone(), palette(0), 2)
    });
    spec.series.push(Series::line(
        "continuous envelope",
        envelope_curve(&data.continuous),
        palette(2),
    ));
    spec.series.push(Series::line(
        "peak envelope",
        envelope_curve(&data.peak),
        LIMIT,
    ));
    let t_min = data.points.iter().map(|p| p.1).fold(0.0_f64, f64::min);
    let t_max = data.peak.torque_nm.max(data.continuous.torque_nm);
    let t_max = data.points.iter().map(|p| p.1).fold(t_max, f64::max);
    spec.y_range = Some((if t_min < 0.0 { 1.1 * t_min } else { 0.0 }, 1.4 * t_max));
    render(&spec)
}

/// Winding temperature over the periodic steady-state cycle, `(s, °C)`, against the motor's
/// winding temperature limit.
pub fn winding_temperature_svg(
    motor: &str,
    points: &[(f64, f64)],
    limit_c: f64,
) -> Result<String, PlotError> {
    check_points("winding temperature", points)?;
    check_value("winding temperature limit", limit_c)?;
    let (t0, t1) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
    let peak = points.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let mut spec = ChartSpec::new(
        &format!("Winding temperature — {motor}"),
        "time in the cycle [s]",
        "winding temperature [°C]",
    );
    spec.subtitle = Some(format!(
        "Periodic steady state: peak {peak:.1} °C, limit {limit_c:.0} °C, margin {:.1} K",
        limit_c - peak
    ));
    spec.series.push(Series::line(
        "winding temperature",
        points.to_vec(),
        palette(1),
    ));
    let (a, b) = if t1 > t0 {
        (t0, t1)
    } else {
        (t0 - 0.5, t0 + 0.5)
    };
    spec.series.push(Series::dashed(
        &format!("limit {limit_c:.0} °C"),
        vec![(a, limit_c), (b, limit_c)],
        LIMIT,
    ));
    let lo = points.iter().map(|p| p.1).fold(limit_c, f64::min);
    let span = (limit_c.max(peak) - lo).max(1.0);
    // Headroom above the limit for the legend.
    spec.legend = SeriesLabelPosition::UpperRight;
    spec.y_range = Some((lo - 0.1 * span, limit_c.max(peak) + 0.4 * span));
    spec.x_range = Some((a, b));
    render(&spec)
}
