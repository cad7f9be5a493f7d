//! Run statistics computed while stepping, in constant memory.
//!
//! *Model.* Each step contributes ∫ g dt over [t₀, t₁] by Simpson's rule on the step's
//! start, midpoint (the integrator's continuous extension) and end:
//! (h/6)·(g₀ + 4·g_m + g₁). Indicator integrals (time at the limit, time above the
//! continuous torque) use the same weights, so they are resolved to a fraction of a step.
//! Peaks are taken over the same three samples.
//!
//! *Units.* N·m, rad/s (or m/s for a traction loop's speed error), s, J.

/// What the accumulators measure and over which window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccumulatorSettings {
    /// Statistics cover t ≥ `from_s` only (a step counts if its midpoint is at or after it;
    /// the loops make `from_s` a step boundary), s.
    pub from_s: f64,
    /// The largest speed error is taken over t ≥ `settle_s` only, s.
    pub settle_s: f64,
    /// Continuous (rated) torque for "time above continuous torque", N·m
    /// (`f64::INFINITY` if not of interest).
    pub cont_torque_nm: f64,
}

impl Default for AccumulatorSettings {
    fn default() -> Self {
        AccumulatorSettings {
            from_s: 0.0,
            settle_s: 0.0,
            cont_torque_nm: f64::INFINITY,
        }
    }
}

/// The outputs of a loop at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputSample {
    /// Time, s.
    pub t_s: f64,
    /// Motor (shaft) torque, N·m.
    pub torque_nm: f64,
    /// Motor shaft speed, rad/s.
    pub shaft_speed_rad_s: f64,
    /// Speed reference minus speed (in the loop's controlled variable).
    pub speed_error: f64,
    /// Whether the torque command is clamped at the limit.
    pub at_limit: bool,
}

/// The summary of a run (or of its window).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSummary {
    /// Length of the window, s.
    pub duration_s: f64,
    /// Largest |torque|, N·m.
    pub peak_torque_nm: f64,
    /// When it occurred, s.
    pub peak_torque_time_s: f64,
    /// RMS torque sqrt(∫T² dt / duration), N·m: the continuous counterpart of eq. (6).
    pub rms_torque_nm: f64,
    /// Time with |torque| above the continuous torque, s.
    pub time_above_cont_s: f64,
    /// Largest |speed error| after the settle time (controlled-variable unit).
    pub max_speed_error: f64,
    /// When it occurred, s.
    pub max_speed_error_time_s: f64,
    /// Shaft energy while motoring, ∫ max(T·ω, 0) dt, J (≥ 0).
    pub energy_motoring_j: f64,
    /// Shaft energy while regenerating, ∫ min(T·ω, 0) dt, J (≤ 0).
    pub energy_regen_j: f64,
    /// Time with the torque command at its limit, s.
    pub time_at_limit_s: f64,
}

/// Running sums for a [`RunSummary`].
#[derive(Debug, Clone, PartialEq)]
pub struct Accumulators {
    settings: AccumulatorSettings,
    duration_s: f64,
    peak_torque_nm: f64,
    peak_torque_time_s: f64,
    torque_sq_int: f64,
    time_above_cont_s: f64,
    max_speed_error: f64,
    max_speed_error_time_s: f64,
    energy_motoring_j: f64,
    energy_regen_j: f64,
    time_at_limit_s: f64,
}

#[inline(always)]
fn simpson(h: f64, a: f64, m: f64, b: f64) -> f64 {
    h / 6.0 * (a + 4.0 * m + b)
}

