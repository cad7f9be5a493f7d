//! `summary.json`: the inputs used, the reference figures of each drive with its simulated
//! design's checks, thermal and energy figures, the sweep counts, the best drive sets, the
//! refinement, the lower bound, and (for the paper study) the paper's values beside ours.
//!
//! Everything in it is a function of the study and the catalog: no wall time (that goes to
//! `timing.json`), so two runs of one study give the same bytes on any thread count.

use serde::Serialize;

use crate::optim::pareto::Point;
use crate::optim::sets::SetKey;
use crate::paper::{self, Comparison};
use crate::reference::{FanReference, HydraulicReference, TractionReference};
use crate::run::RunResult;
use crate::study::{FanInertia, Study};
use crate::sweep::{Drive, DriveCounts, Outcome};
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

/// The simulated figures of one drive design.
#[derive(Debug, Clone, Serialize)]
pub struct DesignFigures {
    /// The design's motor.
    pub design_motor_id: String,
    /// The design's id in `designs.csv` (absent for the reference design outside the sweep).
    pub design_id: Option<usize>,
    /// RMS torque of the design's duty (omitted for the fan, whose `rms_torque_nm` is eq. 6).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rms_torque_nm: Option<f64>,
    /// RMS torque of the simulated mission (worst seed/scenario).
    pub sim_rms_torque_nm: f64,
    /// Peak winding temperature at the periodic steady state.
    pub thermal_peak_winding_c: f64,
    /// Limit minus that peak.
    pub thermal_margin_k: f64,
    /// Shaft energy per shift.
    pub energy_shaft_kwh: f64,
    /// DC-bus energy per shift.
    pub energy_dc_kwh: f64,
    /// Whether the design passes every check.
    pub design_feasible: bool,
    /// The check that binds first.
    pub design_binding_check: String,
}

impl DesignFigures {
    fn of(o: &Outcome, rms_torque_nm: Option<f64>) -> DesignFigures {
        DesignFigures {
            design_motor_id: o.motor_id.clone(),
            design_id: (o.id != usize::MAX).then_some(o.id),
            rms_torque_nm,
            sim_rms_torque_nm: o.metrics.rms_torque_nm,
            thermal_peak_winding_c: o.metrics.thermal_peak_winding_c,
            thermal_margin_k: o.metrics.thermal_margin_k,
            energy_shaft_kwh: o.metrics.energy_shaft_kwh,
            energy_dc_kwh: o.metrics.energy_dc_kwh,
            design_feasible: o.feasible(),
            design_binding_check: o.binding_check().to_string(),
        }
    }
}

/// `traction`: the paper's figures for the reference motor and its simulated design.
#[derive(Debug, Clone, Serialize)]
pub struct TractionSection {
    /// Section 2 figures.
    #[serde(flatten)]
    pub reference: TractionReference,
    /// The reference motor at the nominal ratio, simulated.
    #[serde(flatten)]
    pub design: Option<DesignFigures>,
}

/// `fan`: the paper's figures and the minimum-mass set's fan design.
#[derive(Debug, Clone, Serialize)]
pub struct FanSection {
    /// Section 3 figures.
    #[serde(flatten)]
    pub reference: FanReference,
    /// The fan of the minimum-mass set, simulated.
    #[serde(flatten)]
    pub design: Option<DesignFigures>,
}

/// `hydraulic`: the paper's figures and the minimum-mass set's pump design.
#[derive(Debug, Clone, Serialize)]
pub struct HydraulicSection {
    /// Section 4 figures.
    #[serde(flatten)]
    pub reference: HydraulicReference,
    /// The pump motor of the minimum-mass set.
    #[serde(flatten)]
    pub design: Option<DesignFigures>,
}

/// `battery`: what the minimum-mass set's zero-emission energy needs.
#[derive(Debug, Clone, Serialize)]
pub struct BatterySummary {
    /// DC energy of the zero-emission hours of a shift.
    pub zero_emission_energy_kwh: f64,
    /// Nominal battery capacity: that energy over the usable depth of discharge.
    pub battery_kwh: f64,
    /// Battery mass at the study's specific energy.
    pub battery_mass_kg: f64,
}

/// One drive set.
#[derive(Debug, Clone, Serialize)]
pub struct SetSummary {
    /// Set mass: motors plus the battery their zero-emission energy needs.
    pub mass_kg: f64,
    /// DC energy per shift.
    pub energy_kwh: f64,
    /// Motors alone.
    pub motor_mass_kg: f64,
    /// Battery alone.
    pub battery_mass_kg: f64,
    /// Traction design id and motor.
    pub traction_design_id: usize,
    /// Traction motor.
    pub traction_motor_id: String,
    /// Gear ratio.
    pub gear_ratio: Option<f64>,
    /// Fan design id.
    pub fan_design_id: usize,
    /// Fan motor.
    pub fan_motor_id: String,
    /// Fan set-point.
    pub set_point_rpm: Option<f64>,
    /// Damper open fraction.
    pub open_fraction: Option<f64>,
    /// Damper period.
    pub period_s: Option<f64>,
    /// Hydraulic design id.
    pub hydraulic_design_id: usize,
    /// Pump motor.
    pub hydraulic_motor_id: String,
}

