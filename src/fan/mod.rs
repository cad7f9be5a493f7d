//! Centrifugal fan drive: load torque k·ω² (eq. 4–5), RMS torque over the damper duty cycle
//! (eq. 6), acceleration (eq. 7–8), inertia from geometry (eq. 9) and the highest allowed speed
//! set-point with and without field weakening (eq. 10–11).
//!
//! Every function takes plain data and returns a value or a [`PhysicsError`]; nothing panics
//! on bad input. All quantities are SI (rad/s, N·m, W, s, kg·m²); convert min⁻¹ with
//! [`crate::units::rpm_to_rad_s`] at the boundary.
//!
//! Each closed form has a numeric twin that solves the same model without the algebra:
//! - eq. (8) [`accel_time_s`] ↔ [`accel_time_numeric_s`] (adaptive Simpson quadrature);
//! - eq. (9) [`inertia_kgm2`] ↔ the tests' mass × radius-of-gyration and radial-integral checks;
//! - eq. (10) [`n_max_rad_s`] ↔ [`n_max_numeric_rad_s`] (Brent root of RMS − M_rm);
//! - eq. (11) [`n_max_field_weakening_rad_s`] ↔ [`n_max_field_weakening_numeric_rad_s`];
//! - [`allowed_speed`] ↔ [`allowed_speed_numeric`].

mod accel;
mod duty_cycle;
mod inertia;
mod speed_limit;

pub use accel::{accel_time_numeric_s, accel_time_s};
pub use duty_cycle::{duty_segments, rms_torque_nm};
pub use inertia::inertia_kgm2;
pub use speed_limit::{
    AllowedSpeed, SpeedRegime, allowed_speed, allowed_speed_numeric,
    n_max_field_weakening_numeric_rad_s, n_max_field_weakening_rad_s, n_max_numeric_rad_s,
    n_max_rad_s, speed_constant,
};

use crate::PhysicsError;
use crate::valid;

/// The fan's aerodynamic load: the ventilation factors of eq. (5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FanLoad {
    /// Ventilation factor with the damper open (undamped), k₁, N·m·s²/rad².
    pub k_open: f64,
    /// Ventilation factor with the damper closed (damped), k₂, N·m·s²/rad².
    pub k_damped: f64,
}

impl FanLoad {
    /// Eq. (5) of the paper: both ventilation factors from the open-damper shaft power at the
    /// rated speed, k₁ = P/ω_r³, and the damped fraction of that power, k₂ = f·k₁.
    ///
    /// *Model.* Eq. (4) at the rated point with the damper open and closed.
    /// *Assumptions.* Closing the damper scales the shaft power at a given speed by
    /// `damped_power_fraction` (the paper's 70 %), so it scales k by the same factor.
    /// *Units.* W, rad/s, dimensionless fraction in (0, 1]; result in N·m·s²/rad².
    pub fn from_rated(
        power_w: f64,
        rated_speed_rad_s: f64,
        damped_power_fraction: f64,
    ) -> Result<FanLoad, PhysicsError> {
        let k_open = ventilation_factor(power_w, rated_speed_rad_s)?;
        if !(damped_power_fraction.is_finite()
            && damped_power_fraction > 0.0
            && damped_power_fraction <= 1.0)
        {
            return Err(PhysicsError::invalid(
                "damped_power_fraction",
                damped_power_fraction,
                "a fraction in (0, 1]",
            ));
        }
        Ok(FanLoad {
            k_open,
            k_damped: damped_power_fraction * k_open,
        })
    }

    /// Checks that k₁ > 0 and k₂ ≥ 0 are finite.
    pub fn validate(&self) -> Result<(), PhysicsError> {
        valid::positive("k_open, N m s^2/rad^2", self.k_open)?;
        valid::non_negative("k_damped, N m s^2/rad^2", self.k_damped)?;
        Ok(())
    }
}

/// One ring (cylindrical shell) of the fan impeller, eq. (9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ring {
    /// Axial length l_i, m.
    pub length_m: f64,
    /// Inner radius r_in,i, m (the paper says "diameter"; see the errata).
    pub inner_radius_m: f64,
}

/// Geometry of the rotating parts, decomposed into plain shapes for eq. (9).
#[derive(Debug, Clone, PartialEq)]
pub struct FanGeometry {
    /// Motor rotor inertia J_M, kg·m².
    pub motor_inertia_kgm2: f64,
    /// Steel density ρ, kg/m³.
    pub steel_density_kg_m3: f64,
    /// Outer radius of the blades r_out, m.
    pub outer_radius_m: f64,
    /// Thickness d of the back-plate steel sheet, m.
    pub sheet_thickness_m: f64,
    /// The ring sections.
    pub rings: Vec<Ring>,
}

