//! Study files (TOML): what to size, against which requirements, with which catalog.
//!
//! As for the catalog, reading is in two steps: the private `raw` module holds the file as
//! written (`#[serde(deny_unknown_fields)]`, units in key names, every number with its
//! position); [`Study::from_toml`] checks every value and builds the physics' plain data types.
//! All problems of a file are reported at once, each with its key, line and accepted range.

mod raw;
mod validate;

use std::path::{Path, PathBuf};

use crate::fan::{FanDuty, FanGeometry, FanLoad};
use crate::hydraulic::HydraulicScenario;
use crate::sim::RandomRoadSettings;
use crate::traction::{Gearbox, Requirements, Vehicle};

pub use validate::Problem;

/// Errors of the study layer.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// File path.
        path: String,
        /// Cause.
        source: std::io::Error,
    },
    /// The file is not UTF-8.
    #[error("{path}:{line}: not UTF-8 text: {source}")]
    NotUtf8 {
        /// File path.
        path: String,
        /// 1-based line of the first bad byte.
        line: usize,
        /// Cause (byte offset of the first bad byte).
        source: std::str::Utf8Error,
    },
    /// The file is not valid TOML or does not match the study format (unknown key, wrong
    /// type, missing key). The message from the TOML parser gives line and column.
    #[error("{path}: {message}")]
    Parse {
        /// File path.
        path: String,
        /// Parser message with line, column and a caret snippet.
        message: String,
    },
    /// Values out of range; every problem of the file is listed.
    #[error("{path}: {} invalid value(s):\n{}", problems.len(), problems.iter().map(|p| format!("  {path}:{p}")).collect::<Vec<_>>().join("\n"))]
    Invalid {
        /// File path.
        path: String,
        /// The problems, in file order.
        problems: Vec<Problem>,
    },
}

/// Which catalog motors a drive considers.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MotorSelection {
    /// Every catalog motor with the drive's role.
    ByRole,
    /// Every catalog motor, whatever its role.
    All,
    /// These ids, in this order.
    Ids(Vec<String>),
}

/// The traction drive part of a study.
#[derive(Debug, Clone)]
pub struct TractionStudy {
    /// Motors to consider.
    pub motors: MotorSelection,
    /// The chosen motor of the reference calculation (the paper's 250/500 Nm motor).
    pub reference_motor: Option<String>,
    /// Lowest and highest gear ratio a sweep or optimiser may choose.
    pub ratio_range: (f64, f64),
    /// Acceleration of the torque–speed demand curves (Fig. 2), m/s².
    pub demand_accel_m_s2: f64,
}

/// An abstract fan motor rating for eq. (10)–(11).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FanRating {
    /// Rated (continuous) motor torque M_rm, N·m.
    pub cont_torque_nm: f64,
    /// Corner speed n_s above which the motor runs in field weakening, rad/s.
    pub corner_speed_rad_s: f64,
}

/// How the fan's rotating inertia is given.
#[derive(Debug, Clone, PartialEq)]
pub enum FanInertia {
    /// A total value, kg·m².
    Total(f64),
    /// The geometry of eq. (9).
    Geometry(FanGeometry),
}

/// The fan drive part of a study.
#[derive(Debug, Clone)]
pub struct FanStudy {
    /// Shaft power at the rated speed (undamped), W.
    pub rated_power_w: f64,
    /// Rated fan speed, rad/s.
    pub rated_speed_rad_s: f64,
    /// Ventilation factors k₁, k₂ (eq. 5).
    pub load: FanLoad,
    /// Speed set-point, rad/s.
    pub set_point_rad_s: f64,
    /// Lowest set-point the sweeper needs, rad/s.
    pub required_speed_rad_s: f64,
    /// Rotating inertia.
    pub inertia: FanInertia,
    /// Damper duty cycle.
    pub duty: FanDuty,
    /// Abstract motor rating for eq. (10)–(11), if given.
    pub rating: Option<FanRating>,
    /// Motors to consider.
    pub motors: MotorSelection,
}

/// The electrohydraulic drive part of a study.
#[derive(Debug, Clone)]
pub struct HydraulicStudy {
    /// Rated speed of the main pump, rad/s.
    pub pump_speed_rad_s: f64,
    /// The consumer scenarios (at least one); a design must pass every one. The first is the
    /// reference scenario of the paper's calculation.
    pub scenarios: Vec<HydraulicScenario>,
    /// Motors to consider.
    pub motors: MotorSelection,
}

