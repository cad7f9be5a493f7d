//! The study file exactly as written: plain serde data, units in the key names, unknown keys
//! rejected. Numbers are [`Spanned`] so that a bad value can be reported with its line.

use serde::Deserialize;
use toml::Spanned;

/// A number with its position in the file.
pub type Num = Spanned<f64>;

/// The whole study file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// Study name (used for the default output folder `results/<name>/`).
    pub name: Spanned<String>,
    /// Free-text description.
    #[serde(default)]
    pub description: Option<String>,
    /// Path of the motor catalog CSV, relative to the study file.
    pub catalog: Spanned<String>,
    /// Print and record the paper's published values beside the computed ones.
    #[serde(default)]
    pub compare_with_paper: bool,
    /// Vehicle parameters (Table 1).
    pub vehicle: VehicleFile,
    /// Gearbox between traction motor and wheels.
    pub gearbox: GearboxFile,
    /// Traction requirements.
    pub requirements: RequirementsFile,
    /// Traction drive selection.
    #[serde(default)]
    pub traction: DriveFile,
    /// Centrifugal fan drive.
    pub fan: FanFile,
    /// Electrohydraulic drive.
    pub hydraulic: HydraulicFile,
    /// Sweep settings.
    #[serde(default)]
    pub sweep: SweepFile,
    /// Time-domain simulation settings.
    #[serde(default)]
    pub simulation: SimulationFile,
    /// The working shift.
    #[serde(default)]
    pub shift: Option<ShiftFile>,
    /// The battery that stores the zero-emission energy.
    #[serde(default)]
    pub battery: Option<BatteryFile>,
}

/// `[shift]`
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShiftFile {
    pub hours: Num,
    pub zero_emission_hours: Num,
}

/// `[battery]`
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatteryFile {
    pub specific_energy_wh_per_kg: Num,
    pub usable_depth_of_discharge: Num,
}

/// `[vehicle]`
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    pub mass_kg: Num,
    pub c_rr: Num,
    pub c_d: Num,
    pub frontal_area_m2: Num,
    pub air_density_kg_m3: Num,
    pub wheel_radius_m: Num,
    pub wheels_inertia_kgm2: Num,
    #[serde(default)]
    pub gravity_m_s2: Option<Num>,
}

/// `[gearbox]`
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearboxFile {
    /// The nominal (existing) ratio.
    pub ratio: Num,
    pub efficiency: Num,
    /// Lowest ratio a sweep or optimiser may choose (default: `ratio`).
    #[serde(default)]
    pub ratio_min: Option<Num>,
    /// Highest ratio a sweep or optimiser may choose (default: `ratio`).
    #[serde(default)]
    pub ratio_max: Option<Num>,
}

/// `[requirements]`
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RequirementsFile {
    pub grade_cont_pct: Num,
    pub grade_peak_pct: Num,
    pub cleaning_speed_kmh: Num,
    pub top_speed_kmh: Num,
    /// Acceleration of the torque–speed demand curves (Fig. 2).
    pub accel_m_s2: Num,
}

/// `[traction]`, `[fan]`'s and `[hydraulic]`'s motor selection.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveFile {
    /// Motor ids to consider; empty or absent: every catalog motor with this drive's role.
    #[serde(default)]
    pub motors: Option<Spanned<MotorsFile>>,
    /// The motor the paper (or the engineer) chose, for the reference calculations.
    #[serde(default)]
    pub reference_motor: Option<Spanned<String>>,
}

/// A drive's `motors`: the word `"all"` or `"role"`, or a list of catalog ids.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub enum MotorsFile {
    /// `"all"` (every catalog motor) or `"role"` (every motor with the drive's role).
    Keyword(String),
    /// Catalog ids.
    Ids(Vec<String>),
}

/// `[fan]`
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FanFile {
    pub rated_power_kw: Num,
    pub rated_speed_rpm: Num,
    pub damped_power_fraction: Num,
    /// Speed set-point of the fan (the paper's 3300 min⁻¹).
    pub set_point_rpm: Num,
    /// Lowest set-point the sweeper needs (default: `set_point_rpm`).
    #[serde(default)]
    pub required_speed_rpm: Option<Num>,
    /// Total rotating inertia; give this or `[fan.geometry]`, not both.
    #[serde(default)]
    pub inertia_kgm2: Option<Num>,
    #[serde(default)]
    pub geometry: Option<GeometryFile>,
    pub duty: FanDutyFile,
    /// An abstract motor rating for eq. (10)–(11) (the paper's 30 Nm example).
    #[serde(default)]
    pub rating: Option<FanRatingFile>,
    #[serde(default)]
    pub motors: Option<Spanned<MotorsFile>>,
}

/// `[fan.geometry]`
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryFile {
    pub motor_inertia_kgm2: Num,
    pub steel_density_kg_m3: Num,
    pub outer_radius_m: Num,
    pub sheet_thickness_m: Num,
    #[serde(default)]
    pub rings: Vec<RingFile>,
}

