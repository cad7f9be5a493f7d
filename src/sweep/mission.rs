//! A simulated mission as the thermal check and the energy balance need it.
//!
//! The loops' traces are samples (t, T, ω) with torque and speed varying linearly between
//! them. The thermal network is judged on piecewise-constant segments: [`bin`] cuts the trace
//! into windows and gives each window the torque with the same mean square (so the copper
//! heating, ∝ T², is exact) and the mean speed. Windows much shorter than the winding time
//! constant (tens to hundreds of seconds) make the binning error negligible.

use crate::losses::OperatingPoint;
use crate::thermal::LoadSegment;

/// One sample of a mission: torque and speed at a time, linear in between. The same type
/// the energy balance ([`mission_energy`](crate::losses::mission_energy)) takes, so one
/// vector of samples serves the thermal binning and the energy.
pub type Sample = OperatingPoint;

/// A trace row that is a mission sample.
pub trait AsSample {
    /// The row's (t, T, ω).
    fn sample(&self) -> Sample;
}

impl AsSample for crate::sim::TractionTraceRow {
    fn sample(&self) -> Sample {
        let w = crate::units::rpm_to_rad_s(self.motor_speed_rpm);
        OperatingPoint::new(self.time_s, self.torque_nm, w)
    }
}

impl AsSample for crate::sim::FanTraceRow {
    fn sample(&self) -> Sample {
        let w = crate::units::rpm_to_rad_s(self.motor_speed_rpm);
        OperatingPoint::new(self.time_s, self.torque_nm, w)
    }
}

/// The samples of a trace (traction or fan rows).
pub fn samples<R: AsSample>(rows: &[R]) -> Vec<Sample> {
    rows.iter().map(AsSample::sample).collect()
}

/// Integrals of one window.
#[derive(Debug, Clone, Copy, Default)]
struct Window {
    duration_s: f64,
    t2_int: f64,
    w_int: f64,
}

/// Adds the linear piece between `a` and `b` restricted to [t0, t1] ⊂ [a.t, b.t].
fn add_piece(w: &mut Window, a: &Sample, b: &Sample, t0: f64, t1: f64) {
    let h = b.time_s - a.time_s;
    if h <= 0.0 || t1 <= t0 {
        return;
    }
    let at = |t: f64| {
        let s = (t - a.time_s) / h;
        (
            a.torque_nm + s * (b.torque_nm - a.torque_nm),
            a.speed_rad_s + s * (b.speed_rad_s - a.speed_rad_s),
        )
    };
    let (q0, w0) = at(t0);
    let (q1, w1) = at(t1);
    let d = t1 - t0;
    // Exact for a linear torque: ∫T² = d·(q0² + q0·q1 + q1²)/3.
    w.t2_int += d * (q0 * q0 + q0 * q1 + q1 * q1) / 3.0;
    w.w_int += d * 0.5 * (w0 + w1);
    w.duration_s += d;
}

/// Piecewise-constant thermal segments of `window_s` from a linearly interpolated trace:
/// each segment has the window's RMS torque and mean speed. The last window may be shorter.
pub fn bin(samples: &[Sample], window_s: f64) -> Vec<LoadSegment> {
    if samples.len() < 2 || window_s.is_nan() || window_s <= 0.0 {
        return Vec::new();
    }
    let mut b = Binner::new(samples[0].time_s, window_s);
    b.samples(samples, 0.0);
    b.finish()
}

/// The segments of [`bin`] built from a trace given in stretches: stretches of samples
/// (shifted in time), and constant stretches, whose whole windows are one segment (the
/// windows they replace are identical, and a thermal segment is exact for any length).
#[derive(Debug, Clone)]
pub struct Binner {
    window_s: f64,
    edge: f64,
    cur: Window,
    last: Option<Sample>,
    out: Vec<LoadSegment>,
}

impl Binner {
    /// Windows of `window_s` (> 0) from `t_start_s`.
    pub fn new(t_start_s: f64, window_s: f64) -> Binner {
        Binner {
            window_s,
            edge: t_start_s + window_s,
            cur: Window::default(),
            last: None,
            out: Vec::with_capacity(16),
        }
    }

    /// Adds the samples `samples` shifted by `shift_s`, linear between them and from the last
    /// sample added before.
    pub fn samples(&mut self, samples: &[Sample], shift_s: f64) {
        for s in samples {
            let b = Sample::new(s.time_s + shift_s, s.torque_nm, s.speed_rad_s);
            if let Some(a) = self.last {
                self.piece(&a, &b, a.time_s);
            }
            self.last = Some(b);
        }
    }

