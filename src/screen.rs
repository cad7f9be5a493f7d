//! Static screening: every catalog motor checked against each drive's requirements with the
//! closed forms of the paper (no time-domain simulation). Each check reports its margin; the
//! verdict is data, never an error.
//!
//! - Traction, per motor × gear ratio: continuous grade (eq. 3, continuous envelope), peak grade
//!   (peak envelope), top speed on the flat (continuous envelope, motor max speed).
//! - Fan, per motor × set-point × damper open fraction: RMS torque of the damper cycle (eq. 6)
//!   against the continuous torque at the set-point (field weakening above the base speed,
//!   eq. 10–11), the run-up torque against the peak envelope, the set-point against the motor's
//!   max speed, and against the speed the sweeper needs.
//! - Hydraulic, per motor: eq. (12) RMS power and the peak of the summed profile against the
//!   continuous and peak envelope power at the pump speed, and the pump speed against the max.

use serde::Serialize;

use crate::catalog::{Catalog, Motor, Role};
use crate::envelope::Envelope;
use crate::fan;
use crate::hydraulic;
use crate::reference::{SizingError, ctx, fan_inertia_kgm2, motor_for};
use crate::study::{MotorSelection, Study};
use crate::traction::{self, Gearbox};
use crate::units::{m_s_to_kmh, rad_s_to_rpm, rad_to_grade_pct, w_to_kw};

/// One requirement checked: `available` must be at least `required`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Check {
    /// Check name (a CSV column prefix).
    pub name: &'static str,
    /// What the requirement asks for, in `unit`.
    pub required: f64,
    /// What the design offers, in `unit`.
    pub available: f64,
    /// Unit of both values, as a column-name suffix (`pct`, `kmh`, `nm`, `rpm`, `kw`).
    pub unit: &'static str,
}

impl Check {
    /// Relative margin `available/required − 1`: ≥ 0 passes. A zero requirement passes with
    /// an infinite margin.
    pub fn margin(&self) -> f64 {
        if self.required > 0.0 {
            self.available / self.required - 1.0
        } else {
            f64::INFINITY
        }
    }

    /// Whether the requirement is met.
    pub fn passed(&self) -> bool {
        self.available >= self.required
    }
}

/// The drive a design is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Drive {
    /// Traction motor with its gear ratio.
    Traction,
    /// Centrifugal fan motor with its set-point and damper duty.
    Fan,
    /// Electrohydraulic pump motor.
    Hydraulic,
}

impl Drive {
    /// Name used in outputs.
    pub fn as_str(self) -> &'static str {
        match self {
            Drive::Traction => "traction",
            Drive::Fan => "fan",
            Drive::Hydraulic => "hydraulic",
        }
    }

    fn role(self) -> Role {
        match self {
            Drive::Traction => Role::Traction,
            Drive::Fan => Role::Fan,
            Drive::Hydraulic => Role::Hydraulic,
        }
    }
}

/// One screened design: a motor with its drive parameters and every check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Screened {
    /// Which drive.
    pub drive: Drive,
    /// Catalog motor id.
    pub motor_id: String,
    /// Motor mass, kg.
    pub mass_kg: f64,
    /// Traction gear ratio.
    pub gear_ratio: Option<f64>,
    /// Fan speed set-point, min⁻¹.
    pub set_point_rpm: Option<f64>,
    /// Fan damper open fraction.
    pub open_fraction: Option<f64>,
    /// Every check, in a fixed order per drive.
    pub checks: Vec<Check>,
}

impl Screened {
    /// Whether every check passes.
    pub fn feasible(&self) -> bool {
        self.checks.iter().all(Check::passed)
    }

    /// The check with the smallest margin: the one that binds first (the violated one when
    /// infeasible).
    pub fn binding(&self) -> Option<&Check> {
        self.checks
            .iter()
            .min_by(|a, b| a.margin().total_cmp(&b.margin()))
    }
}

/// The screening of every drive of a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Screening {
    /// Every design, traction first, then fan, then hydraulic, each in catalog order.
    pub designs: Vec<Screened>,
}

impl Screening {
    /// The lightest feasible design of `drive` (ties: first in design order).
    pub fn lightest_feasible(&self, drive: Drive) -> Option<&Screened> {
        self.designs
            .iter()
            .filter(|d| d.drive == drive && d.feasible())
            .fold(None, |best: Option<&Screened>, d| match best {
                Some(b) if b.mass_kg <= d.mass_kg => Some(b),
                _ => Some(d),
            })
    }

