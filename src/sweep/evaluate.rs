//! Evaluation of one drive design: the full closed-loop simulation, every check with its
//! margin, the thermal check at the periodic steady state, and the energy per shift.
//!
//! - **Traction** (motor × gear ratio): the static checks of section 2 (continuous and peak
//!   gradeability by eq. 3, top speed), then one closed-loop mission per road profile (seed):
//!   RMS torque against the continuous torque, speed tracking, and the thermal check of the
//!   mission repeated all shift long. A design passes a seed when every simulated check passes;
//!   it is feasible when the static checks pass and it passes at least the study's
//!   `required_seed_fraction` of the seeds. Reported checks are the worst over the seeds;
//!   energy is the mean over the seeds.
//! - **Fan** (motor × set-point × open fraction × period): start-up from standstill plus the
//!   study's damper periods in closed loop (the cycle the paper's eq. 6 describes, run-up
//!   included); RMS torque against the continuous torque at the set-point, speed tracking
//!   after the start-up, the allowed speed of eq. (10)/(11), run-up torque, maximum and
//!   required speed, thermal check of the cycle.
//! - **Hydraulic** (motor): every scenario at the pump speed: eq. (12) RMS power and the peak
//!   of the summed profile against the envelope powers, the pump speed, and the thermal check
//!   of each scenario's cycle (exact piecewise-constant torque P/ω). Energy from the first
//!   (reference) scenario.
//!
//! *Energy.* Losses from the motor's calibrated loss model along the simulated mission
//! (`losses::mission_energy`), with the winding at the cycle's peak temperature (a
//! conservative choice: copper loss grows with temperature), scaled from the mission or cycle
//! to the shift. The zero-emission part is `zero_emission_hours / hours` of it; the battery
//! mass that stores it is charged to the drive (so set masses add up).
//!
//! A numerical failure of a simulation is a verdict (`binding_check = numerical` with the
//! message), never a crash.

use rayon::prelude::*;

use crate::catalog::{Catalog, Motor};
use crate::check::{self, Check};
use crate::duty::Segment;
use crate::envelope::Envelope;
use crate::fan::{self, FanDuty};
use crate::hydraulic::{self, HydraulicSizing, Selection};
use crate::losses::{OperatingPoint, mission_energy};
use crate::reference::{SizingError, ctx, fan_inertia_kgm2};
use crate::sim::{
    DormandPrince45, FanRunOptions, RoadProfile, Tolerance, TractionRunOptions, run_fan_with,
    run_traction,
};
use crate::simulate::{self, SimulateError};
use crate::study::Study;
use crate::thermal::{LoadSegment, ThermalCheck, ThermalModel, ThermalSettings};
use crate::traction::{self, Gearbox};
use crate::units::{j_to_kwh, m_s_to_kmh, rad_s_to_rpm, rad_to_grade_pct, w_to_kw};

use super::mission::{bin, samples};
use super::space::{DesignSpace, DesignSpec, Drive};

/// Largest speed error a closed loop may show after its start, % of the reference.
pub const SPEED_BAND_PCT: f64 = 5.0;
/// Thermal segment length for a traction mission, s (the windings' time constants are
/// hundreds of seconds).
pub const TRACTION_THERMAL_WINDOW_S: f64 = 10.0;
/// Thermal segment length for a fan cycle, s.
pub const FAN_THERMAL_WINDOW_S: f64 = 5.0;

/// Every figure of a design, in output units.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Metrics {
    /// RMS torque of the simulated mission or cycle (worst seed/scenario), N·m.
    pub rms_torque_nm: f64,
    /// Peak torque (worst seed/scenario), N·m.
    pub peak_torque_nm: f64,
    /// Peak winding temperature at the periodic steady state (worst), °C.
    pub thermal_peak_winding_c: f64,
    /// Winding limit minus that peak (worst), K.
    pub thermal_margin_k: f64,
    /// Shaft energy per shift, kWh.
    pub energy_shaft_kwh: f64,
    /// DC-bus energy per shift (drawn minus returned), kWh.
    pub energy_dc_kwh: f64,
    /// DC-bus energy of the zero-emission part of the shift, kWh.
    pub energy_zero_emission_kwh: f64,
    /// Battery mass that stores the zero-emission energy, kg.
    pub battery_mass_kg: f64,
    /// Motor mass plus that battery mass: this drive's share of the set's mass, kg.
    pub set_mass_kg: f64,
}

