//! Input checks shared by the traction functions. Each returns [`PhysicsError::Invalid`]
//! naming the quantity with its unit.

use crate::valid;
use std::f64::consts::FRAC_PI_2;

use super::{Gearbox, Requirements, Vehicle};
use crate::PhysicsError;
use crate::envelope::Envelope;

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
    valid::positive("vehicle mass_kg", v.mass_kg)?;
    valid::non_negative("vehicle c_rr", v.c_rr)?;
    if v.c_rr >= 1.0 {
        return Err(PhysicsError::invalid(
            "vehicle c_rr",
            v.c_rr,
            "a rolling-resistance coefficient in [0, 1)",
        ));
    }
    valid::non_negative("vehicle c_d", v.c_d)?;
    valid::non_negative("vehicle frontal_area_m2", v.frontal_area_m2)?;
    valid::non_negative("vehicle air_density_kg_m3", v.air_density_kg_m3)?;
    valid::positive("vehicle wheel_radius_m", v.wheel_radius_m)?;
    valid::non_negative("vehicle wheels_inertia_kgm2", v.wheels_inertia_kgm2)?;
    valid::positive("vehicle gravity_m_s2", v.gravity_m_s2)?;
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
    valid::positive("gearbox ratio", g.ratio)?;
    efficiency(g.efficiency)?;
    Ok(())
}

pub(crate) fn envelope(quantity: &str, e: &Envelope) -> Result<(), PhysicsError> {
    valid::positive(&format!("{quantity} torque_nm"), e.torque_nm)?;
    valid::positive(
        &format!("{quantity} corner_speed_rad_s"),
        e.corner_speed_rad_s,
    )?;
    valid::positive(&format!("{quantity} max_speed_rad_s"), e.max_speed_rad_s)?;
    Ok(())
}

pub(crate) fn requirements(r: &Requirements) -> Result<(), PhysicsError> {
    road_angle("requirements cont_grade_rad", r.cont_grade_rad)?;
    road_angle("requirements peak_grade_rad", r.peak_grade_rad)?;
    valid::non_negative("requirements cleaning_speed_m_s", r.cleaning_speed_m_s)?;
    valid::positive("requirements top_speed_m_s", r.top_speed_m_s)?;
    Ok(())
}
