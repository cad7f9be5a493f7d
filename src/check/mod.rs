//! The checks of a drive design: each requirement as data, with the required and available
//! value and the margin. A failed check is a verdict, never an error.
//!
//! The checks of each drive, in the order they appear in `designs.csv`:
//!
//! | name | drive | required | available |
//! |---|---|---|---|
//! | `grade_cont` | traction | continuous grade, % | eq. (3) with the continuous envelope |
//! | `grade_peak` | traction | peak grade, % | eq. (3) with the peak envelope |
//! | `top_speed` | traction | top speed, km/h | flat-road top speed, continuous envelope |
//! | `sim_rms_torque` | traction, fan | RMS torque of the simulated mission, N·m | continuous torque at the operating speed |
//! | `speed_tracking` | traction, fan | largest speed error, % of the reference | the study's band |
//! | `thermal` | all | peak winding rise over the sink, K (periodic steady state) | the limit's rise |
//! | `fan_allowed_speed` | fan | set-point, rpm | highest allowed set-point, eq. (10)/(11) |
//! | `fan_accel_torque` | fan | run-up torque, N·m | peak envelope at the set-point |
//! | `fan_max_speed` | fan | set-point, rpm | motor maximum speed |
//! | `fan_required_speed` | fan | speed the sweeper needs, rpm | set-point |
//! | `hyd_rms_power` | hydraulic | eq. (12) RMS power, kW | continuous envelope power at the pump speed |
//! | `hyd_peak_power` | hydraulic | peak of the summed profile, kW | peak envelope power at the pump speed |
//! | `hyd_max_speed` | hydraulic | pump speed, rpm | motor maximum speed |

use serde::Serialize;

/// One requirement checked: `available` must be at least `required`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Check {
    /// Check name (a CSV column prefix).
    pub name: &'static str,
    /// What the requirement asks for, in `unit`.
    pub required: f64,
    /// What the design offers, in `unit`.
    pub available: f64,
    /// Unit of both values, as a column-name suffix (`pct`, `kmh`, `nm`, `rpm`, `kw`, `k`).
    pub unit: &'static str,
}

impl Check {
    /// A check that `available ≥ required`.
    pub fn at_least(
        name: &'static str,
        required: f64,
        available: f64,
        unit: &'static str,
    ) -> Check {
        Check {
            name,
            required,
            available,
            unit,
        }
    }

    /// Relative margin `available/required − 1`: ≥ 0 passes. A zero requirement passes with
    /// an infinite margin; a NaN value gives a NaN margin (and fails).
    pub fn margin(&self) -> f64 {
        if self.required > 0.0 {
            self.available / self.required - 1.0
        } else if self.required.is_nan() || self.available.is_nan() {
            f64::NAN
        } else {
            f64::INFINITY
        }
    }

    /// Whether the requirement is met.
    pub fn passed(&self) -> bool {
        self.available >= self.required
    }

    /// The worse of two evaluations of the same check (smaller margin; NaN is worst).
    pub fn worse(self, other: Check) -> Check {
        let (a, b) = (self.margin(), other.margin());
        if b.is_nan() || (!a.is_nan() && b < a) {
            other
        } else {
            self
        }
    }
}

/// The check with the smallest margin among `checks` (a NaN margin first; equal margins by
/// name, so the answer does not depend on the order of `checks`): the one that binds first, or
/// the one most violated.
pub fn binding(checks: &[Check]) -> Option<&Check> {
    checks.iter().min_by(|a, b| {
        let (x, y) = (a.margin(), b.margin());
        match (x.is_nan(), y.is_nan()) {
            (true, false) => std::cmp::Ordering::Less,
            (false, true) => std::cmp::Ordering::Greater,
            _ => x.total_cmp(&y),
        }
        .then_with(|| a.name.cmp(b.name))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn margin_pass_and_binding() {
        let a = Check::at_least("a", 10.0, 12.0, "nm");
        let b = Check::at_least("b", 10.0, 9.0, "nm");
        let c = Check::at_least("c", 10.0, 10.0, "nm");
        assert!((a.margin() - 0.2).abs() < 1e-12);
        assert!(!b.passed() && c.passed());
        assert_eq!(binding(&[a, b, c]).unwrap().name, "b");
        assert_eq!(a.worse(b).name, "b");
        assert_eq!(b.worse(a).name, "b");
    }

    #[test]
    fn nan_fails_and_binds_first() {
        let n = Check::at_least("n", 10.0, f64::NAN, "nm");
        let b = Check::at_least("b", 10.0, 1.0, "nm");
        assert!(!n.passed());
        assert_eq!(binding(&[b, n]).unwrap().name, "n");
        assert_eq!(b.worse(n).name, "n");
    }
}