/// The result of evaluating one design.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Design id (row of `designs.csv`).
    pub id: usize,
    /// The design.
    pub spec: DesignSpec,
    /// Catalog id of the motor.
    pub motor_id: String,
    /// Motor mass, kg.
    pub motor_mass_kg: f64,
    /// Every check (the worst over seeds or scenarios).
    pub checks: Vec<Check>,
    /// Figures.
    pub metrics: Metrics,
    /// Road profiles passed and run (traction only).
    pub seeds: Option<(u32, u32)>,
    /// A numerical failure: the design is infeasible for this reason.
    pub numerical: Option<String>,
    /// The fraction of seeds a traction design must pass.
    pub required_seed_fraction: f64,
}

impl Outcome {
    /// Whether the design passes every check (traction: on enough seeds).
    pub fn feasible(&self) -> bool {
        if self.numerical.is_some() {
            return false;
        }
        match self.seeds {
            Some((passed, total)) => {
                let static_ok = self
                    .checks
                    .iter()
                    .filter(|c| STATIC_TRACTION_CHECKS.contains(&c.name))
                    .all(Check::passed);
                static_ok
                    && total > 0
                    && f64::from(passed) >= self.required_seed_fraction * f64::from(total) - 1e-9
            }
            None => self.checks.iter().all(Check::passed),
        }
    }

    /// The check that binds first (`"numerical"` on a numerical failure).
    pub fn binding_check(&self) -> &'static str {
        if self.numerical.is_some() {
            return "numerical";
        }
        check::binding(&self.checks).map_or("", |c| c.name)
    }
}

const STATIC_TRACTION_CHECKS: [&str; 3] = ["grade_cont", "grade_peak", "top_speed"];

/// What one road profile gives a traction design.
struct SeedResult {
    checks: [Check; 3],
    thermal: ThermalCheck,
    rms_nm: f64,
    peak_nm: f64,
    shaft_j: f64,
    dc_j: f64,
    span_s: f64,
}

/// Everything shared by the evaluations of one study: computed once.
pub struct Context<'a> {
    /// The study.
    pub study: &'a Study,
    /// The catalog.
    pub catalog: &'a Catalog,
    /// The numbered designs.
    pub space: DesignSpace,
    thermal: Vec<Option<Result<ThermalModel, String>>>,
    profiles: Vec<RoadProfile>,
    hydraulic: Vec<(HydraulicSizing, Vec<Segment>)>,
}