    /// Number of designs and feasible designs of `drive`.
    pub fn counts(&self, drive: Drive) -> (usize, usize) {
        let of: Vec<_> = self.designs.iter().filter(|d| d.drive == drive).collect();
        (of.len(), of.iter().filter(|d| d.feasible()).count())
    }
}

fn candidates<'a>(
    catalog: &'a Catalog,
    selection: &MotorSelection,
    key: &'static str,
    drive: Drive,
) -> Result<Vec<&'a Motor>, SizingError> {
    match selection {
        MotorSelection::ByRole => Ok(catalog.by_role(drive.role()).collect()),
        MotorSelection::All => Ok(catalog.motors().iter().collect()),
        MotorSelection::Ids(ids) => ids
            .iter()
            .map(|id| motor_for(catalog, key, id, drive.role()))
            .collect(),
    }
}

/// The gear ratios of the traction sweep: `lo, lo + step, …` up to `hi` (inclusive within a
/// rounding tolerance), computed as `lo + k·step` so no error accumulates.
pub fn ratio_grid(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    if hi <= lo || step <= 0.0 {
        return vec![lo];
    }
    let n = ((hi - lo) / step + 1e-9).floor() as usize;
    (0..=n).map(|k| lo + k as f64 * step).collect()
}

/// Steady gradeability (eq. 3) at the cleaning speed with envelope `env` at gear `g`, percent.
/// `+∞` when the force exceeds what any grade asks (m·g·√(1 + c_rr²): then tyre adhesion,
/// which is not modelled, limits first); `−∞` when the motor cannot turn fast enough to drive
/// at the cleaning speed with this ratio.
fn grade_available_pct(study: &Study, g: &Gearbox, env: &Envelope) -> Result<f64, SizingError> {
    let (v, speed_m_s) = (&study.vehicle, study.requirements.cleaning_speed_m_s);
    let motor_speed_rad_s = speed_m_s * g.ratio / v.wheel_radius_m;
    if motor_speed_rad_s > env.max_speed_rad_s {
        return Ok(f64::NEG_INFINITY);
    }
    let context = "traction gradeability, eq. (3)";
    let force_n = ctx(
        traction::traction_force_n(env.torque_at(motor_speed_rad_s), g, v.wheel_radius_m),
        context,
    )?;
    let net_n = force_n - ctx(traction::aero_drag_n(v, speed_m_s), context)?;
    if net_n > v.weight_n() * (1.0 + v.c_rr * v.c_rr).sqrt() {
        return Ok(f64::INFINITY);
    }
    ctx(
        traction::gradeability_closed_form_rad(v, force_n, speed_m_s),
        context,
    )
    .map(rad_to_grade_pct)
}

fn traction_design(study: &Study, m: &Motor, ratio: f64) -> Result<Screened, SizingError> {
    let (v, req) = (&study.vehicle, &study.requirements);
    let g = Gearbox {
        ratio,
        efficiency: study.gearbox.efficiency,
    };
    let (cont, peak) = (m.continuous_envelope(), m.peak_envelope());
    let grade = |env| grade_available_pct(study, &g, env);
    let top = ctx(traction::top_speed_m_s(v, &g, &cont), "traction top speed")?;
    Ok(Screened {
        drive: Drive::Traction,
        motor_id: m.id.clone(),
        mass_kg: m.mass_kg,
        gear_ratio: Some(ratio),
        set_point_rpm: None,
        open_fraction: None,
        checks: vec![
            Check {
                name: "grade_cont",
                required: rad_to_grade_pct(req.cont_grade_rad),
                available: grade(&cont)?,
                unit: "pct",
            },
            Check {
                name: "grade_peak",
                required: rad_to_grade_pct(req.peak_grade_rad),
                available: grade(&peak)?,
                unit: "pct",
            },
            Check {
                name: "top_speed",
                required: m_s_to_kmh(req.top_speed_m_s),
                available: m_s_to_kmh(top.speed_m_s),
                unit: "kmh",
            },
        ],
    })
}

