//! `summary.json`: the inputs used, the reference figures of each drive, the screening counts
//! and best motors, and (for the paper study) the paper's values beside ours.

use serde::Serialize;

use crate::paper::{self, Comparison};
use crate::reference::{FanReference, HydraulicReference, TractionReference};
use crate::run::RunResult;
use crate::screen::{Drive, Screened};
use crate::study::{FanInertia, Study};
use crate::units::{m_s_to_kmh, rad_s_to_rpm, rad_to_grade_pct, w_to_kw};

/// Every input the run used, with its unit in the name.
#[derive(Debug, Clone, Serialize)]
pub struct Inputs {
    /// Catalog path as resolved.
    pub catalog: String,
    /// Vehicle mass.
    pub mass_kg: f64,
    /// Rolling-resistance coefficient.
    pub c_rr: f64,
    /// Drag coefficient.
    pub c_d: f64,
    /// Frontal area.
    pub frontal_area_m2: f64,
    /// Air density.
    pub air_density_kg_m3: f64,
    /// Wheel radius.
    pub wheel_radius_m: f64,
    /// Inertia of all wheels.
    pub wheels_inertia_kgm2: f64,
    /// Gravitational acceleration.
    pub gravity_m_s2: f64,
    /// Nominal gear ratio.
    pub gear_ratio: f64,
    /// Gear-ratio range of the sweep.
    pub gear_ratio_min: f64,
    /// Gear-ratio range of the sweep.
    pub gear_ratio_max: f64,
    /// Gearbox efficiency.
    pub gearbox_efficiency: f64,
    /// Continuous grade requirement.
    pub grade_cont_pct: f64,
    /// Peak grade requirement.
    pub grade_peak_pct: f64,
    /// Cleaning speed.
    pub cleaning_speed_kmh: f64,
    /// Top-speed requirement.
    pub top_speed_kmh: f64,
    /// Fan shaft power at the rated speed.
    pub fan_rated_power_kw: f64,
    /// Fan rated speed.
    pub fan_rated_speed_rpm: f64,
    /// Fan set-point.
    pub fan_set_point_rpm: f64,
    /// Damped power fraction.
    pub fan_damped_power_fraction: f64,
    /// Damper period.
    pub fan_period_s: f64,
    /// Damper open fraction.
    pub fan_open_fraction: f64,
    /// Run-up torque factor.
    pub fan_accel_torque_factor: f64,
    /// Fixed run-up fraction (absent: eq. 8).
    pub fan_accel_fraction: Option<f64>,
    /// Fan inertia given as a total (absent: from the geometry).
    pub fan_inertia_kgm2: Option<f64>,
    /// Abstract fan motor rating of eq. (10).
    pub fan_rating_cont_torque_nm: Option<f64>,
    /// Corner speed of eq. (11).
    pub fan_rating_corner_speed_rpm: Option<f64>,
    /// Pump speed.
    pub pump_speed_rpm: f64,
    /// Hydraulic cycle period.
    pub hydraulic_period_s: f64,
    /// Number of hydraulic consumers.
    pub hydraulic_consumers: usize,
}

impl Inputs {
    /// The inputs of `study`.
    pub fn of(study: &Study) -> Inputs {
        let (v, g, r, f) = (
            &study.vehicle,
            &study.gearbox,
            &study.requirements,
            &study.fan,
        );
        Inputs {
            catalog: study.catalog_path.display().to_string(),
            mass_kg: v.mass_kg,
            c_rr: v.c_rr,
            c_d: v.c_d,
            frontal_area_m2: v.frontal_area_m2,
            air_density_kg_m3: v.air_density_kg_m3,
            wheel_radius_m: v.wheel_radius_m,
            wheels_inertia_kgm2: v.wheels_inertia_kgm2,
            gravity_m_s2: v.gravity_m_s2,
            gear_ratio: g.ratio,
            gear_ratio_min: study.traction.ratio_range.0,
            gear_ratio_max: study.traction.ratio_range.1,
            gearbox_efficiency: g.efficiency,
            grade_cont_pct: rad_to_grade_pct(r.cont_grade_rad),
            grade_peak_pct: rad_to_grade_pct(r.peak_grade_rad),
            cleaning_speed_kmh: m_s_to_kmh(r.cleaning_speed_m_s),
            top_speed_kmh: m_s_to_kmh(r.top_speed_m_s),
            fan_rated_power_kw: w_to_kw(f.rated_power_w),
            fan_rated_speed_rpm: rad_s_to_rpm(f.rated_speed_rad_s),
            fan_set_point_rpm: rad_s_to_rpm(f.set_point_rad_s),
            fan_damped_power_fraction: f.load.k_damped / f.load.k_open,
            fan_period_s: f.duty.period_s,
            fan_open_fraction: f.duty.open_fraction,
            fan_accel_torque_factor: f.duty.accel_torque_factor,
            fan_accel_fraction: f.duty.accel_fraction,
            fan_inertia_kgm2: match f.inertia {
                FanInertia::Total(j) => Some(j),
                FanInertia::Geometry(_) => None,
            },
            fan_rating_cont_torque_nm: f.rating.map(|r| r.cont_torque_nm),
            fan_rating_corner_speed_rpm: f.rating.map(|r| rad_s_to_rpm(r.corner_speed_rad_s)),
            pump_speed_rpm: rad_s_to_rpm(study.hydraulic.pump_speed_rad_s),
            hydraulic_period_s: study.hydraulic.reference_scenario().period_s,
            hydraulic_consumers: study.hydraulic.reference_scenario().consumers.len(),
        }
    }
}