/// The damper duty cycle of the fan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FanDuty {
    /// Period of one damper cycle, s.
    pub period_s: f64,
    /// Fraction of the period with the damper open (k₁), in [0, 1].
    pub open_fraction: f64,
    /// Motor torque during acceleration as a multiple of the open-damper load torque at the
    /// set-point, k₁·ω², (the paper's 150 %).
    pub accel_torque_factor: f64,
    /// Fraction of the period spent accelerating. `Some(f)`: fixed (the paper's 2 %);
    /// `None`: from eq. (8) at the set-point.
    pub accel_fraction: Option<f64>,
}

impl FanDuty {
    /// Checks the period (> 0), the fractions (in [0, 1], fixed acceleration plus open ≤ 1) and
    /// the acceleration torque factor (> 1, otherwise the set-point is never reached, eq. 8).
    pub fn validate(&self) -> Result<(), PhysicsError> {
        valid::positive("period_s", self.period_s)?;
        check_fraction("open_fraction", self.open_fraction)?;
        if !(self.accel_torque_factor.is_finite() && self.accel_torque_factor > 1.0) {
            return Err(PhysicsError::invalid(
                "accel_torque_factor",
                self.accel_torque_factor,
                "a finite number > 1 (the motor must out-pull the open-damper load at the set-point)",
            ));
        }
        if let Some(f) = self.accel_fraction {
            check_fraction("accel_fraction", f)?;
            if f + self.open_fraction > 1.0 {
                return Err(PhysicsError::invalid(
                    "accel_fraction + open_fraction",
                    f + self.open_fraction,
                    "at most 1 (acceleration and open damper must fit in the period)",
                ));
            }
        }
        Ok(())
    }
}

fn check_fraction(quantity: &str, f: f64) -> Result<(), PhysicsError> {
    if f.is_finite() && (0.0..=1.0).contains(&f) {
        Ok(())
    } else {
        Err(PhysicsError::invalid(quantity, f, "a fraction in [0, 1]"))
    }
}

/// Eq. (4)–(5) of the paper: the ventilation factor k = P/ω³ of a fan that takes shaft power
/// `power_w` at `speed_rad_s` (the paper writes it k = P·30³/(n³·π³) with n in min⁻¹).
///
/// *Model.* M_t = k·ω² (eq. 4), so P = M_t·ω = k·ω³.
/// *Assumptions.* Purely quadratic load (fan affinity laws), no friction offset.
/// *Units.* W and rad/s in, N·m·s²/rad² out.
pub fn ventilation_factor(power_w: f64, speed_rad_s: f64) -> Result<f64, PhysicsError> {
    valid::positive("power_w", power_w)?;
    valid::positive("speed_rad_s", speed_rad_s)?;
    Ok(power_w / speed_rad_s.powi(3))
}

/// Eq. (4) of the paper: the fan load torque M_t = k·ω·|ω| (k·ω² for forward rotation, opposing
/// the motion when reversed).
///
/// *Units.* N·m·s²/rad² and rad/s in, N·m out. Pure formula: non-finite input gives a
/// non-finite output.
pub fn load_torque_nm(k: f64, speed_rad_s: f64) -> f64 {
    k * speed_rad_s * speed_rad_s.abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ventilation_factor_inverts_power() {
        let k = ventilation_factor(14_500.0, 366.0).unwrap();
        assert!((load_torque_nm(k, 366.0) * 366.0 - 14_500.0).abs() < 1e-9);
    }

    #[test]
    fn load_torque_is_odd() {
        assert!((load_torque_nm(2.0, -3.0) + 18.0).abs() < 1e-15);
    }

    #[test]
    fn bad_rated_values_are_errors() {
        assert!(ventilation_factor(0.0, 100.0).is_err());
        assert!(ventilation_factor(1.0, -100.0).is_err());
        assert!(ventilation_factor(f64::NAN, 100.0).is_err());
        assert!(FanLoad::from_rated(1e3, 100.0, 0.0).is_err());
        assert!(FanLoad::from_rated(1e3, 100.0, 1.2).is_err());
        assert!(
            FanLoad {
                k_open: 0.0,
                k_damped: 0.0
            }
            .validate()
            .is_err()
        );
        assert!(
            FanLoad {
                k_open: 1.0,
                k_damped: -1.0
            }
            .validate()
            .is_err()
        );
    }

    #[test]
    fn duty_validation() {
        let ok = FanDuty {
            period_s: 10.0,
            open_fraction: 0.2,
            accel_torque_factor: 1.5,
            accel_fraction: Some(0.02),
        };
        assert!(ok.validate().is_ok());
        assert!(
            FanDuty {
                period_s: 0.0,
                ..ok
            }
            .validate()
            .is_err()
        );
        assert!(
            FanDuty {
                open_fraction: 1.1,
                ..ok
            }
            .validate()
            .is_err()
        );
        assert!(
            FanDuty {
                accel_torque_factor: 1.0,
                ..ok
            }
            .validate()
            .is_err()
        );
        assert!(
            FanDuty {
                accel_fraction: Some(0.81),
                ..ok
            }
            .validate()
            .is_err()
        );
        assert!(
            FanDuty {
                accel_fraction: Some(f64::NAN),
                ..ok
            }
            .validate()
            .is_err()
        );
    }
}
