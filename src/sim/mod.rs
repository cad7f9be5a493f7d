//! Time-domain simulation engine: one-step integration over a small fixed-size state,
//! piecewise load cycles whose switching instants are step boundaries, PI speed control with
//! anti-windup, a first-order current-loop lag, constant-memory accumulators, random and
//! user road-grade profiles, and the closed-loop fan and traction drives.
//!
//! Layout:
//!
//! - [`integrator`]: the [`Integrator`] trait, classical [`Rk4`] (fixed step), explicit
//!   [`Euler`] (a low-order reference for tests), [`DormandPrince45`] (embedded error
//!   estimate, for adaptive steps to a [`Tolerance`]) and [`Ros34Pw2`] (linearly implicit,
//!   L-stable, adaptive: for loops whose current-loop lag is stiff against the rest);
//! - [`engine`]: the [`System`] and [`LoadCycle`] traits and the driver [`integrate`], which
//!   shortens steps so that every breakpoint of the load cycle is a step boundary, and ends
//!   steps at the events of hybrid systems (a mode chosen per step, switching functions
//!   located by root finding);
//! - [`control`]: [`PiController`] (back-calculation anti-windup, switchable), [`FirstOrderLag`],
//!   the symmetric-optimum tuning rule [`PiGains::symmetric_optimum`];
//! - [`accumulators`]: peak / RMS torque, time above the continuous torque, speed error,
//!   shaft energy and time at the limit, integrated with Simpson's rule per step;
//! - [`road_profile`]: the paper's Table 2 random grade profile and user profiles (grade
//!   linear or held between points, [`GradeRule`]);
//! - [`cycle_file`]: cycle files in the field's formats (time- and distance-based CSV,
//!   VECTO `.vdri`), distance-based ones driven into a time-based [`RoadProfile`];
//! - [`fan_loop`]: the closed-loop fan drive, eq. (7) with k switching per the damper duty;
//! - [`traction_loop`]: the closed-loop traction drive, eq. (1)–(2) over a [`RoadProfile`]
//!   with regeneration and friction brakes (state `[v, T, z]`), and its sliding motion at
//!   the envelope's top speed.
//!
//! *Default step-size rule.* `h = τ_min / 5` ([`default_step_s`]), where τ_min is the fastest
//! time constant of the closed loop (the current-loop lag τ, the inverse speed-loop crossover
//! and the anti-windup tracking time; see [`FanLoopParams::fastest_time_constant_s`] and
//! [`TractionLoopParams::fastest_time_constant_s`]). Every run accepts an explicit step
//! instead, or adaptive steps, for which h is the first step tried. Explicit methods stay
//! bounded by stability (h ≲ 3τ): on the paper's fan duty adaptive [`DormandPrince45`] takes
//! ~25× fewer steps than RK4 at τ/5 (with few, long steady phases that is enough). The
//! traction mission changes grade every 5 s for an hour, so there the default is
//! [`Ros34Pw2`] adaptive to [`TRACTION_TOLERANCE`]: L-stable, its step follows the slow
//! modes only (~9.5 k steps per hour instead of ~73 k for Dormand–Prince and 1.8 M for RK4 at
//! τ/5), with the same statistics to 0.1 % of a 1 ms RK4 run (tested).

pub mod accumulators;
pub mod control;
pub mod cycle_file;
pub mod engine;
pub mod fan_loop;
pub mod integrator;
pub mod road_profile;
pub mod traction_loop;

pub use accumulators::{AccumulatorSettings, Accumulators, OutputSample, RunSummary};
pub use control::{FirstOrderLag, PiController, PiGains};
pub use cycle_file::{AuxPower, CycleFile, CycleFormat, DistanceSettings};
pub use engine::{
    IntegrationStats, LoadCycle, PieceCursor, RunSpan, StepSample, System, Tolerance, integrate,
};
pub use fan_loop::{
    DamperSchedule, FanInput, FanLoopParams, FanPart, FanPieces, FanRun, FanRunOptions,
    FanTraceRow, FanTransient, TorqueLimit, TransientKind, run_fan, run_fan_with, write_trace_csv,
};
pub use integrator::{DormandPrince45, Euler, Integrator, Rk4, Ros34Pw2, StepResult};
pub use road_profile::{
    GradeBand, GradeRule, RandomRoadSettings, RoadPoint, RoadProfile, Slot, table2_bands,
};
pub use traction_loop::{
    DEFAULT_SETTLE_S, TRACTION_TOLERANCE, TractionEnergy, TractionLoopParams, TractionLoopSettings,
    TractionRun, TractionRunOptions, TractionTraceRow, run_traction, run_traction_with,
    write_traction_trace_csv,
};

/// Ratio between the fastest time constant and the default step: `h = τ_min / 5`.
pub const STEPS_PER_FASTEST_TIME_CONSTANT: f64 = 5.0;