/// The lightest feasible motor of a drive in the screening.
#[derive(Debug, Clone, Serialize)]
pub struct Best {
    /// Catalog id.
    pub motor_id: String,
    /// Mass.
    pub mass_kg: f64,
    /// Gear ratio (traction).
    pub gear_ratio: Option<f64>,
    /// Set-point (fan).
    pub set_point_rpm: Option<f64>,
    /// Damper open fraction (fan).
    pub open_fraction: Option<f64>,
    /// The check with the least margin and that margin.
    pub binding_check: String,
    /// Its relative margin.
    pub binding_margin: f64,
}

impl Best {
    fn of(d: &Screened) -> Best {
        let b = d.binding();
        Best {
            motor_id: d.motor_id.clone(),
            mass_kg: d.mass_kg,
            gear_ratio: d.gear_ratio,
            set_point_rpm: d.set_point_rpm,
            open_fraction: d.open_fraction,
            binding_check: b.map_or(String::new(), |c| c.name.to_string()),
            binding_margin: b.map_or(f64::INFINITY, |c| c.margin()),
        }
    }
}

/// Screening counts of one drive.
#[derive(Debug, Clone, Serialize)]
pub struct DriveCounts {
    /// Designs checked.
    pub designs: usize,
    /// Designs passing every check.
    pub feasible: usize,
    /// The lightest feasible design.
    pub lightest_feasible: Option<Best>,
}

/// Screening counts of the three drives.
#[derive(Debug, Clone, Serialize)]
pub struct ScreeningSummary {
    /// Traction.
    pub traction: DriveCounts,
    /// Fan.
    pub fan: DriveCounts,
    /// Electrohydraulic.
    pub hydraulic: DriveCounts,
    /// What the checks are.
    pub method: &'static str,
}

/// The whole `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Study name.
    pub study: String,
    /// motorsizer version.
    pub tool_version: &'static str,
    /// Inputs used.
    pub inputs: Inputs,
    /// Traction reference figures.
    pub traction: Option<TractionReference>,
    /// Fan reference figures.
    pub fan: FanReference,
    /// Hydraulic reference figures.
    pub hydraulic: HydraulicReference,
    /// Screening of the catalog.
    pub screening: ScreeningSummary,
    /// The paper's values beside ours (paper study only).
    pub paper_comparison: Option<Vec<Comparison>>,
}

impl Summary {
    /// Builds the summary of a run.
    pub fn new(study: &Study, result: &RunResult) -> Summary {
        let counts = |drive| {
            let (designs, feasible) = result.screening.counts(drive);
            DriveCounts {
                designs,
                feasible,
                lightest_feasible: result.screening.lightest_feasible(drive).map(Best::of),
            }
        };
        let mut summary = Summary {
            study: study.name.clone(),
            tool_version: env!("CARGO_PKG_VERSION"),
            inputs: Inputs::of(study),
            traction: result.traction.clone(),
            fan: result.fan.clone(),
            hydraulic: result.hydraulic.clone(),
            screening: ScreeningSummary {
                traction: counts(Drive::Traction),
                fan: counts(Drive::Fan),
                hydraulic: counts(Drive::Hydraulic),
                method: "static: closed forms of the paper (eq. 3, 6, 10-12) at each design point",
            },
            paper_comparison: None,
        };
        if study.compare_with_paper {
            summary.paper_comparison = Some(paper::compare(|key| summary.value(key)));
        }
        summary
    }

    /// The number at a dotted key (`fan.rms_torque_nm`), if present.
    pub fn value(&self, dotted_key: &str) -> Option<f64> {
        let json = serde_json::to_value(self).ok()?;
        let pointer = format!("/{}", dotted_key.replace('.', "/"));
        json.pointer(&pointer)?.as_f64()
    }
}