/// The members of a set (from the per-drive fronts).
pub fn set_members<'a>(r: &'a RunResult, key: &SetKey) -> Option<[&'a Outcome; 3]> {
    Some([
        r.front_outcome(Drive::Traction, key.0)?,
        r.front_outcome(Drive::Fan, key.1)?,
        r.front_outcome(Drive::Hydraulic, key.2)?,
    ])
}

impl SetSummary {
    /// The summary of a set on the front.
    pub fn of(r: &RunResult, p: &Point<SetKey>) -> Option<SetSummary> {
        let [t, f, h] = set_members(r, &p.key)?;
        let (ratio, _, _, _) = crate::output::designs_csv::parameters(&t.spec);
        let (_, sp, open, period) = crate::output::designs_csv::parameters(&f.spec);
        Some(SetSummary {
            mass_kg: p.a,
            energy_kwh: p.b,
            motor_mass_kg: t.motor_mass_kg + f.motor_mass_kg + h.motor_mass_kg,
            battery_mass_kg: t.metrics.battery_mass_kg
                + f.metrics.battery_mass_kg
                + h.metrics.battery_mass_kg,
            traction_design_id: t.id,
            traction_motor_id: t.motor_id.clone(),
            gear_ratio: ratio,
            fan_design_id: f.id,
            fan_motor_id: f.motor_id.clone(),
            set_point_rpm: sp,
            open_fraction: open,
            period_s: period,
            hydraulic_design_id: h.id,
            hydraulic_motor_id: h.motor_id.clone(),
        })
    }
}

/// `best_sets`.
#[derive(Debug, Clone, Serialize)]
pub struct BestSets {
    /// The lightest feasible set.
    pub min_mass: Option<SetSummary>,
    /// The feasible set of least energy.
    pub min_energy: Option<SetSummary>,
    /// Number of Pareto-optimal sets.
    pub pareto_sets: usize,
}

/// `sweep`.
#[derive(Debug, Clone, Serialize)]
pub struct SweepSummary {
    /// Designs in the study's space.
    pub designs: usize,
    /// Traction counts.
    pub traction: DriveCounts,
    /// Fan counts.
    pub fan: DriveCounts,
    /// Hydraulic counts.
    pub hydraulic: DriveCounts,
    /// Damper duty scenarios (open fractions × periods) of every fan design.
    pub fan_duty_scenarios: usize,
    /// Fan designs (motor × set-point) with all their duty scenarios evaluated.
    pub fan_designs: usize,
    /// Of which feasible in every duty scenario (the drive sets' fan candidates).
    pub fan_designs_feasible_in_every_duty: usize,
    /// Road profiles (seeds) per traction design.
    pub road_profiles: u32,
    /// Fraction of the seeds a traction design must pass.
    pub required_seed_fraction: f64,
}

/// One refined traction motor.
#[derive(Debug, Clone, Serialize)]
pub struct RefinedSummary {
    /// Motor.
    pub motor_id: String,
    /// Closed-form feasible ratio interval.
    pub ratio_min: f64,
    /// Closed-form feasible ratio interval.
    pub ratio_max: f64,
    /// Best grid ratio.
    pub grid_ratio: Option<f64>,
    /// Its energy per shift.
    pub grid_energy_dc_kwh: f64,
    /// Refined ratio (the grid ratio when not improved).
    pub refined_ratio: Option<f64>,
    /// Its energy per shift.
    pub refined_energy_dc_kwh: f64,
    /// Whether the refinement improved on the grid.
    pub improved: bool,
}

/// `lower_bound`.
#[derive(Debug, Clone, Serialize)]
pub struct BoundSummary {
    /// The bound on the three motors' mass (scaling laws, convex program), kg.
    pub total_motor_mass_kg: Option<f64>,
    /// Traction part.
    pub traction_kg: Option<f64>,
    /// Fan part.
    pub fan_kg: Option<f64>,
    /// Hydraulic part.
    pub hydraulic_kg: Option<f64>,
    /// The motors of the catalog's minimum-mass set, kg.
    pub catalog_set_motor_mass_kg: Option<f64>,
    /// How far above the bound, kg.
    pub gap_kg: Option<f64>,
    /// How far above the bound, percent of the bound.
    pub gap_pct: Option<f64>,
    /// Why the bound could not be computed, if it could not.
    pub error: Option<String>,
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
    /// Traction figures.
    pub traction: Option<TractionSection>,
    /// Fan figures.
    pub fan: FanSection,
    /// Hydraulic figures.
    pub hydraulic: HydraulicSection,
    /// Battery of the minimum-mass set.
    pub battery: Option<BatterySummary>,
    /// Sweep counts.
    pub sweep: SweepSummary,
    /// The minimum-mass and minimum-energy sets.
    pub best_sets: BestSets,
    /// Gear-ratio refinement of every feasible traction motor.
    pub refined: Vec<RefinedSummary>,
    /// The convex lower bound.
    pub lower_bound: BoundSummary,
    /// The paper's values beside ours (paper study only).
    pub paper_comparison: Option<Vec<Comparison>>,
}