#[inline(always)]
fn ind(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

impl Accumulators {
    /// Empty sums.
    pub fn new(settings: AccumulatorSettings) -> Self {
        Accumulators {
            settings,
            duration_s: 0.0,
            peak_torque_nm: 0.0,
            peak_torque_time_s: 0.0,
            torque_sq_int: 0.0,
            time_above_cont_s: 0.0,
            max_speed_error: 0.0,
            max_speed_error_time_s: 0.0,
            energy_motoring_j: 0.0,
            energy_regen_j: 0.0,
            time_at_limit_s: 0.0,
        }
    }

    /// Add one step given its start, midpoint and end samples.
    #[inline]
    pub fn add_step(&mut self, s0: &OutputSample, sm: &OutputSample, s1: &OutputSample) {
        if sm.t_s < self.settings.from_s {
            return;
        }
        let h = s1.t_s - s0.t_s;
        self.duration_s += h;
        for s in [s0, sm, s1] {
            self.extremes(s);
        }
        let sq = |s: &OutputSample| s.torque_nm * s.torque_nm;
        self.torque_sq_int += simpson(h, sq(s0), sq(sm), sq(s1));
        let cont = self.settings.cont_torque_nm;
        let above = |s: &OutputSample| ind(s.torque_nm.abs() > cont);
        self.time_above_cont_s += simpson(h, above(s0), above(sm), above(s1));
        let lim = |s: &OutputSample| ind(s.at_limit);
        self.time_at_limit_s += simpson(h, lim(s0), lim(sm), lim(s1));
        let p = |s: &OutputSample| s.torque_nm * s.shaft_speed_rad_s;
        let pos = |s: &OutputSample| p(s).max(0.0);
        let neg = |s: &OutputSample| p(s).min(0.0);
        self.energy_motoring_j += simpson(h, pos(s0), pos(sm), pos(s1));
        self.energy_regen_j += simpson(h, neg(s0), neg(sm), neg(s1));
    }

    /// Take in the peak torque and the largest speed error of one sample.
    #[inline(always)]
    fn extremes(&mut self, s: &OutputSample) {
        let a = s.torque_nm.abs();
        if a > self.peak_torque_nm {
            self.peak_torque_nm = a;
            self.peak_torque_time_s = s.t_s;
        }
        let e = s.speed_error.abs();
        if s.t_s >= self.settings.settle_s && e > self.max_speed_error {
            self.max_speed_error = e;
            self.max_speed_error_time_s = s.t_s;
        }
    }

    /// Take in a sample between the samples of a step (an extremum located on the step's exact
    /// solution) for the peak torque and the largest speed error only; ignored before the
    /// window.
    pub fn add_extremum(&mut self, s: &OutputSample) {
        if s.t_s >= self.settings.from_s {
            self.extremes(s);
        }
    }

    /// Adds `other`, the sums of a stretch of the same run recorded with its times starting
    /// at 0, as if its steps had been added here shifted by `shift_s`: the integrals add, a
    /// peak of `other` larger than this one's replaces it (at its time + `shift_s`; on a tie
    /// the earlier, this one's, stays). `other`'s window and settle time are its own: the
    /// caller records it with the ones this run applies to that stretch.
    pub fn append(&mut self, other: &Accumulators, shift_s: f64) {
        self.duration_s += other.duration_s;
        if other.peak_torque_nm > self.peak_torque_nm {
            self.peak_torque_nm = other.peak_torque_nm;
            self.peak_torque_time_s = other.peak_torque_time_s + shift_s;
        }
        if other.max_speed_error > self.max_speed_error {
            self.max_speed_error = other.max_speed_error;
            self.max_speed_error_time_s = other.max_speed_error_time_s + shift_s;
        }
        self.torque_sq_int += other.torque_sq_int;
        self.time_above_cont_s += other.time_above_cont_s;
        self.energy_motoring_j += other.energy_motoring_j;
        self.energy_regen_j += other.energy_regen_j;
        self.time_at_limit_s += other.time_at_limit_s;
    }

    /// The peak |torque| and the largest |speed error| so far.
    pub fn extremes_so_far(&self) -> (f64, f64) {
        (self.peak_torque_nm, self.max_speed_error)
    }

    /// The statistics so far.
    pub fn summary(&self) -> RunSummary {
        RunSummary {
            duration_s: self.duration_s,
            peak_torque_nm: self.peak_torque_nm,
            peak_torque_time_s: self.peak_torque_time_s,
            rms_torque_nm: if self.duration_s > 0.0 {
                (self.torque_sq_int / self.duration_s).sqrt()
            } else {
                0.0
            },
            time_above_cont_s: self.time_above_cont_s,
            max_speed_error: self.max_speed_error,
            max_speed_error_time_s: self.max_speed_error_time_s,
            energy_motoring_j: self.energy_motoring_j,
            energy_regen_j: self.energy_regen_j,
            time_at_limit_s: self.time_at_limit_s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t_s: f64, torque_nm: f64, w: f64) -> OutputSample {
        OutputSample {
            t_s,
            torque_nm,
            shaft_speed_rad_s: w,
            speed_error: 0.0,
            at_limit: false,
        }
    }

    #[test]
    fn linear_ramp_rms_is_exact() {
        // T = t on [0, 1]: ∫T² = 1/3 exactly by Simpson (quadratic), RMS = 1/√3.
        let mut acc = Accumulators::new(AccumulatorSettings::default());
        acc.add_step(
            &sample(0.0, 0.0, 1.0),
            &sample(0.5, 0.5, 1.0),
            &sample(1.0, 1.0, 1.0),
        );
        let s = acc.summary();
        assert!((s.rms_torque_nm - 1.0 / 3f64.sqrt()).abs() < 1e-15);
        assert!((s.energy_motoring_j - 0.5).abs() < 1e-15);
        assert!(
            (s.peak_torque_nm - 1.0).abs() < 1e-15 && (s.peak_torque_time_s - 1.0).abs() < 1e-15
        );
    }

    #[test]
    fn regen_is_separate_and_window_applies() {
        let mut acc = Accumulators::new(AccumulatorSettings {
            from_s: 1.0,
            ..Default::default()
        });
        acc.add_step(
            &sample(0.0, 9.0, 1.0),
            &sample(0.5, 9.0, 1.0),
            &sample(1.0, 9.0, 1.0),
        );
        acc.add_step(
            &sample(1.0, -2.0, 3.0),
            &sample(1.5, -2.0, 3.0),
            &sample(2.0, -2.0, 3.0),
        );
        let s = acc.summary();
        assert!((s.duration_s - 1.0).abs() < 1e-15);
        assert!((s.energy_regen_j + 6.0).abs() < 1e-14 && s.energy_motoring_j.abs() < 1e-15);
        assert!((s.peak_torque_nm - 2.0).abs() < 1e-15);
    }
}