/// One entry of `[fan.geometry] rings`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RingFile {
    pub length_m: Num,
    pub inner_radius_m: Num,
}

/// `[fan.duty]`
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FanDutyFile {
    pub period_s: Num,
    pub open_fraction: Num,
    pub accel_torque_factor: Num,
    /// Fixed acceleration fraction (the paper's 2 %); absent: from eq. (8).
    #[serde(default)]
    pub accel_fraction: Option<Num>,
}

/// `[fan.rating]`
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FanRatingFile {
    pub cont_torque_nm: Num,
    pub corner_speed_rpm: Num,
}

/// `[hydraulic]`
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydraulicFile {
    /// Rated speed of the main hydraulic pump, at which the motor must deliver the power.
    pub pump_speed_rpm: Num,
    /// Common period of the intermittent consumers (the single scenario; absent when
    /// `[[hydraulic.scenarios]]` are given).
    #[serde(default)]
    pub period_s: Option<Num>,
    #[serde(default)]
    pub consumers: Vec<ConsumerFile>,
    /// Several named scenarios instead of the single one.
    #[serde(default)]
    pub scenarios: Vec<ScenarioFile>,
    #[serde(default)]
    pub motors: Option<Spanned<MotorsFile>>,
}

/// One `[[hydraulic.scenarios]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    pub name: Spanned<String>,
    pub period_s: Num,
    #[serde(default)]
    pub consumers: Vec<ConsumerFile>,
}

/// One `[[hydraulic.consumers]]`: either `power_kw` (continuous) or `pulses` (intermittent).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConsumerFile {
    pub name: Spanned<String>,
    #[serde(default)]
    pub power_kw: Option<Num>,
    #[serde(default)]
    pub pulses: Option<Vec<PulseFile>>,
}

/// One pulse of an intermittent consumer.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PulseFile {
    pub start_s: Num,
    pub duration_s: Num,
    pub power_kw: Num,
}

/// `[sweep]`
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Gear-ratio step of the traction sweep between `ratio_min` and `ratio_max`.
    #[serde(default)]
    pub gear_ratio_step: Option<Num>,
    /// An explicit list of gear ratios instead of the range with a step.
    #[serde(default)]
    pub gear_ratios: Option<Spanned<Vec<f64>>>,
    /// Damper cycle periods to sweep.
    #[serde(default)]
    pub fan_periods_s: Option<Spanned<Vec<f64>>>,
    /// Fraction of the road profiles (seeds) a traction design must pass (default 1: all).
    #[serde(default)]
    pub required_seed_fraction: Option<Num>,
    /// Fan speed set-points to sweep.
    #[serde(default)]
    pub fan_set_points_rpm: Option<Spanned<Vec<f64>>>,
    /// Damper open fractions to sweep.
    #[serde(default)]
    pub fan_open_fractions: Option<Spanned<Vec<f64>>>,
    /// Number of random road-grade profiles (seeds) per traction design.
    #[serde(default)]
    pub road_profiles: Option<Spanned<i64>>,
    /// Base seed of the random road-grade profiles.
    #[serde(default)]
    pub seed: Option<Spanned<i64>>,
}

/// `[simulation]`
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationFile {
    /// Dominant time constant of motor + inner current loop.
    #[serde(default)]
    pub current_loop_time_constant_s: Option<Num>,
    /// Crossover of the fan speed loop.
    #[serde(default)]
    pub fan_speed_bandwidth_rad_s: Option<Num>,
    /// Crossover of the traction speed loop.
    #[serde(default)]
    pub traction_speed_bandwidth_rad_s: Option<Num>,
    /// Fixed integration step (default: from the fastest time constant).
    #[serde(default)]
    pub step_s: Option<Num>,
    /// Damper periods simulated after the fan start-up.
    #[serde(default)]
    pub fan_periods: Option<Spanned<i64>>,
    /// The road profile of the traction mission.
    #[serde(default)]
    pub road: Option<RoadFile>,
}

/// `[simulation.road]`
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadFile {
    #[serde(default)]
    pub mission_s: Option<Num>,
    #[serde(default)]
    pub change_interval_s: Option<Num>,
    #[serde(default)]
    pub max_rate_pct_s: Option<Num>,
    /// Speed reference of the random profile (default: the cleaning speed).
    #[serde(default)]
    pub speed_kmh: Option<Num>,
    /// A user profile (`time_s, speed_kmh, grade_pct`) instead of the random one, relative to
    /// the study file.
    #[serde(default)]
    pub profile_csv: Option<Spanned<String>>,
    /// Grade bands of the random profile (default: Table 2 of the paper).
    #[serde(default)]
    pub bands: Option<Vec<BandFile>>,
}

/// One grade band of `[simulation.road] bands`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BandFile {
    pub lo_pct: Num,
    pub hi_pct: Num,
    pub time_fraction: Num,
}