    /// Adds `torque_nm` at `speed_rad_s` held from the last sample's time to `t1_s`.
    pub fn hold(&mut self, t1_s: f64, torque_nm: f64, speed_rad_s: f64) {
        let Some(last) = self.last else {
            return;
        };
        let a = Sample::new(last.time_s, torque_nm, speed_rad_s);
        let b = Sample::new(t1_s, torque_nm, speed_rad_s);
        let mut t0 = a.time_s;
        if t1_s > self.edge {
            // To the first edge, then every whole window after it as one segment.
            add_piece(&mut self.cur, &a, &b, t0, self.edge);
            self.flush();
            t0 = self.edge;
            let whole = ((t1_s - t0) / self.window_s).floor();
            if whole >= 1.0 {
                let d = whole * self.window_s;
                self.out.push(LoadSegment::new(d, torque_nm, speed_rad_s));
                t0 += d;
            }
            self.edge = t0 + self.window_s;
        }
        self.piece(&a, &b, t0);
        self.last = Some(b);
    }

    /// The linear piece a → b from `t0` (≥ a's time) on.
    fn piece(&mut self, a: &Sample, b: &Sample, mut t0: f64) {
        while b.time_s > self.edge {
            add_piece(&mut self.cur, a, b, t0, self.edge);
            self.flush();
            t0 = self.edge;
            self.edge += self.window_s;
        }
        add_piece(&mut self.cur, a, b, t0, b.time_s);
    }

    fn flush(&mut self) {
        let cur = std::mem::take(&mut self.cur);
        if cur.duration_s > 0.0 {
            self.out.push(LoadSegment::new(
                cur.duration_s,
                (cur.t2_int / cur.duration_s).sqrt(),
                cur.w_int / cur.duration_s,
            ));
        }
    }

    /// The segments, the last window's (if any of it was added) included.
    pub fn finish(mut self) -> Vec<LoadSegment> {
        self.flush();
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(t_s: f64, torque_nm: f64, speed_rad_s: f64) -> Sample {
        Sample::new(t_s, torque_nm, speed_rad_s)
    }

    #[test]
    fn constant_trace_gives_constant_segments() {
        let tr: Vec<Sample> = (0..=100).map(|k| s(k as f64 * 0.1, 20.0, 300.0)).collect();
        let seg = bin(&tr, 3.0);
        assert_eq!(seg.len(), 4);
        let total: f64 = seg.iter().map(|g| g.duration_s).sum();
        assert!((total - 10.0).abs() < 1e-12);
        assert!(seg.iter().all(|g| (g.torque_nm - 20.0).abs() < 1e-12));
        assert!((seg[3].duration_s - 1.0).abs() < 1e-12);
    }

    #[test]
    fn mean_square_torque_of_a_ramp_is_kept() {
        // T rises 0 → 10 N m over 10 s: ∫T² = 1000/3; one window keeps it exactly.
        let tr = [s(0.0, 0.0, 0.0), s(10.0, 10.0, 100.0)];
        let seg = bin(&tr, 100.0);
        assert_eq!(seg.len(), 1);
        assert!((seg[0].torque_nm.powi(2) * 10.0 - 1000.0 / 3.0).abs() < 1e-9);
        assert!((seg[0].speed_rad_s - 50.0).abs() < 1e-12);
        // Split into windows, the total ∫T² is unchanged.
        let seg = bin(&tr, 0.7);
        let t2: f64 = seg.iter().map(|g| g.torque_nm.powi(2) * g.duration_s).sum();
        assert!((t2 - 1000.0 / 3.0).abs() < 1e-9);
    }

    #[test]
    fn a_held_stretch_bins_as_its_trace_with_its_whole_windows_merged() {
        // A ramp, 100 s held at 10 N m, a ramp down: as one trace and in stretches.
        let ramp = [s(0.0, 0.0, 0.0), s(3.0, 10.0, 100.0)];
        let down = [s(0.0, 10.0, 100.0), s(2.5, 4.0, 50.0)];
        let mut trace = ramp.to_vec();
        trace.push(s(103.0, 10.0, 100.0));
        trace.extend(
            down.iter()
                .map(|p| s(p.time_s + 103.0, p.torque_nm, p.speed_rad_s)),
        );
        let whole = bin(&trace, 5.0);
        let mut b = Binner::new(0.0, 5.0);
        b.samples(&ramp, 0.0);
        b.hold(103.0, 10.0, 100.0);
        b.samples(&down, 103.0);
        let merged = b.finish();
        let sum = |g: &[LoadSegment], f: &dyn Fn(&LoadSegment) -> f64| -> f64 {
            g.iter().map(|x| x.duration_s * f(x)).sum()
        };
        for f in [
            &(|_: &LoadSegment| 1.0) as &dyn Fn(&LoadSegment) -> f64,
            &|x: &LoadSegment| x.torque_nm * x.torque_nm,
            &|x: &LoadSegment| x.speed_rad_s,
        ] {
            assert!((sum(&whole, f) - sum(&merged, f)).abs() < 1e-9 * sum(&whole, f));
        }
        // [0, 5) ramp and hold, [5, 100) one segment, [100, 105) hold and ramp, [105, 105.5).
        assert_eq!(whole.len(), 22);
        assert_eq!(merged.len(), 4);
        assert_eq!(merged[0].torque_nm.to_bits(), whole[0].torque_nm.to_bits());
        assert!((merged[1].duration_s - 95.0).abs() < 1e-12);
        assert!((merged[2].torque_nm - whole[20].torque_nm).abs() < 1e-12);
    }
}