impl Summary {
    /// Builds the summary of a run.
    pub fn new(study: &Study, r: &RunResult) -> Summary {
        let min_mass = r.sets.min_mass().and_then(|p| set_members(r, &p.key));
        let b = &study.battery;
        let battery = min_mass.map(|m| {
            let ze: f64 = m.iter().map(|o| o.metrics.energy_zero_emission_kwh).sum();
            BatterySummary {
                zero_emission_energy_kwh: ze,
                battery_kwh: ze.max(0.0) / b.usable_depth_of_discharge,
                battery_mass_kg: m.iter().map(|o| o.metrics.battery_mass_kg).sum(),
            }
        });
        let bound = match &r.bound {
            Ok(lb) => {
                let catalog = min_mass.map(|m| m.iter().map(|o| o.motor_mass_kg).sum::<f64>());
                let gap = lb.total_mass_kg.zip(catalog);
                BoundSummary {
                    total_motor_mass_kg: lb.total_mass_kg,
                    traction_kg: lb.traction.mass_kg(),
                    fan_kg: lb.fan.mass_kg(),
                    hydraulic_kg: lb.hydraulic.mass_kg(),
                    catalog_set_motor_mass_kg: catalog,
                    gap_kg: gap.map(|(b, c)| c - b),
                    gap_pct: gap.map(|(b, c)| 100.0 * (c - b) / b),
                    error: None,
                }
            }
            Err(e) => BoundSummary {
                total_motor_mass_kg: None,
                traction_kg: None,
                fan_kg: None,
                hydraulic_kg: None,
                catalog_set_motor_mass_kg: None,
                gap_kg: None,
                gap_pct: None,
                error: Some(e.clone()),
            },
        };
        let ratio_of = |o: &Outcome| crate::output::designs_csv::parameters(&o.spec).0;
        let duties = r.fan_duty_scenarios;
        let (fan_designs, fan_designs_feasible_in_every_duty) =
            r.sweep.fan_designs_over_duties(duties);
        let mut summary = Summary {
            study: study.name.clone(),
            tool_version: env!("CARGO_PKG_VERSION"),
            inputs: Inputs::of(study),
            traction: r.traction.clone().map(|reference| TractionSection {
                reference,
                design: r
                    .traction_design
                    .as_ref()
                    .map(|o| DesignFigures::of(o, Some(o.metrics.rms_torque_nm))),
            }),
            fan: FanSection {
                reference: r.fan.clone(),
                design: min_mass.map(|m| DesignFigures::of(m[1], None)),
            },
            hydraulic: HydraulicSection {
                reference: r.hydraulic.clone(),
                design: min_mass.map(|m| DesignFigures::of(m[2], Some(m[2].metrics.rms_torque_nm))),
            },
            battery,
            sweep: SweepSummary {
                designs: r.designs,
                fan_duty_scenarios: duties,
                fan_designs,
                fan_designs_feasible_in_every_duty,
                traction: r.sweep.counts(Drive::Traction),
                fan: r.sweep.counts(Drive::Fan),
                hydraulic: r.sweep.counts(Drive::Hydraulic),
                road_profiles: study.sweep.road_profiles,
                required_seed_fraction: study.sweep.required_seed_fraction,
            },
            best_sets: BestSets {
                min_mass: r.sets.min_mass().and_then(|p| SetSummary::of(r, p)),
                min_energy: r.sets.min_energy().and_then(|p| SetSummary::of(r, p)),
                pareto_sets: r.sets.front.len(),
            },
            refined: r
                .refined
                .iter()
                .map(|x| RefinedSummary {
                    motor_id: x.motor_id.clone(),
                    ratio_min: x.interval.0,
                    ratio_max: x.interval.1,
                    grid_ratio: ratio_of(&x.grid),
                    grid_energy_dc_kwh: x.grid.metrics.energy_dc_kwh,
                    refined_ratio: ratio_of(&x.best),
                    refined_energy_dc_kwh: x.best.metrics.energy_dc_kwh,
                    improved: x.improved,
                })
                .collect(),
            lower_bound: bound,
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
