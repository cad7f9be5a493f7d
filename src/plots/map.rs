//! An efficiency map against the loss model fitted to it (`catalog check --plot DIR`).

use super::PlotError;
use super::chart::{ChartSpec, Series, check_points, render};
use super::style::palette;
use crate::catalog::map::EfficiencyMap;
use crate::losses::LossModel;
use crate::units::rad_s_to_rpm;

/// Most speeds drawn (evenly chosen among the map's), so that the figure stays readable.
const MAX_SPEEDS: usize = 8;

/// Efficiency over torque at up to `MAX_SPEEDS` of the map's speeds: the map's points and
/// the fitted model's curve at each speed, at winding temperature `winding_temp_c`.
pub fn map_fit_svg(
    title: &str,
    map: &EfficiencyMap,
    model: &LossModel,
    winding_temp_c: f64,
) -> Result<String, PlotError> {
    let mut speeds: Vec<f64> = map.points.iter().map(|p| p.speed_rad_s).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    if speeds.is_empty() {
        return Err(PlotError::Empty {
            what: "efficiency map".into(),
        });
    }
    let step = speeds.len().div_ceil(MAX_SPEEDS);
    let mut spec = ChartSpec::new(title, "torque [N·m]", "efficiency [%]");
    spec.subtitle = Some(format!(
        "points: the map ({} points); lines: the fitted loss model at {winding_temp_c} °C",
        map.points.len()
    ));
    for (k, &w) in speeds.iter().step_by(step).enumerate() {
        let at: Vec<(f64, f64)> = map
            .points
            .iter()
            .filter(|p| p.speed_rad_s.total_cmp(&w).is_eq())
            .map(|p| (p.torque_nm, 100.0 * p.efficiency))
            .collect();
        let t_max = at.iter().map(|p| p.0).fold(0.0, f64::max);
        let curve: Vec<(f64, f64)> = (1..=60)
            .map(|i| {
                let t = t_max * i as f64 / 60.0;
                (t, 100.0 * model.efficiency(t, w, winding_temp_c))
            })
            .collect();
        check_points("map points", &at)?;
        check_points("model curve", &curve)?;
        let name = format!("{:.0} min⁻¹", rad_s_to_rpm(w));
        spec.series.push(Series::points(&name, at, palette(k), 3));
        spec.series
            .push(Series::line(&format!("{name} model"), curve, palette(k)));
    }
    spec.y_range = Some((0.0, 100.0));
    render(&spec)
}
