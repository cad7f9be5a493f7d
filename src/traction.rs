//! Traction drive: road load (eq. 1), traction force (eq. 2), gradeability (eq. 3),
//! required torque against grade and speed (Figs. 1–2), top speed and the usable gear-ratio
//! range of a motor.
//!
//! Plain data in ([`Vehicle`], [`Gearbox`], [`Requirements`], an [`Envelope`]), numbers out.

#[allow(unused_imports)]
use crate::envelope::Envelope;

/// The vehicle as a material point (Table 1 of the paper), SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vehicle {
    /// Gross vehicle mass m, kg.
    pub mass_kg: f64,
    /// Rolling resistance coefficient c_rr, dimensionless.
    pub c_rr: f64,
    /// Aerodynamic drag coefficient c_d, dimensionless.
    pub c_d: f64,
    /// Frontal area A, m².
    pub frontal_area_m2: f64,
    /// Air density ρ_air, kg/m³.
    pub air_density_kg_m3: f64,
    /// Wheel (rolling) radius r_wheel, m.
    pub wheel_radius_m: f64,
    /// Moment of inertia of all wheels, hubs and axles together, about their axes, kg·m².
    pub wheels_inertia_kgm2: f64,
    /// Gravitational acceleration g, m/s².
    pub gravity_m_s2: f64,
}

/// Fixed-ratio gearbox between motor and wheels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gearbox {
    /// Ratio i_gbx = motor speed / wheel speed, dimensionless (> 0).
    pub ratio: f64,
    /// Efficiency η_gbx in (0, 1], applied in the motoring direction.
    pub efficiency: f64,
}

/// The traction requirements of the study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Requirements {
    /// Grade to climb continuously, rad (road angle α).
    pub cont_grade_rad: f64,
    /// Grade to climb intermittently (peak rating), rad.
    pub peak_grade_rad: f64,
    /// Speed at which the grades must be climbed (cleaning speed), m/s.
    pub cleaning_speed_m_s: f64,
    /// Top speed on the flat, m/s.
    pub top_speed_m_s: f64,
}