impl HydraulicStudy {
    /// The reference scenario (the first).
    pub fn reference_scenario(&self) -> &HydraulicScenario {
        &self.scenarios[0]
    }
}

/// The working shift.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shift {
    /// Length of a shift, h.
    pub hours: f64,
    /// Hours of it in the zero-emission (battery-only) city part, h (≤ `hours`).
    pub zero_emission_hours: f64,
}

/// The traction battery that stores the zero-emission energy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Battery {
    /// Pack-level specific energy, Wh/kg.
    pub specific_energy_wh_per_kg: f64,
    /// Usable depth of discharge, in (0, 1].
    pub usable_depth_of_discharge: f64,
}

/// Sweep settings.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSettings {
    /// The gear ratios of the traction sweep (from `gear_ratios`, or the gearbox range with
    /// `gear_ratio_step`), ascending.
    pub gear_ratios: Vec<f64>,
    /// Damper cycle periods to sweep, s.
    pub fan_periods_s: Vec<f64>,
    /// Fraction of the road profiles a traction design must pass.
    pub required_seed_fraction: f64,
    /// Fan set-points to sweep, rad/s.
    pub fan_set_points_rad_s: Vec<f64>,
    /// Damper open fractions to sweep.
    pub fan_open_fractions: Vec<f64>,
    /// Random road-grade profiles per traction design.
    pub road_profiles: u32,
    /// Base seed.
    pub seed: u64,
}

/// Where the traction mission's road comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum RoadSource {
    /// A seeded random profile (section 2.2, Table 2 by default); the seed is set per run.
    Random(RandomRoadSettings),
    /// A user profile CSV (`time_s, speed_kmh, grade_pct`), path resolved against the study.
    Csv(PathBuf),
}

/// Time-domain simulation settings.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationSettings {
    /// Dominant time constant of motor + inner current loop, s.
    pub current_loop_time_constant_s: f64,
    /// Crossover of the fan speed loop, rad/s.
    pub fan_speed_bandwidth_rad_s: f64,
    /// Crossover of the traction speed loop, rad/s.
    pub traction_speed_bandwidth_rad_s: f64,
    /// Fixed integration step override, s.
    pub step_s: Option<f64>,
    /// Damper periods after the fan start-up.
    pub fan_periods: u32,
    /// The traction mission's road.
    pub road: RoadSource,
}

/// A validated study. Every number is finite and in range; every physics type is built.
#[derive(Debug, Clone)]
pub struct Study {
    /// Study name.
    pub name: String,
    /// Free-text description.
    pub description: String,
    /// Catalog path, resolved against the study file's folder.
    pub catalog_path: PathBuf,
    /// Record the paper's published values beside the computed ones.
    pub compare_with_paper: bool,
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The nominal gearbox.
    pub gearbox: Gearbox,
    /// Traction requirements.
    pub requirements: Requirements,
    /// Traction drive.
    pub traction: TractionStudy,
    /// Fan drive.
    pub fan: FanStudy,
    /// Electrohydraulic drive.
    pub hydraulic: HydraulicStudy,
    /// Sweep settings.
    pub sweep: SweepSettings,
    /// Time-domain simulation settings.
    pub simulation: SimulationSettings,
    /// The working shift.
    pub shift: Shift,
    /// The battery.
    pub battery: Battery,
}

impl Study {
    /// Reads and validates the study at `path`; the catalog path is resolved against the
    /// study's folder.
    pub fn load(path: &Path) -> Result<Study, StudyError> {
        let shown = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| StudyError::Io {
            path: shown.clone(),
            source,
        })?;
        let text = std::str::from_utf8(&bytes).map_err(|source| StudyError::NotUtf8 {
            path: shown.clone(),
            line: bytes[..source.valid_up_to()]
                .iter()
                .filter(|&&b| b == b'\n')
                .count()
                + 1,
            source,
        })?;
        let base = path.parent().unwrap_or(Path::new(""));
        Study::from_toml(&shown, text, base)
    }

    /// Validates study text. `name` is used in messages; `base_dir` resolves the catalog path.
    pub fn from_toml(name: &str, text: &str, base_dir: &Path) -> Result<Study, StudyError> {
        let file: raw::StudyFile = toml::from_str(text).map_err(|e| StudyError::Parse {
            path: name.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        validate::study(file, text, base_dir).map_err(|problems| StudyError::Invalid {
            path: name.to_string(),
            problems,
        })
    }
}
