//! Overload time: torque above the continuous rating is allowed only as long as the catalog
//! says the peak may be held, with recovery in between (an I²t model).
//!
//! *Model.* The overload state θ follows the winding's first-order heating relative to the
//! continuous rating: `τ·dθ/dt = q − θ`, with `q = (T/T_cont(ω))²` (copper loss ∝ T², the
//! continuous envelope at the speed is q = 1) and `τ` the motor's `thermal_time_const_s`. At
//! the continuous operating point θ = 1. The datasheet statement "peak torque T_p for N s
//! (`peak_duration_s`) from the continuous operating point" fixes the limit:
//! `θ_max = q_p − (q_p − 1)·e^(−N/τ)`, `q_p = (T_p/T_cont)²`. A cycle is judged from θ = 1 at its
//! start (the motor comes from continuous duty, the worst start the datasheet allows); θ is
//! exact for q held constant over each sample interval (its midpoint value).
//!
//! This is the catalog's own overload statement, not the thermal network of the `thermal`
//! check: that one judges the periodic steady state over minutes to hours; this one the
//! seconds-long overloads the network's lumped winding node smooths out.

use crate::catalog::{Inverter, Motor};

/// Heating time constant of an inverter's power stage with its heatsink or cold plate, s: the
/// inverter catalogs give peak currents for 10–120 s but no thermal impedance, so one time
/// constant of the order of a cold plate's (assumed) is taken for all; with it the datasheet's
/// "peak for N s from the continuous point" is reproduced exactly whatever N is.
pub const INVERTER_TIME_CONST_S: f64 = 30.0;
use crate::envelope::Envelope;
use crate::losses::OperatingPoint;

/// A motor's overload limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Overload {
    /// Heating time constant τ, s.
    pub tau_s: f64,
    /// θ_max: the overload state after the catalog's peak for its duration.
    pub limit: f64,
}

impl Overload {
    /// The limit of `m`'s catalog rating (peak torque for `peak_duration_s` from the
    /// continuous point).
    pub fn from_motor(m: &Motor) -> Overload {
        let q_p = (m.peak_torque_nm / m.cont_torque_nm).powi(2);
        let tau_s = m.thermal_time_const_s;
        Overload {
            tau_s,
            limit: q_p - (q_p - 1.0) * (-m.peak_duration_s / tau_s).exp(),
        }
    }

    /// The limit of an inverter with torque constant `kt` behind it, and its rating as an
    /// envelope: the phase current |T|/k_t against the continuous current, q = (I/I_cont)²,
    /// with the inverter's "peak current for N s" fixing θ_max as for a motor and
    /// τ = [`INVERTER_TIME_CONST_S`]. An inverter without overload rating (peak = continuous)
    /// has θ_max = 1: its continuous current, which the torque cap never exceeds.
    pub fn of_inverter(inv: &Inverter, kt: f64) -> (Overload, Envelope) {
        let q_p = (inv.peak_current_arms / inv.cont_current_arms).powi(2);
        let tau_s = INVERTER_TIME_CONST_S;
        let o = Overload {
            tau_s,
            limit: q_p - (q_p - 1.0) * (-inv.peak_duration_s / tau_s).exp(),
        };
        let rated = Envelope {
            torque_nm: kt * inv.cont_current_arms,
            corner_speed_rad_s: f64::INFINITY,
            max_speed_rad_s: f64::INFINITY,
        };
        (o, rated)
    }

    /// The highest overload state over `points` (linear between them) from θ = 1, with the
    /// continuous envelope `cont` the motor has on its supply.
    pub fn peak(&self, points: &[OperatingPoint], cont: &Envelope) -> f64 {
        let mut theta = 1.0f64;
        let mut peak = theta;
        for w in points.windows(2) {
            theta = self.step(theta, &w[0], &w[1], cont);
            peak = peak.max(theta);
        }
        peak
    }