impl<'a> Context<'a> {
    /// Builds the design space, the road profiles, the hydraulic profiles and every candidate
    /// motor's thermal model, after checking the study's motor names against the catalog (so
    /// a bad study fails before any design is evaluated or any file written).
    pub fn new(study: &'a Study, catalog: &'a Catalog) -> Result<Context<'a>, SizingError> {
        let space = DesignSpace::new(study, catalog)?;
        if let Some(id) = &study.traction.reference_motor {
            crate::reference::motor_for(
                catalog,
                "traction.reference_motor",
                id,
                crate::catalog::Role::Traction,
            )?;
        }
        let mut thermal: Vec<Option<Result<ThermalModel, String>>> =
            vec![None; catalog.motors().len()];
        for id in 0..space.len() {
            let m = space.get(id).map(|s| s.motor());
            if let Some(m) = m
                && thermal[m].is_none()
            {
                thermal[m] = Some(
                    ThermalModel::from_motor(&catalog.motors()[m], &ThermalSettings::default())
                        .map_err(|e| e.to_string()),
                );
            }
        }
        let profiles = if space.count(Drive::Traction) > 0 {
            (0..study.sweep.road_profiles)
                .map(|k| {
                    simulate::road_profile(study, simulate::profile_seed(study, k)).map_err(|e| {
                        SizingError::Simulation {
                            context: "road profile".into(),
                            message: e.to_string(),
                        }
                    })
                })
                .collect::<Result<_, _>>()?
        } else {
            Vec::new()
        };
        let hydraulic = study
            .hydraulic
            .scenarios
            .iter()
            .map(|s| {
                Ok((
                    ctx(hydraulic::size(s), "hydraulic RMS power, eq. (12)")?,
                    ctx(
                        hydraulic::summed_profile(s, Selection::All),
                        "hydraulic summed profile",
                    )?,
                ))
            })
            .collect::<Result<_, SizingError>>()?;
        Ok(Context {
            study,
            catalog,
            space,
            thermal,
            profiles,
            hydraulic,
        })
    }

    /// Evaluates design `id` of the space.
    pub fn evaluate(&self, id: usize) -> Outcome {
        let spec = self.space.get(id).expect("design id within the space");
        self.evaluate_spec(id, spec)
    }

    /// Evaluates `spec` (a design of the space, or any other one, e.g. a refined gear ratio),
    /// reporting it under `id`. The motor must be a candidate of the study's space (its
    /// thermal model is built with the context).
    pub fn evaluate_spec(&self, id: usize, spec: DesignSpec) -> Outcome {
        let m = &self.catalog.motors()[spec.motor()];
        let mut out = Outcome {
            id,
            spec,
            motor_id: m.id.clone(),
            motor_mass_kg: m.mass_kg,
            checks: Vec::new(),
            metrics: Metrics::default(),
            seeds: None,
            numerical: None,
            required_seed_fraction: self.study.sweep.required_seed_fraction,
        };
        let thermal = match &self.thermal[spec.motor()] {
            Some(Ok(t)) => t,
            Some(Err(e)) => {
                out.numerical = Some(format!("thermal model of {}: {e}", m.id));
                return out;
            }
            None => match ThermalModel::from_motor(m, &ThermalSettings::default()) {
                Ok(t) => return self.evaluate_with(spec, m, &t, out),
                Err(e) => {
                    out.numerical = Some(format!("thermal model of {}: {e}", m.id));
                    return out;
                }
            },
        };
        self.evaluate_with(spec, m, thermal, out)
    }

    fn evaluate_with(
        &self,
        spec: DesignSpec,
        m: &Motor,
        thermal: &ThermalModel,
        mut out: Outcome,
    ) -> Outcome {
        let r = match spec {
            DesignSpec::Traction { ratio, .. } => self.traction(m, thermal, ratio, &mut out),
            DesignSpec::Fan {
                set_point_rad_s,
                open_fraction,
                period_s,
                ..
            } => self.fan(
                m,
                thermal,
                set_point_rad_s,
                open_fraction,
                period_s,
                &mut out,
            ),
            DesignSpec::Hydraulic { .. } => self.hydraulic(m, thermal, &mut out),
        };
        if let Err(message) = r {
            out.numerical = Some(message);
        }
        let non_finite = out.checks.iter().any(|c| c.margin().is_nan());
        if out.numerical.is_none() && non_finite {
            out.numerical = Some("a check evaluated to NaN".into());
        }
        out
    }

    /// Fills the energy metrics from one cycle's energy.
    fn energy(&self, out: &mut Outcome, shaft_j: f64, dc_j: f64, cycle_s: f64) {
        let shift = &self.study.shift;
        let scale = shift.hours * 3600.0 / cycle_s;
        let dc_kwh = j_to_kwh(dc_j) * scale;
        let ze_kwh = dc_kwh * shift.zero_emission_hours / shift.hours;
        let b = &self.study.battery;
        let battery_kg = (ze_kwh.max(0.0) * 1000.0)
            / (b.specific_energy_wh_per_kg * b.usable_depth_of_discharge);
        out.metrics.energy_shaft_kwh = j_to_kwh(shaft_j) * scale;
        out.metrics.energy_dc_kwh = dc_kwh;
        out.metrics.energy_zero_emission_kwh = ze_kwh;
        out.metrics.battery_mass_kg = battery_kg;
        out.metrics.set_mass_kg = out.motor_mass_kg + battery_kg;
    }

    fn thermal_check(
        thermal: &ThermalModel,
        segments: &[LoadSegment],
    ) -> Result<(Check, ThermalCheck), String> {
        let t = thermal
            .check_cycle(segments)
            .map_err(|e| format!("thermal: {e}"))?;
        let sink = thermal.params.sink_temp_c;
        Ok((
            Check::at_least("thermal", t.peak_winding_c - sink, t.limit_c - sink, "k"),
            t,
        ))
    }

    fn energy_j(
        thermal: &ThermalModel,
        points: &[OperatingPoint],
        winding_c: f64,
    ) -> Result<(f64, f64), String> {
        let e = mission_energy(&thermal.losses, points, winding_c)
            .map_err(|e| format!("energy: {e}"))?;
        Ok((e.shaft_j, e.dc_net_j()))
    }

    fn traction(
        &self,
        m: &Motor,
        thermal: &ThermalModel,
        ratio: f64,
        out: &mut Outcome,
    ) -> Result<(), String> {
        let study = self.study;
        let g = Gearbox {
            ratio,
            efficiency: study.gearbox.efficiency,
        };
        let req = &study.requirements;
        let (cont, peak) = (m.continuous_envelope(), m.peak_envelope());
        let grade = |env: &Envelope| grade_available_pct(study, &g, env);
        // A motor that cannot overcome the flat road load has no top speed: 0 km/h.
        let top_m_s = match traction::top_speed_m_s(&study.vehicle, &g, &cont) {
            Ok(t) => t.speed_m_s,
            Err(crate::PhysicsError::Unreachable(_)) => 0.0,
            Err(e) => return Err(e.to_string()),
        };
        out.checks.push(Check::at_least(
            "grade_cont",
            rad_to_grade_pct(req.cont_grade_rad),
            grade(&cont)?,
            "pct",
        ));
        out.checks.push(Check::at_least(
            "grade_peak",
            rad_to_grade_pct(req.peak_grade_rad),
            grade(&peak)?,
            "pct",
        ));
        out.checks.push(Check::at_least(
            "top_speed",
            m_s_to_kmh(req.top_speed_m_s),
            m_s_to_kmh(top_m_s),
            "kmh",
        ));
        let params = simulate::traction_params(study, m, Some(ratio)).map_err(|e| e.to_string())?;
        let options = TractionRunOptions {
            keep_trace: true,
            ..TractionRunOptions::default()
        };
        let mut worst: Option<[Check; 3]> = None;
        let (mut passed, mut shaft_sum, mut dc_sum, mut span_sum) = (0u32, 0.0, 0.0, 0.0);
        let mut worst_thermal: Option<ThermalCheck> = None;
        // The road profiles are simulated in parallel (the refinement and the reference design
        // evaluate one design at a time); the per-seed results are combined in seed order, so
        // the outcome is the same for any thread count.
        let per_seed: Vec<Result<SeedResult, String>> = self
            .profiles
            .par_iter()
            .map(|profile| {
                let run = run_traction(&params, profile, &options)
                    .map_err(|e| SimulateError::from(e).to_string())?;
                let trace = run.trace.as_deref().unwrap_or(&[]);
                let samples = samples(trace);
                let (tcheck, t) =
                    Self::thermal_check(thermal, &bin(&samples, TRACTION_THERMAL_WINDOW_S))?;
                let ref_kmh = trace
                    .iter()
                    .map(|r| r.speed_ref_kmh.abs())
                    .fold(0.0, f64::max)
                    .max(1e-9);
                let checks = [
                    Check::at_least(
                        "sim_rms_torque",
                        run.summary.rms_torque_nm,
                        m.cont_torque_nm,
                        "nm",
                    ),
                    Check::at_least(
                        "speed_tracking",
                        100.0 * m_s_to_kmh(run.summary.max_speed_error) / ref_kmh,
                        SPEED_BAND_PCT,
                        "pct",
                    ),
                    tcheck,
                ];
                let (shaft_j, dc_j) =
                    Self::energy_j(thermal, &samples, t.peak_winding_c.min(t.limit_c))?;
                Ok(SeedResult {
                    checks,
                    thermal: t,
                    rms_nm: run.summary.rms_torque_nm,
                    peak_nm: run.summary.peak_torque_nm,
                    shaft_j,
                    dc_j,
                    span_s: run.span_s.1 - run.span_s.0,
                })
            })
            .collect();
        for r in per_seed {
            let r = r?;
            if r.checks.iter().all(Check::passed) {
                passed += 1;
            }
            worst = Some(match worst {
                None => r.checks,
                Some(w) => [
                    w[0].worse(r.checks[0]),
                    w[1].worse(r.checks[1]),
                    w[2].worse(r.checks[2]),
                ],
            });
            if worst_thermal.is_none_or(|w| r.thermal.margin_k < w.margin_k) {
                worst_thermal = Some(r.thermal);
            }
            out.metrics.rms_torque_nm = out.metrics.rms_torque_nm.max(r.rms_nm);
            out.metrics.peak_torque_nm = out.metrics.peak_torque_nm.max(r.peak_nm);
            shaft_sum += r.shaft_j;
            dc_sum += r.dc_j;
            span_sum += r.span_s;
        }
        if let Some(w) = worst {
            out.checks.extend(w);
        }
        if let Some(t) = worst_thermal {
            out.metrics.thermal_peak_winding_c = t.peak_winding_c;
            out.metrics.thermal_margin_k = t.margin_k;
        }
        let n = self.profiles.len() as u32;
        out.seeds = Some((passed, n));
        if n > 0 {
            self.energy(out, shaft_sum, dc_sum, span_sum);
        }
        Ok(())
    }

    fn fan(
        &self,
        m: &Motor,
        thermal: &ThermalModel,
        set_point_rad_s: f64,
        open_fraction: f64,
        period_s: f64,
        out: &mut Outcome,
    ) -> Result<(), String> {
        let study = self.study;
        let f = &study.fan;
        let duty = FanDuty {
            open_fraction,
            period_s,
            ..f.duty
        };
        let inertia = fan_inertia_kgm2(f, Some(m.rotor_inertia_kgm2)).map_err(|e| e.to_string())?;
        let allowed = crate::reference::fan_allowed_speed(
            f,
            &duty,
            m.cont_torque_nm,
            m.base_speed_rad_s,
            inertia,
        )
        .map_or(0.0, |a| a.speed_rad_s);
        let accel_nm =
            duty.accel_torque_factor * fan::load_torque_nm(f.load.k_open, set_point_rad_s);
        let params = simulate::fan_params_with_duty(
            study,
            Some(m),
            set_point_rad_s,
            open_fraction,
            period_s,
        )
        .map_err(|e| e.to_string())?;
        let options = FanRunOptions {
            keep_trace: true,
            cont_torque_nm: Some(m.cont_torque_nm),
            adaptive: Some(Tolerance::default()),
            ..FanRunOptions::default()
        };
        // A set-point the motor cannot reach at all is a verdict of the static checks below.
        let run = run_fan_with(&params, &options, &DormandPrince45);
        out.checks.push(Check::at_least(
            "fan_allowed_speed",
            rad_s_to_rpm(set_point_rad_s),
            rad_s_to_rpm(allowed),
            "rpm",
        ));
        out.checks.push(Check::at_least(
            "fan_accel_torque",
            accel_nm,
            m.peak_envelope().torque_at(set_point_rad_s),
            "nm",
        ));
        out.checks.push(Check::at_least(
            "fan_max_speed",
            rad_s_to_rpm(set_point_rad_s),
            rad_s_to_rpm(m.max_speed_rad_s),
            "rpm",
        ));
        out.checks.push(Check::at_least(
            "fan_required_speed",
            rad_s_to_rpm(f.required_speed_rad_s),
            rad_s_to_rpm(set_point_rad_s),
            "rpm",
        ));
        let run = run.map_err(|e| SimulateError::from(e).to_string())?;
        let trace = run.trace.as_deref().unwrap_or(&[]);
        let samples = samples(trace);
        let (tcheck, t) = Self::thermal_check(thermal, &bin(&samples, FAN_THERMAL_WINDOW_S))?;
        out.checks.push(Check::at_least(
            "sim_rms_torque",
            run.summary.rms_torque_nm,
            m.continuous_envelope().torque_at(set_point_rad_s),
            "nm",
        ));
        out.checks.push(Check::at_least(
            "speed_tracking",
            100.0 * run.summary.max_speed_error / set_point_rad_s,
            SPEED_BAND_PCT,
            "pct",
        ));
        out.checks.push(tcheck);
        out.metrics.rms_torque_nm = run.summary.rms_torque_nm;
        out.metrics.peak_torque_nm = run.summary.peak_torque_nm;
        out.metrics.thermal_peak_winding_c = t.peak_winding_c;
        out.metrics.thermal_margin_k = t.margin_k;
        let (shaft, dc) = Self::energy_j(thermal, &samples, t.peak_winding_c.min(t.limit_c))?;
        self.energy(out, shaft, dc, run.end_s);
        Ok(())
    }

    fn hydraulic(
        &self,
        m: &Motor,
        thermal: &ThermalModel,
        out: &mut Outcome,
    ) -> Result<(), String> {
        let w = self.study.hydraulic.pump_speed_rad_s;
        let (cont_w, peak_w) = (
            m.continuous_envelope().power_at(w),
            m.peak_envelope().power_at(w),
        );
        let mut checks: Option<[Check; 4]> = None;
        let mut worst_thermal: Option<ThermalCheck> = None;
        let mut governing: Option<(f64, f64, f64)> = None;
        for (k, (sizing, profile)) in self.hydraulic.iter().enumerate() {
            let (tcheck, t) = Self::thermal_check(thermal, &pump_segments(profile, w))?;
            let c = [
                Check::at_least(
                    "hyd_rms_power",
                    w_to_kw(sizing.p_rms_total_w),
                    w_to_kw(cont_w),
                    "kw",
                ),
                Check::at_least(
                    "hyd_peak_power",
                    w_to_kw(sizing.p_peak_total_w),
                    w_to_kw(peak_w),
                    "kw",
                ),
                Check::at_least(
                    "hyd_max_speed",
                    rad_s_to_rpm(w),
                    rad_s_to_rpm(m.max_speed_rad_s),
                    "rpm",
                ),
                tcheck,
            ];
            checks = Some(match checks {
                None => c,
                Some(o) => [
                    o[0].worse(c[0]),
                    o[1].worse(c[1]),
                    o[2].worse(c[2]),
                    o[3].worse(c[3]),
                ],
            });
            if worst_thermal.is_none_or(|o| t.margin_k < o.margin_k) {
                worst_thermal = Some(t);
            }
            let rms_nm = sizing.p_rms_total_w / w;
            out.metrics.rms_torque_nm = out.metrics.rms_torque_nm.max(rms_nm);
            out.metrics.peak_torque_nm = out.metrics.peak_torque_nm.max(sizing.p_peak_total_w / w);
            // Energy per shift of this scenario: exact for piecewise-constant power. The
            // scenarios are work the sweeper meets, so the governing one (the most DC energy
            // per shift, the first on a tie) sets the design's energy and battery.
            let tw = t.peak_winding_c.min(t.limit_c);
            let (mut shaft, mut dc) = (0.0, 0.0);
            for s in profile {
                let torque = s.value / w;
                shaft += s.value * s.duration_s;
                dc += thermal.losses.electrical_power_w(torque, w, tw) * s.duration_s;
            }
            let period = self.study.hydraulic.scenarios[k].period_s;
            if governing.is_none_or(|(_, g_dc, g_period)| dc / period > g_dc / g_period) {
                governing = Some((shaft, dc, period));
            }
        }
        if let Some((shaft, dc, period)) = governing {
            self.energy(out, shaft, dc, period);
        }
        if let Some(c) = checks {
            out.checks.extend(c);
        }
        if let Some(t) = worst_thermal {
            out.metrics.thermal_peak_winding_c = t.peak_winding_c;
            out.metrics.thermal_margin_k = t.margin_k;
        }
        Ok(())
    }
}