/// Writes serialisable rows as CSV with a header row (the field names, units in them), every
/// number in the result files' format ([`crate::numfmt::fmt_cell`]; `time_s` to 10 µs).
pub(crate) fn write_rows_csv<T: serde::Serialize, W: std::io::Write>(
    rows: &[T],
    writer: W,
) -> Result<(), SimError> {
    let mut raw = csv::Writer::from_writer(Vec::new());
    for r in rows {
        raw.serialize(r).map_err(SimError::Write)?;
    }
    let bytes = raw
        .into_inner()
        .map_err(|e| SimError::Write(csv::Error::from(e.into_error())))?;
    let mut rdr = csv::Reader::from_reader(bytes.as_slice());
    let header = rdr.headers().map_err(SimError::Write)?.clone();
    let mut w = csv::Writer::from_writer(writer);
    if !header.is_empty() {
        w.write_record(&header).map_err(SimError::Write)?;
    }
    for rec in rdr.records() {
        let rec = rec.map_err(SimError::Write)?;
        let cells =
            (rec.iter().zip(&header)).map(|(c, name)| crate::numfmt::fmt_cell(c, name == "time_s"));
        w.write_record(cells).map_err(SimError::Write)?;
    }
    w.flush()
        .map_err(|e| SimError::Write(csv::Error::from(e)))?;
    Ok(())
}

/// The default fixed step for a loop whose fastest time constant is `fastest_time_constant_s`:
/// `h = τ_min / 5`, s.
///
/// *Why 5.* Classical RK4 is stable for h·|λ| < 2.78 and its local error on a mode e^(−t/τ)
/// at h = τ/5 is about (h/τ)⁵/120 ≈ 3·10⁻⁶ per step; the accuracy test in `tests/sim_fan.rs`
/// checks that this keeps peak torque, RMS torque and energy within 0.1 % of a 1 ms run.
pub fn default_step_s(fastest_time_constant_s: f64) -> f64 {
    fastest_time_constant_s / STEPS_PER_FASTEST_TIME_CONSTANT
}

/// One rejected row of a CSV profile.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvRowError {
    /// 1-based physical line in the file (csv `Position::line()`).
    pub line: u64,
    /// Column name (header), or `"(record)"` when the whole row is malformed.
    pub column: String,
    /// The offending text as found in the file.
    pub value: String,
    /// What is accepted in that column.
    pub accepted: &'static str,
}

impl std::fmt::Display for CsvRowError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "line {}: column `{}` = {:?}: expected {}",
            self.line, self.column, self.value, self.accepted
        )
    }
}

fn join_rows(rows: &[CsvRowError]) -> String {
    rows.iter()
        .map(|r| r.to_string())
        .collect::<Vec<_>>()
        .join("; ")
}

/// Errors of the simulation layer.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// A parameter is outside the range the model accepts.
    #[error("{quantity} = {value} is out of range: expected {accepted}")]
    Invalid {
        /// Which parameter (with its unit).
        quantity: String,
        /// The bad value.
        value: f64,
        /// What is accepted.
        accepted: &'static str,
    },
    /// The requested operating point cannot be reached (e.g. the torque limit cannot overcome
    /// the fan load at the set-point).
    #[error("{0}")]
    Unreachable(String),
    /// The state became non-finite (NaN or ±∞) during integration.
    #[error("the state became non-finite at t = {time_s} s (step {step_s} s too large?)")]
    Diverged {
        /// Time of the first non-finite state, s.
        time_s: f64,
        /// Step in use, s.
        step_s: f64,
    },
    /// A CSV profile could not be opened or read at all.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// File name.
        file: String,
        /// The underlying error.
        #[source]
        source: csv::Error,
    },
    /// A CSV profile has bad rows; all of them are listed.
    #[error("{file}: {} bad row(s): {}", rows.len(), join_rows(rows))]
    BadRows {
        /// File name.
        file: String,
        /// Every rejected row.
        rows: Vec<CsvRowError>,
    },
    /// Writing a trace failed.
    #[error("cannot write trace: {0}")]
    Write(#[source] csv::Error),
}

impl From<crate::PhysicsError> for SimError {
    /// A physics-layer error met while setting up a run: `Invalid` and `Unreachable` keep
    /// their meaning; a numeric-solver failure becomes `Unreachable` with its message.
    fn from(e: crate::PhysicsError) -> Self {
        match e {
            crate::PhysicsError::Invalid {
                quantity,
                value,
                accepted,
            } => SimError::Invalid {
                quantity,
                value,
                accepted,
            },
            other => SimError::Unreachable(other.to_string()),
        }
    }
}

impl SimError {
    /// Shorthand for [`SimError::Invalid`].
    pub fn invalid(quantity: impl Into<String>, value: f64, accepted: &'static str) -> Self {
        SimError::Invalid {
            quantity: quantity.into(),
            value,
            accepted,
        }
    }
}

crate::valid::into_invalid_variant!(SimError);
