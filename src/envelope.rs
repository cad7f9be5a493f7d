//! Motor torque–speed envelope: constant torque up to the corner speed, constant power above it,
//! zero beyond the maximum speed.
//!
//! *Model.* For |ω| ≤ ω_c the available torque is T; for ω_c < |ω| ≤ ω_max it is P/|ω| with
//! P = T·ω_c; beyond ω_max it is 0. The same shape is used for the continuous rating
//! (T = `cont_torque_nm`, ω_c = `base_speed_rpm`) and the peak rating
//! (T = `peak_torque_nm`, ω_c = `peak_power_kw`/`peak_torque_nm`). Symmetric in the sign of ω
//! and of the torque (four-quadrant drive: the same limit applies when regenerating).
//!
//! *Units.* N·m, rad/s, W.

/// A torque–speed envelope (one rating of one motor).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    /// Torque available from standstill to the corner speed, N·m (> 0).
    pub torque_nm: f64,
    /// Corner speed ω_c where constant torque gives way to constant power, rad/s (> 0).
    pub corner_speed_rad_s: f64,
    /// Highest allowed speed ω_max, rad/s (≥ ω_c is not required: a motor may be speed-limited
    /// before it reaches its corner).
    pub max_speed_rad_s: f64,
}

impl Envelope {
    /// Power on the constant-power part, P = T·ω_c, W.
    pub fn power_w(&self) -> f64 {
        self.torque_nm * self.corner_speed_rad_s
    }

    /// Available torque magnitude at shaft speed `speed_rad_s` (either sign), N·m.
    pub fn torque_at(&self, speed_rad_s: f64) -> f64 {
        let w = speed_rad_s.abs();
        if w > self.max_speed_rad_s {
            0.0
        } else if w <= self.corner_speed_rad_s {
            self.torque_nm
        } else {
            self.power_w() / w
        }
    }

    /// Available power magnitude at shaft speed `speed_rad_s`, W.
    pub fn power_at(&self, speed_rad_s: f64) -> f64 {
        self.torque_at(speed_rad_s) * speed_rad_s.abs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn emrax_like() -> Envelope {
        Envelope {
            torque_nm: 250.0,
            corner_speed_rad_s: 400.0,
            max_speed_rad_s: 470.0,
        }
    }

    #[test]
    fn constant_torque_below_corner() {
        let e = emrax_like();
        assert!((e.torque_at(0.0) - 250.0).abs() < 1e-12);
        assert!((e.torque_at(-399.0) - 250.0).abs() < 1e-12);
        assert!((e.torque_at(400.0) - 250.0).abs() < 1e-12);
    }

    #[test]
    fn constant_power_above_corner() {
        let e = emrax_like();
        assert!((e.power_at(450.0) - 100_000.0).abs() < 1e-9);
        assert!((e.torque_at(450.0) - 100_000.0 / 450.0).abs() < 1e-12);
        // Continuous across the corner.
        assert!((e.torque_at(400.0 + 1e-9) - 250.0).abs() < 1e-6);
    }

    #[test]
    fn zero_beyond_max_speed() {
        let e = emrax_like();
        assert!(e.torque_at(470.1).abs() < 1e-300);
        assert!(e.torque_at(470.0) > 0.0);
    }
}
