//! Input checks shared by the traction functions. Each returns [`PhysicsError::Invalid`]
//! naming the quantity with its unit.

use std::f64::consts::FRAC_PI_2;

use super::{Gearbox, Requirements, Vehicle};
use crate::PhysicsError;
use crate::envelope::Envelope;

pub(crate) fn finite(quantity: &str, x: f64) -> Result<f64, PhysicsError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(PhysicsError::invalid(quantity, x, "a finite number"))
    }
}

pub(crate) fn positive(quantity: &str, x: f64) -> Result<f64, PhysicsError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(PhysicsError::invalid(quantity, x, "a finite number > 0"))
    }
}

pub(crate) fn non_negative(quantity: &str, x: f64) -> Result<f64, PhysicsError> {
    if x.is_finite() && x >= 0.0 {
        Ok(x)
    } else {
        Err(PhysicsError::invalid(quantity, x, "a finite number >= 0"))
    }
}

/// A road angle strictly between −π/2 and π/2.
pub(crate) fn road_angle(quantity: &str, x: f64) -> Result<f64, PhysicsError> {
    if x.is_finite() && x.abs() < FRAC_PI_2 {
        Ok(x)
    } else {
        Err(PhysicsError::invalid(
            quantity,
            x,
            "a road angle in (-pi/2, pi/2) rad",
        ))
    }
}

pub(crate) fn vehicle(v: &Vehicle) -> Result<(), PhysicsError> {
    positive("vehicle mass_kg", v.mass_kg)?;
    non_negative("vehicle c_rr", v.c_rr)?;
    if v.c_rr >= 1.0 {
        return Err(PhysicsError::invalid(
            "vehicle c_rr",
            v.c_rr,
            "a rolling-resistance coefficient in [0, 1)",
        ));
    }
    non_negative("vehicle c_d", v.c_d)?;
    non_negative("vehicle frontal_area_m2", v.frontal_area_m2)?;
    non_negative("vehicle air_density_kg_m3", v.air_density_kg_m3)?;
    positive("vehicle wheel_radius_m", v.wheel_radius_m)?;
    non_negative("vehicle wheels_inertia_kgm2", v.wheels_inertia_kgm2)?;
    positive("vehicle gravity_m_s2", v.gravity_m_s2)?;
    Ok(())
}

pub(crate) fn efficiency(eta: f64) -> Result<f64, PhysicsError> {
    if eta.is_finite() && eta > 0.0 && eta <= 1.0 {
        Ok(eta)
    } else {
        Err(PhysicsError::invalid(
            "gearbox efficiency",
            eta,
            "a fraction in (0, 1]",
        ))
    }
}

pub(crate) fn gearbox(g: &Gearbox) -> Result<(), PhysicsError> {
    positive("gearbox ratio", g.ratio)?;
    efficiency(g.efficiency)?;
    Ok(())
}

pub(crate) fn envelope(quantity: &str, e: &Envelope) -> Result<(), PhysicsError> {
    positive(&format!("{quantity} torque_nm"), e.torque_nm)?;
    positive(
        &format!("{quantity} corner_speed_rad_s"),
        e.corner_speed_rad_s,
    )?;
    positive(&format!("{quantity} max_speed_rad_s"), e.max_speed_rad_s)?;
    Ok(())
}

pub(crate) fn requirements(r: &Requirements) -> Result<(), PhysicsError> {
    road_angle("requirements cont_grade_rad", r.cont_grade_rad)?;
    road_angle("requirements peak_grade_rad", r.peak_grade_rad)?;
    non_negative("requirements cleaning_speed_m_s", r.cleaning_speed_m_s)?;
    positive("requirements top_speed_m_s", r.top_speed_m_s)?;
    Ok(())
}