/// The pump motor's load cycle at constant speed `speed_rad_s`: torque P/ω on each segment of
/// the summed hydraulic power profile (exact, piecewise constant).
pub fn pump_segments(profile: &[Segment], speed_rad_s: f64) -> Vec<LoadSegment> {
    profile
        .iter()
        .map(|s| LoadSegment::new(s.duration_s, s.value / speed_rad_s, speed_rad_s))
        .collect()
}

/// Steady gradeability (eq. 3) at the cleaning speed with envelope `env` at gear `g`, percent.
/// `+∞` when the force exceeds what any grade asks (m·g·√(1 + c_rr²): then tyre adhesion,
/// which is not modelled, limits first); `−∞` when the motor cannot turn fast enough to drive
/// at the cleaning speed with this ratio.
pub fn grade_available_pct(study: &Study, g: &Gearbox, env: &Envelope) -> Result<f64, String> {
    let (v, speed_m_s) = (&study.vehicle, study.requirements.cleaning_speed_m_s);
    let motor_speed_rad_s = speed_m_s * g.ratio / v.wheel_radius_m;
    if motor_speed_rad_s > env.max_speed_rad_s {
        return Ok(f64::NEG_INFINITY);
    }
    let force_n = traction::traction_force_n(env.torque_at(motor_speed_rad_s), g, v.wheel_radius_m)
        .map_err(|e| e.to_string())?;
    let net_n = force_n - traction::aero_drag_n(v, speed_m_s).map_err(|e| e.to_string())?;
    if net_n > v.weight_n() * (1.0 + v.c_rr * v.c_rr).sqrt() {
        return Ok(f64::INFINITY);
    }
    traction::gradeability_closed_form_rad(v, force_n, speed_m_s)
        .map(rad_to_grade_pct)
        .map_err(|e| e.to_string())
}