    /// The state after the interval a → b from `theta`: q held at the interval's midpoint
    /// value, θ relaxing towards it exactly.
    #[inline]
    fn step(&self, theta: f64, a: &OperatingPoint, b: &OperatingPoint, cont: &Envelope) -> f64 {
        let h = b.time_s - a.time_s;
        if h <= 0.0 {
            return theta;
        }
        let (q, e) = self.relaxation(a, b, cont);
        q + (theta - q) * e
    }

    /// (q, e^(−h/τ)) of the interval a → b (h > 0).
    #[inline]
    fn relaxation(&self, a: &OperatingPoint, b: &OperatingPoint, cont: &Envelope) -> (f64, f64) {
        let torque = 0.5 * (a.torque_nm + b.torque_nm);
        let speed = (0.5 * (a.speed_rad_s + b.speed_rad_s)).abs();
        let rated = cont.torque_at(speed.min(cont.max_speed_rad_s));
        let q = (torque / rated).powi(2);
        (q, (-(b.time_s - a.time_s) / self.tau_s).exp())
    }

    /// The state after `torque_nm` at `speed_rad_s` held for `duration_s` from `theta` (a
    /// constant stretch: two samples of one value); it is also the stretch's highest, θ
    /// moving monotonically towards q.
    pub fn hold(
        &self,
        theta: f64,
        (torque_nm, speed_rad_s): (f64, f64),
        duration_s: f64,
        cont: &Envelope,
    ) -> f64 {
        let a = OperatingPoint::new(0.0, torque_nm, speed_rad_s);
        let b = OperatingPoint::new(duration_s, torque_nm, speed_rad_s);
        self.step(theta, &a, &b, cont)
    }

    /// The pass over `points` as a function of the state it starts from: the model is linear
    /// in θ, so after interval k θ_k = c_k + θ₀·d_k; [`OverloadPass::from`] gives its end and
    /// highest state for any θ₀ without the exponentials.
    pub fn pass(&self, points: &[OperatingPoint], cont: &Envelope) -> OverloadPass {
        let (mut c, mut d) = (0.0f64, 1.0f64);
        let mut lines = Vec::with_capacity(points.len());
        for w in points.windows(2) {
            if w[1].time_s - w[0].time_s <= 0.0 {
                continue;
            }
            let (q, e) = self.relaxation(&w[0], &w[1], cont);
            c = q + (c - q) * e;
            d *= e;
            lines.push((c, d));
        }
        OverloadPass { lines }
    }
}

/// An overload pass as a function of its start state ([`Overload::pass`]).
#[derive(Debug, Clone, PartialEq)]
pub struct OverloadPass {
    /// (c_k, d_k) after each interval.
    lines: Vec<(f64, f64)>,
}

