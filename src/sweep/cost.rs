//! The expected cost of evaluating a design, for the progress bar's estimate of the time left
//! and the length of the sweep's blocks ([`super::runner::BLOCK_MAX_COST_US`]), and nothing
//! else (no verdict, no file depends on it: the rows reach the sink in design order whatever
//! the blocks).
//!
//! The designs of a sweep differ in cost by four orders of magnitude: a traction row runs
//! every load-case mission and every phase of the route through the closed loop, a fan row
//! one damper duty, a pump row is algebraic. Counting designs, the first minutes (the
//! traction rows come first) predict a run many times longer than it is. Weighting each row
//! by its expected cost makes the estimate right from the start, up to one factor (the
//! machine's speed) that the elapsed time calibrates.

use crate::study::{DriveKind, DriveStudy, Shift};

/// Expected evaluation times of the kinds of work in a row, µs on one core. The defaults are
/// the per-design figures of `cargo bench --bench sweep -- evaluate` on the 2-core
/// development machine on 2026-12-21, after the fan's shared pieces and the propagator's
/// second pass (traction 21.7 ms for the default study's 16 one-hour missions and 5 route
/// phases; a fan design's 50 damper duties 0.424 ms, 8.5 µs a row; a pump row 3.7 µs); only
/// their ratios matter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExpectedCost {
    /// One closed-loop traction mission or route phase.
    pub mission_us: f64,
    /// One fan damper duty (a fan row), built from its design's shared pieces.
    pub fan_duty_us: f64,
    /// One duty-cycle drive's cycle: a closed-loop run with its thermal check and energy
    /// (not benchmarked; the figure of a fan row before the shared pieces, 0.33 ms, the same
    /// kind of work).
    pub duty_us: f64,
    /// An algebraic row (a pump).
    pub algebraic_us: f64,
}

impl Default for ExpectedCost {
    fn default() -> Self {
        ExpectedCost {
            mission_us: 21_700.0 / 21.0,
            fan_duty_us: 424.0 / 50.0,
            duty_us: 330.0,
            algebraic_us: 3.7,
        }
    }
}

impl ExpectedCost {
    /// The expected cost of one row of `drive`, µs (at least 1).
    pub fn of(&self, drive: &DriveStudy, shift: &Shift) -> u64 {
        let us = match &drive.kind {
            DriveKind::Traction(t) => {
                let runs = f64::from(t.road_profiles) + shift.phases.len() as f64;
                self.mission_us * runs
            }
            DriveKind::Fan(_) => self.fan_duty_us,
            DriveKind::Duty(_) => self.duty_us,
            DriveKind::Pump(_) => self.algebraic_us,
        };
        us.round().max(1.0) as u64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_traction_row_outweighs_a_fan_row_which_outweighs_a_pump_row() {
        let study = crate::study::Study::load(std::path::Path::new("studies/sweeper.toml"))
            .expect("the default study loads");
        let c = ExpectedCost::default();
        let cost = |k| {
            let d = study.first(k).expect("the sweeper has every kind but duty");
            c.of(&study.drives[d], &study.shift)
        };
        use crate::study::Kind;
        let (t, f, p) = (cost(Kind::Traction), cost(Kind::Fan), cost(Kind::Pump));
        assert!(t > 1000 * f && f > p && p >= 1, "{t} {f} {p}");
        // Traction: one mission's cost per load-case mission and per route phase.
        let DriveKind::Traction(tr) = &study.drives[study.first(Kind::Traction).unwrap()].kind
        else {
            unreachable!()
        };
        let runs = u64::from(tr.road_profiles) + study.shift.phases.len() as u64;
        assert_eq!(t, (c.mission_us * runs as f64).round() as u64);
    }
}
