//! Top speed on the flat: where the envelope's traction force meets the road load.

use super::force::traction_force_n;
use super::validate;
use super::{Gearbox, Vehicle};
use crate::PhysicsError;
use crate::envelope::Envelope;

/// What limits the top speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TopSpeedLimit {
    /// The motor's maximum speed: there is force to spare at `v = ω_max·r/i`.
    MotorSpeed,
    /// The constant-torque force `η·T·i/r` meets the road load below the corner speed.
    Torque,
    /// The constant-power force `η·P/v` meets the road load above the corner speed.
    Power,
}

/// Top speed and its limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopSpeed {
    /// Highest steady speed on the flat, m/s.
    pub speed_m_s: f64,
    /// What sets it.
    pub limit: TopSpeedLimit,
}

/// Real root of `k·v³ + b·v − c = 0` (k, b ≥ 0, c > 0; the positive one, unique).
fn power_limited_speed_m_s(k: f64, b: f64, c: f64) -> f64 {
    if k <= 0.0 {
        return if b > 0.0 { c / b } else { f64::INFINITY };
    }
    // Cardano for v³ + p·v − q = 0, p ≥ 0, q > 0: one real root, v = A − p/(3A),
    // A = cbrt(q/2 + sqrt(q²/4 + p³/27)); then two Newton steps against cancellation.
    let (p, q) = (b / k, c / k);
    let a = (0.5 * q + (0.25 * q * q + p * p * p / 27.0).sqrt()).cbrt();
    let mut v = a - p / (3.0 * a);
    for _ in 0..2 {
        let f = v * v * v + p * v - q;
        let df = 3.0 * v * v + p;
        if df > 0.0 {
            v -= f / df;
        }
    }
    v
}

/// Top speed on the flat at constant speed with a motor on `envelope` through `gearbox`.
///
/// *Model.* Steady eq. (1) on the flat, `η·T_env(v·i/r)·i/r = m·g·c_rr + ½·ρ·A·c_d·v²`. The
/// available force is constant (`F_T = η·T·i/r`) up to the corner `v_c = ω_c·r/i` and `η·P/v`
/// above it; the road load rises, so there is one crossing. Closed forms: below the corner
/// `v = √((F_T − m·g·c_rr)/k)`, `k = ½ρAc_d`; above it the positive root of
/// `k·v³ + m·g·c_rr·v − η·P = 0` (Cardano). Capped at `v_max = ω_max·r/i`.
///
/// *Assumptions.* Flat road, no wind, no acceleration; motoring efficiency η.
///
/// *Errors.* [`PhysicsError::Unreachable`] when the constant-torque force does not exceed
/// rolling resistance (the vehicle cannot move on the flat).
///
/// *Units.* m/s out.
pub fn top_speed_m_s(
    vehicle: &Vehicle,
    gearbox: &Gearbox,
    envelope: &Envelope,
) -> Result<TopSpeed, PhysicsError> {
    validate::vehicle(vehicle)?;
    validate::gearbox(gearbox)?;
    validate::envelope("envelope", envelope)?;
    let r = vehicle.wheel_radius_m;
    let rolling_n = vehicle.weight_n() * vehicle.c_rr;
    let k = 0.5 * vehicle.air_density_kg_m3 * vehicle.frontal_area_m2 * vehicle.c_d;
    let road_n = |v: f64| rolling_n + k * v * v;
    let force_n = traction_force_n(envelope.torque_nm, gearbox, r)?;
    if force_n <= rolling_n {
        return Err(PhysicsError::Unreachable(format!(
            "traction force {force_n} N does not exceed rolling resistance {rolling_n} N: \
             the vehicle cannot move on the flat"
        )));
    }
    let v_max = envelope.max_speed_rad_s * r / gearbox.ratio;
    let v_corner = envelope.corner_speed_rad_s * r / gearbox.ratio;
    let v_knee = v_corner.min(v_max);
    if force_n < road_n(v_knee) {
        // k > 0 here, since force_n > rolling_n.
        return Ok(TopSpeed {
            speed_m_s: ((force_n - rolling_n) / k).sqrt(),
            limit: TopSpeedLimit::Torque,
        });
    }
    if v_corner < v_max {
        let v = power_limited_speed_m_s(k, rolling_n, gearbox.efficiency * envelope.power_w());
        if v < v_max {
            return Ok(TopSpeed {
                speed_m_s: v,
                limit: TopSpeedLimit::Power,
            });
        }
    }
    Ok(TopSpeed {
        speed_m_s: v_max,
        limit: TopSpeedLimit::MotorSpeed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_root_is_a_root() {
        for (k, b, c) in [
            (0.975, 662.0, 101_650.0),
            (1e-6, 5e3, 1.0),
            (10.0, 0.0, 8.0),
        ] {
            let v = power_limited_speed_m_s(k, b, c);
            // Relative 1e-12 of the largest term.
            assert!(
                (k * v * v * v + b * v - c).abs() < 1e-12 * c.max(b * v),
                "{k} {b} {c}: {v}"
            );
        }
        assert!((power_limited_speed_m_s(0.0, 100.0, 1000.0) - 10.0).abs() < 1e-12);
    }

    #[test]
    fn too_weak_motor_is_unreachable() {
        let e = Envelope {
            torque_nm: 10.0,
            corner_speed_rad_s: 400.0,
            max_speed_rad_s: 470.0,
        };
        let r = top_speed_m_s(&Vehicle::paper_sweeper(), &Gearbox::paper_sweeper(), &e);
        assert!(matches!(r, Err(PhysicsError::Unreachable(_))));
    }
}