impl OverloadPass {
    /// The state at the end and the highest state after the start, from `theta0` (both
    /// `theta0` for an empty pass).
    pub fn from(&self, theta0: f64) -> (f64, f64) {
        let mut peak = theta0;
        let mut end = theta0;
        for &(c, d) in &self.lines {
            end = c + theta0 * d;
            peak = peak.max(end);
        }
        (end, peak)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motor() -> Motor {
        let c = crate::catalog::Catalog::load(std::path::Path::new("catalogs/motors.csv")).unwrap();
        c.get("emrax-268-mv-cc").unwrap().clone()
    }

    /// The datasheet statement reproduced: peak torque from the continuous point for exactly
    /// the peak duration reaches the limit (within 5 %, here to rounding); twice as long
    /// exceeds it; the continuous torque forever never does.
    #[test]
    fn peak_for_its_duration_from_the_continuous_point_reaches_the_limit() {
        let m = motor();
        let o = Overload::from_motor(&m);
        let env = m.continuous_envelope();
        let w = 0.5 * m.base_speed_rad_s;
        let hold =
            |s: f64, t: f64| vec![OperatingPoint::new(0.0, t, w), OperatingPoint::new(s, t, w)];
        let at = o.peak(&hold(m.peak_duration_s, m.peak_torque_nm), &env);
        assert!((at / o.limit - 1.0).abs() < 0.05, "{at} vs {}", o.limit);
        assert!((at / o.limit - 1.0).abs() < 1e-12);
        assert!(o.peak(&hold(2.0 * m.peak_duration_s, m.peak_torque_nm), &env) > o.limit);
        let cont = o.peak(&hold(3600.0, m.cont_torque_nm), &env);
        assert!((cont - 1.0).abs() < 1e-12 && cont < o.limit);
    }

    /// An inverter's "peak current for N s from the continuous point" (UNITEK BAMOCAR
    /// 700/400: 282.8 A for 10 s over 200 A) reaches its limit through any motor's k_t.
    #[test]
    fn an_inverter_at_its_peak_current_for_its_duration_reaches_its_limit() {
        let cat =
            crate::catalog::InverterCatalog::load(std::path::Path::new("catalogs/inverters.csv"))
                .unwrap();
        let inv = cat.get("unitek-bamocar-d3-700-400").unwrap();
        let kt = 1.3;
        let (o, rated) = Overload::of_inverter(inv, kt);
        let t = kt * inv.peak_current_arms;
        let pts = |s: f64| {
            vec![
                OperatingPoint::new(0.0, t, 100.0),
                OperatingPoint::new(s, t, 100.0),
            ]
        };
        let at = o.peak(&pts(inv.peak_duration_s), &rated);
        assert!((at / o.limit - 1.0).abs() < 1e-12, "{at} vs {}", o.limit);
        assert!(o.peak(&pts(1.5 * inv.peak_duration_s), &rated) > o.limit);
    }

    /// Independent of the closed form: the heating ODE `τ·dθ/dt = q − θ` integrated by
    /// fixed-step RK4 over the datasheet's statement (peak for N s from θ = 1) lands on the
    /// limit within 5 % (here 1e-9), and a ramp sampled at 1 ms matches RK4 of the same ramp.
    #[test]
    fn the_limit_agrees_with_an_rk4_integration_of_the_heating() {
        let m = motor();
        let o = Overload::from_motor(&m);
        let q_p = (m.peak_torque_nm / m.cont_torque_nm).powi(2);
        let rk4 = |q: &dyn Fn(f64) -> f64, t_end: f64| {
            let (n, mut th) = (20_000, 1.0f64);
            let h = t_end / n as f64;
            let f = |t: f64, th: f64| (q(t) - th) / o.tau_s;
            for i in 0..n {
                let t = i as f64 * h;
                let k1 = f(t, th);
                let k2 = f(t + h / 2.0, th + h / 2.0 * k1);
                let k3 = f(t + h / 2.0, th + h / 2.0 * k2);
                let k4 = f(t + h, th + h * k3);
                th += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            }
            th
        };
        let at_peak = rk4(&|_| q_p, m.peak_duration_s);
        assert!(
            (at_peak / o.limit - 1.0).abs() < 1e-9,
            "{at_peak} vs {}",
            o.limit
        );
        // A torque ramp from continuous to peak over 30 s, at half the base speed.
        let env = m.continuous_envelope();
        let w = 0.5 * m.base_speed_rad_s;
        let (tc, tp) = (env.torque_at(w), m.peak_torque_nm);
        let torque = |t: f64| tc + (tp - tc) * t / 30.0;
        let pts: Vec<_> = (0..=30_000)
            .map(|i| {
                let t = i as f64 * 1e-3;
                OperatingPoint::new(t, torque(t), w)
            })
            .collect();
        let reference = rk4(&|t| (torque(t) / tc).powi(2), 30.0);
        let sampled = o.peak(&pts, &env);
        assert!(
            (sampled / reference - 1.0).abs() < 1e-6,
            "{sampled} vs {reference}"
        );
    }
}