fn fan_design(
    study: &Study,
    m: &Motor,
    set_point_rad_s: f64,
    open_fraction: f64,
) -> Result<Screened, SizingError> {
    let f = &study.fan;
    let duty = fan::FanDuty {
        open_fraction,
        ..f.duty
    };
    let inertia = ctx(
        fan_inertia_kgm2(f, Some(m.rotor_inertia_kgm2)),
        "fan inertia, eq. (9)",
    )?;
    let rms = ctx(
        fan::rms_torque_nm(&f.load, &duty, set_point_rad_s, inertia),
        "fan RMS torque, eq. (6)",
    )?;
    let accel_nm = duty.accel_torque_factor * fan::load_torque_nm(f.load.k_open, set_point_rad_s);
    // Continuous torque at the set-point: constant up to the base speed, then constant power
    // (the field-weakening law of eq. 11).
    let cont_at_sp = m.continuous_envelope().torque_at(set_point_rad_s);
    Ok(Screened {
        drive: Drive::Fan,
        motor_id: m.id.clone(),
        mass_kg: m.mass_kg,
        gear_ratio: None,
        set_point_rpm: Some(rad_s_to_rpm(set_point_rad_s)),
        open_fraction: Some(open_fraction),
        checks: vec![
            Check {
                name: "fan_rms_torque",
                required: rms,
                available: cont_at_sp,
                unit: "nm",
            },
            Check {
                name: "fan_accel_torque",
                required: accel_nm,
                available: m.peak_envelope().torque_at(set_point_rad_s),
                unit: "nm",
            },
            Check {
                name: "fan_max_speed",
                required: rad_s_to_rpm(set_point_rad_s),
                available: rad_s_to_rpm(m.max_speed_rad_s),
                unit: "rpm",
            },
            Check {
                name: "fan_required_speed",
                required: rad_s_to_rpm(f.required_speed_rad_s),
                available: rad_s_to_rpm(set_point_rad_s),
                unit: "rpm",
            },
        ],
    })
}

fn hydraulic_design(study: &Study, m: &Motor, h: &hydraulic::HydraulicSizing) -> Screened {
    let w = study.hydraulic.pump_speed_rad_s;
    Screened {
        drive: Drive::Hydraulic,
        motor_id: m.id.clone(),
        mass_kg: m.mass_kg,
        gear_ratio: None,
        set_point_rpm: None,
        open_fraction: None,
        checks: vec![
            Check {
                name: "hyd_rms_power",
                required: w_to_kw(h.p_rms_total_w),
                available: w_to_kw(m.continuous_envelope().power_at(w)),
                unit: "kw",
            },
            Check {
                name: "hyd_peak_power",
                required: w_to_kw(h.p_peak_total_w),
                available: w_to_kw(m.peak_envelope().power_at(w)),
                unit: "kw",
            },
            Check {
                name: "hyd_max_speed",
                required: rad_s_to_rpm(w),
                available: rad_s_to_rpm(m.max_speed_rad_s),
                unit: "rpm",
            },
        ],
    }
}

/// Screens every candidate motor of every drive of `study`.
pub fn screen(study: &Study, catalog: &Catalog) -> Result<Screening, SizingError> {
    let mut designs = Vec::new();
    let ratios = &study.sweep.gear_ratios;
    for m in candidates(
        catalog,
        &study.traction.motors,
        "traction.motors",
        Drive::Traction,
    )? {
        for &i in ratios {
            designs.push(traction_design(study, m, i)?);
        }
    }
    for m in candidates(catalog, &study.fan.motors, "fan.motors", Drive::Fan)? {
        for &sp in &study.sweep.fan_set_points_rad_s {
            for &open in &study.sweep.fan_open_fractions {
                designs.push(fan_design(study, m, sp, open)?);
            }
        }
    }
    let h = ctx(
        hydraulic::size(study.hydraulic.reference_scenario()),
        "hydraulic RMS power, eq. (12)",
    )?;
    for m in candidates(
        catalog,
        &study.hydraulic.motors,
        "hydraulic.motors",
        Drive::Hydraulic,
    )? {
        designs.push(hydraulic_design(study, m, &h));
    }
    Ok(Screening { designs })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ratio_grid_includes_both_ends_without_drift() {
        let g = ratio_grid(6.0, 16.0, 0.1);
        assert_eq!(g.len(), 101);
        assert!((g[100] - 16.0).abs() < 1e-12);
        assert!((g[37] - 9.7).abs() < 1e-12);
        assert_eq!(ratio_grid(10.0, 10.0, 0.5), vec![10.0]);
    }

    #[test]
    fn margin_and_binding() {
        let c = |name, required, available| Check {
            name,
            required,
            available,
            unit: "",
        };
        let s = Screened {
            drive: Drive::Hydraulic,
            motor_id: "m".into(),
            mass_kg: 1.0,
            gear_ratio: None,
            set_point_rpm: None,
            open_fraction: None,
            checks: vec![c("a", 10.0, 12.0), c("b", 10.0, 9.0), c("c", 10.0, 10.0)],
        };
        assert!(!s.feasible());
        assert_eq!(s.binding().unwrap().name, "b");
        assert!((s.checks[0].margin() - 0.2).abs() < 1e-12);
        assert!(s.checks[2].passed(), "meeting a requirement exactly passes");
    }
}
