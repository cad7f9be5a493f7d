//! From the raw study file to the validated [`Study`]: range checks with key and line.

use std::fmt;
use std::path::Path;

use toml::Spanned;

use super::raw::{self, Num};
use super::{
    Battery, FanInertia, FanRating, FanStudy, HydraulicStudy, MotorSelection, RoadSource, Shift,
    SimulationSettings, Study, SweepSettings, TractionStudy,
};
use crate::fan::{FanDuty, FanGeometry, FanLoad, Ring};
use crate::hydraulic::{Consumer, ConsumerLoad, HydraulicScenario, Pulse};
use crate::sim::{GradeBand, RandomRoadSettings};
use crate::traction::{Gearbox, Requirements, Vehicle};
use crate::units::{
    STANDARD_GRAVITY_M_S2, grade_pct_to_rad, kmh_to_m_s, kw_to_w, m_s_to_kmh, rpm_to_rad_s,
};

/// One bad value of a study file.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// 1-based line of the value.
    pub line: usize,
    /// 1-based column of the value.
    pub column: usize,
    /// Dotted key, e.g. `fan.duty.open_fraction`.
    pub key: String,
    /// The bad value as written (empty for a problem of a whole table).
    pub value: String,
    /// What is accepted.
    pub accepted: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.value.is_empty() {
            write!(
                f,
                "{}:{}: key `{}`: {}",
                self.line, self.column, self.key, self.accepted
            )
        } else {
            write!(
                f,
                "{}:{}: key `{}`: value {} is out of range: expected {}",
                self.line, self.column, self.key, self.value, self.accepted
            )
        }
    }
}

/// Accepted ranges of numbers.
#[derive(Debug, Clone, Copy)]
enum Range {
    Positive,
    NonNegative,
    /// [0, 1]
    Fraction,
    /// (0, 1]
    PositiveFraction,
    /// [lo, hi]
    Between(f64, f64),
    /// (lo, hi]
    AboveUpTo(f64, f64),
}

impl Range {
    fn accepts(self, v: f64) -> bool {
        v.is_finite()
            && match self {
                Range::Positive => v > 0.0,
                Range::NonNegative => v >= 0.0,
                Range::Fraction => (0.0..=1.0).contains(&v),
                Range::PositiveFraction => v > 0.0 && v <= 1.0,
                Range::Between(lo, hi) => (lo..=hi).contains(&v),
                Range::AboveUpTo(lo, hi) => v > lo && v <= hi,
            }
    }

    fn describe(self) -> String {
        match self {
            Range::Positive => "a finite number > 0".into(),
            Range::NonNegative => "a finite number >= 0".into(),
            Range::Fraction => "a number in [0, 1]".into(),
            Range::PositiveFraction => "a number in (0, 1]".into(),
            Range::Between(lo, hi) => format!("a number in [{lo}, {hi}]"),
            Range::AboveUpTo(lo, hi) => format!("a number in ({lo}, {hi}]"),
        }
    }
}

struct Checker<'a> {
    text: &'a str,
    problems: Vec<Problem>,
}

impl<'a> Checker<'a> {
    fn position(&self, offset: usize) -> (usize, usize) {
        let before = &self.text[..offset.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        (line, column)
    }

    fn push(&mut self, span: std::ops::Range<usize>, key: &str, value: String, accepted: String) {
        let (line, column) = self.position(span.start);
        self.problems.push(Problem {
            line,
            column,
            key: key.to_string(),
            value,
            accepted,
        });
    }

    /// The value if it is in `range`; otherwise records a problem and returns NaN (never used:
    /// validation fails as a whole when any problem is recorded).
    fn num(&mut self, key: &str, n: &Num, range: Range) -> f64 {
        let v = *n.get_ref();
        if range.accepts(v) {
            v
        } else {
            self.push(n.span(), key, format!("{v}"), range.describe());
            f64::NAN
        }
    }

    /// As [`Checker::num`], then converted to SI by `to_si`; the conversion must neither
    /// overflow (`1e308` kW) nor round a non-zero value to zero (`5e-324` min⁻¹).
    fn num_si(&mut self, key: &str, n: &Num, range: Range, to_si: fn(f64) -> f64) -> f64 {
        let v = self.num(key, n, range);
        if v.is_nan() {
            return v;
        }
        let si = to_si(v);
        if !(si.is_finite() && (si > 0.0 || v <= 0.0)) {
            self.push(
                n.span(),
                key,
                format!("{v}"),
                format!(
                    "{} that stays finite and non-zero in SI units (here {si:e})",
                    range.describe()
                ),
            );
            return f64::NAN;
        }
        si
    }

    fn opt(&mut self, key: &str, n: &Option<Num>, range: Range, default: f64) -> f64 {
        match n {
            Some(n) => self.num(key, n, range),
            None => default,
        }
    }

    /// Records a cross-field problem at `n`'s position.
    fn relation(&mut self, key: &str, n: &Num, accepted: String) {
        self.push(n.span(), key, format!("{}", n.get_ref()), accepted);
    }

    fn selection(&mut self, key: &str, m: &Option<Spanned<raw::MotorsFile>>) -> MotorSelection {
        let Some(m) = m else {
            return MotorSelection::ByRole;
        };
        match m.get_ref() {
            raw::MotorsFile::Keyword(w) if w == "role" => MotorSelection::ByRole,
            raw::MotorsFile::Keyword(w) if w == "all" => MotorSelection::All,
            raw::MotorsFile::Keyword(w) => {
                self.push(
                    m.span(),
                    key,
                    format!("{w:?}"),
                    "\"all\", \"role\" or a list of catalog motor ids".into(),
                );
                MotorSelection::ByRole
            }
            raw::MotorsFile::Ids(list) if list.is_empty() => MotorSelection::ByRole,
            raw::MotorsFile::Ids(list) => {
                let mut seen = std::collections::BTreeSet::new();
                for id in list {
                    if id.trim().is_empty() || !seen.insert(id.as_str()) {
                        self.push(
                            m.span(),
                            key,
                            format!("{id:?}"),
                            "a list of distinct, non-empty catalog motor ids".into(),
                        );
                    }
                }
                MotorSelection::Ids(list.clone())
            }
        }
    }
}

pub(super) fn study(
    file: raw::StudyFile,
    text: &str,
    base_dir: &Path,
) -> Result<Study, Vec<Problem>> {
    let mut c = Checker {
        text,
        problems: Vec::new(),
    };

    let name = file.name.get_ref().trim().to_string();
    let name_ok = !name.is_empty()
        && name
            .chars()
            .all(|ch| ch.is_ascii_alphanumeric() || matches!(ch, '-' | '_' | '.'));
    if !name_ok {
        c.push(
            file.name.span(),
            "name",
            format!("{:?}", file.name.get_ref()),
            "a non-empty name of letters, digits, '-', '_' or '.' (it names the output folder)"
                .into(),
        );
    }
    if file.catalog.get_ref().trim().is_empty() {
        c.push(
            file.catalog.span(),
            "catalog",
            "\"\"".into(),
            "the path of the motor catalog CSV, relative to the study file".into(),
        );
    }

    let v = &file.vehicle;
    let vehicle = Vehicle {
        mass_kg: c.num("vehicle.mass_kg", &v.mass_kg, Range::Positive),
        c_rr: c.num("vehicle.c_rr", &v.c_rr, Range::Between(0.0, 0.3)),
        c_d: c.num("vehicle.c_d", &v.c_d, Range::Between(0.0, 3.0)),
        frontal_area_m2: c.num(
            "vehicle.frontal_area_m2",
            &v.frontal_area_m2,
            Range::NonNegative,
        ),
        air_density_kg_m3: c.num(
            "vehicle.air_density_kg_m3",
            &v.air_density_kg_m3,
            Range::NonNegative,
        ),
        wheel_radius_m: c.num("vehicle.wheel_radius_m", &v.wheel_radius_m, Range::Positive),
        wheels_inertia_kgm2: c.num(
            "vehicle.wheels_inertia_kgm2",
            &v.wheels_inertia_kgm2,
            Range::NonNegative,
        ),
        gravity_m_s2: c.opt(
            "vehicle.gravity_m_s2",
            &v.gravity_m_s2,
            Range::Positive,
            STANDARD_GRAVITY_M_S2,
        ),
    };

    let g = &file.gearbox;
    let ratio = c.num("gearbox.ratio", &g.ratio, Range::Positive);
    let gearbox = Gearbox {
        ratio,
        efficiency: c.num("gearbox.efficiency", &g.efficiency, Range::PositiveFraction),
    };
    let ratio_min = c.opt("gearbox.ratio_min", &g.ratio_min, Range::Positive, ratio);
    let ratio_max = c.opt("gearbox.ratio_max", &g.ratio_max, Range::Positive, ratio);
    if ratio_min > ratio
        && let Some(n) = &g.ratio_min
    {
        c.relation(
            "gearbox.ratio_min",
            n,
            format!("a ratio <= gearbox.ratio = {ratio}"),
        );
    }
    if ratio_max < ratio
        && let Some(n) = &g.ratio_max
    {
        c.relation(
            "gearbox.ratio_max",
            n,
            format!("a ratio >= gearbox.ratio = {ratio}"),
        );
    }

    let r = &file.requirements;
    let grade_cont_pct = c.num(
        "requirements.grade_cont_pct",
        &r.grade_cont_pct,
        Range::Between(0.0, 100.0),
    );
    let grade_peak_pct = c.num(
        "requirements.grade_peak_pct",
        &r.grade_peak_pct,
        Range::Between(0.0, 100.0),
    );
    if grade_peak_pct < grade_cont_pct {
        c.relation(
            "requirements.grade_peak_pct",
            &r.grade_peak_pct,
            format!("a grade >= requirements.grade_cont_pct = {grade_cont_pct}"),
        );
    }
    let requirements = Requirements {
        cont_grade_rad: grade_pct_to_rad(grade_cont_pct),
        peak_grade_rad: grade_pct_to_rad(grade_peak_pct),
        cleaning_speed_m_s: c.num_si(
            "requirements.cleaning_speed_kmh",
            &r.cleaning_speed_kmh,
            Range::Positive,
            kmh_to_m_s,
        ),
        top_speed_m_s: c.num_si(
            "requirements.top_speed_kmh",
            &r.top_speed_kmh,
            Range::Positive,
            kmh_to_m_s,
        ),
    };
    let traction = TractionStudy {
        motors: c.selection("traction.motors", &file.traction.motors),
        reference_motor: file
            .traction
            .reference_motor
            .as_ref()
            .map(|s| s.get_ref().clone()),
        ratio_range: (ratio_min, ratio_max),
        demand_accel_m_s2: c.num("requirements.accel_m_s2", &r.accel_m_s2, Range::NonNegative),
    };

    let fan = fan(&mut c, &file.fan);
    let hydraulic = hydraulic(&mut c, &file.hydraulic);
    let sweep = sweep(&mut c, &file.sweep, &fan, traction.ratio_range);
    let (shift, battery) = shift_and_battery(&mut c, &file.shift, &file.battery);
    let simulation = simulation(&mut c, &file.simulation, &requirements, &sweep, base_dir);

    if !c.problems.is_empty() {
        return Err(c.problems);
    }
    Ok(Study {
        name,
        description: file.description.unwrap_or_default(),
        catalog_path: base_dir.join(file.catalog.get_ref()),
        compare_with_paper: file.compare_with_paper,
        vehicle,
        gearbox,
        requirements,
        traction,
        fan,
        hydraulic,
        sweep,
        simulation,
        shift,
        battery,
    })
}

/// Most gear ratios a sweep may have.
const MAX_GEAR_RATIOS: usize = 100_000;
/// Most grade changes a random road profile may have (mission_s / change_interval_s).
const MAX_ROAD_CHANGES: f64 = 1.0e6;

/// Defaults when the study has no `[shift]` / `[battery]` (documented in the README).
const DEFAULT_SHIFT: Shift = Shift {
    hours: 8.0,
    zero_emission_hours: 4.0,
};
const DEFAULT_BATTERY: Battery = Battery {
    specific_energy_wh_per_kg: 140.0,
    usable_depth_of_discharge: 0.8,
};

fn shift_and_battery(
    c: &mut Checker<'_>,
    s: &Option<raw::ShiftFile>,
    b: &Option<raw::BatteryFile>,
) -> (Shift, Battery) {
    let shift = match s {
        None => DEFAULT_SHIFT,
        Some(s) => {
            let hours = c.num("shift.hours", &s.hours, Range::Between(0.01, 24.0));
            let ze = c.num(
                "shift.zero_emission_hours",
                &s.zero_emission_hours,
                Range::Between(0.0, 24.0),
            );
            if ze > hours {
                c.relation(
                    "shift.zero_emission_hours",
                    &s.zero_emission_hours,
                    format!("at most shift.hours = {hours}"),
                );
            }
            Shift {
                hours,
                zero_emission_hours: ze,
            }
        }
    };
    let battery = match b {
        None => DEFAULT_BATTERY,
        Some(b) => Battery {
            specific_energy_wh_per_kg: c.num(
                "battery.specific_energy_wh_per_kg",
                &b.specific_energy_wh_per_kg,
                Range::Between(1.0, 2000.0),
            ),
            usable_depth_of_discharge: c.num(
                "battery.usable_depth_of_discharge",
                &b.usable_depth_of_discharge,
                Range::PositiveFraction,
            ),
        },
    };
    (shift, battery)
}

fn fan(c: &mut Checker<'_>, f: &raw::FanFile) -> FanStudy {
    let rated_power_w = c.num_si(
        "fan.rated_power_kw",
        &f.rated_power_kw,
        Range::Positive,
        kw_to_w,
    );
    let rated_speed_rad_s = c.num_si(
        "fan.rated_speed_rpm",
        &f.rated_speed_rpm,
        Range::Positive,
        rpm_to_rad_s,
    );
    let damped = c.num(
        "fan.damped_power_fraction",
        &f.damped_power_fraction,
        Range::PositiveFraction,
    );
    // Eq. (5); with range-checked inputs this fails only if k = P/ω³ overflows or vanishes.
    let load = FanLoad::from_rated(rated_power_w, rated_speed_rad_s, damped)
        .and_then(|load| load.validate().map(|()| load))
        .unwrap_or(FanLoad {
            k_open: f64::NAN,
            k_damped: f64::NAN,
        });
    if load.k_open.is_nan() && !(rated_power_w.is_nan() || rated_speed_rad_s.is_nan()) {
        c.relation(
            "fan.rated_power_kw",
            &f.rated_power_kw,
            format!(
                "a rated power and speed whose ventilation factor P/ω³ is finite and > 0 \
                 (here {:e})",
                rated_power_w / rated_speed_rad_s.powi(3)
            ),
        );
    }
    let set_point_rad_s = c.num_si(
        "fan.set_point_rpm",
        &f.set_point_rpm,
        Range::Positive,
        rpm_to_rad_s,
    );
    let required_speed_rad_s = match &f.required_speed_rpm {
        Some(n) => c.num_si("fan.required_speed_rpm", n, Range::Positive, rpm_to_rad_s),
        None => set_point_rad_s,
    };

    let inertia = match (&f.inertia_kgm2, &f.geometry) {
        (Some(j), None) => FanInertia::Total(c.num("fan.inertia_kgm2", j, Range::Positive)),
        (None, Some(g)) => FanInertia::Geometry(geometry(c, g)),
        (Some(j), Some(_)) => {
            c.relation(
                "fan.inertia_kgm2",
                j,
                "either fan.inertia_kgm2 or [fan.geometry], not both".into(),
            );
            FanInertia::Total(f64::NAN)
        }
        (None, None) => {
            c.relation(
                "fan.rated_power_kw",
                &f.rated_power_kw,
                "[fan] to give either inertia_kgm2 or a [fan.geometry] table".into(),
            );
            FanInertia::Total(f64::NAN)
        }
    };

    let d = &f.duty;
    let open_fraction = c.num("fan.duty.open_fraction", &d.open_fraction, Range::Fraction);
    let accel_fraction = d
        .accel_fraction
        .as_ref()
        .map(|n| c.num("fan.duty.accel_fraction", n, Range::Fraction));
    if let (Some(a), Some(n)) = (accel_fraction, &d.accel_fraction)
        && a + open_fraction > 1.0
    {
        c.relation(
            "fan.duty.accel_fraction",
            n,
            format!("accel_fraction + open_fraction ({open_fraction}) <= 1"),
        );
    }
    let duty = FanDuty {
        period_s: c.num("fan.duty.period_s", &d.period_s, Range::Positive),
        open_fraction,
        accel_torque_factor: c.num(
            "fan.duty.accel_torque_factor",
            &d.accel_torque_factor,
            // > 1, as FanDuty::validate requires: at 1 the set-point is never reached (eq. 8).
            Range::AboveUpTo(1.0, 100.0),
        ),
        accel_fraction,
    };
    let rating = f.rating.as_ref().map(|r| FanRating {
        cont_torque_nm: c.num(
            "fan.rating.cont_torque_nm",
            &r.cont_torque_nm,
            Range::Positive,
        ),
        corner_speed_rad_s: c.num_si(
            "fan.rating.corner_speed_rpm",
            &r.corner_speed_rpm,
            Range::Positive,
            rpm_to_rad_s,
        ),
    });
    FanStudy {
        rated_power_w,
        rated_speed_rad_s,
        load,
        set_point_rad_s,
        required_speed_rad_s,
        inertia,
        duty,
        rating,
        motors: c.selection("fan.motors", &f.motors),
    }
}

fn geometry(c: &mut Checker<'_>, g: &raw::GeometryFile) -> FanGeometry {
    let outer_radius_m = c.num(
        "fan.geometry.outer_radius_m",
        &g.outer_radius_m,
        Range::Positive,
    );
    let rings = g
        .rings
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let key = format!("fan.geometry.rings[{i}].inner_radius_m");
            let inner = c.num(&key, &r.inner_radius_m, Range::NonNegative);
            if inner >= outer_radius_m {
                c.relation(
                    &key,
                    &r.inner_radius_m,
                    format!("an inner radius < fan.geometry.outer_radius_m = {outer_radius_m}"),
                );
            }
            Ring {
                length_m: c.num(
                    &format!("fan.geometry.rings[{i}].length_m"),
                    &r.length_m,
                    Range::Positive,
                ),
                inner_radius_m: inner,
            }
        })
        .collect();
    FanGeometry {
        motor_inertia_kgm2: c.num(
            "fan.geometry.motor_inertia_kgm2",
            &g.motor_inertia_kgm2,
            Range::NonNegative,
        ),
        steel_density_kg_m3: c.num(
            "fan.geometry.steel_density_kg_m3",
            &g.steel_density_kg_m3,
            Range::Positive,
        ),
        outer_radius_m,
        sheet_thickness_m: c.num(
            "fan.geometry.sheet_thickness_m",
            &g.sheet_thickness_m,
            Range::NonNegative,
        ),
        rings,
    }
}

fn scenario(
    c: &mut Checker<'_>,
    prefix: &str,
    name: &str,
    period: &Num,
    consumers: &[raw::ConsumerFile],
) -> HydraulicScenario {
    let period_s = c.num(&format!("{prefix}.period_s"), period, Range::Positive);
    let consumers = consumers
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let key = format!("{prefix}.consumers[{i}]");
            if f.name.get_ref().trim().is_empty() {
                c.push(
                    f.name.span(),
                    &format!("{key}.name"),
                    "\"\"".into(),
                    "a non-empty consumer name".into(),
                );
            }
            let load = match (&f.power_kw, &f.pulses) {
                (Some(p), None) => ConsumerLoad::Continuous {
                    power_w: c.num_si(&format!("{key}.power_kw"), p, Range::NonNegative, kw_to_w),
                },
                (None, Some(pulses)) => ConsumerLoad::Intermittent {
                    pulses: pulses
                        .iter()
                        .enumerate()
                        .map(|(j, p)| {
                            let pk = format!("{key}.pulses[{j}]");
                            let start_s =
                                c.num(&format!("{pk}.start_s"), &p.start_s, Range::NonNegative);
                            let duration_s =
                                c.num(&format!("{pk}.duration_s"), &p.duration_s, Range::Positive);
                            if start_s + duration_s > period_s {
                                c.relation(
                                    &format!("{pk}.duration_s"),
                                    &p.duration_s,
                                    format!(
                                        "start_s + duration_s <= {prefix}.period_s = {period_s}"
                                    ),
                                );
                            }
                            Pulse {
                                start_s,
                                duration_s,
                                power_w: c.num_si(
                                    &format!("{pk}.power_kw"),
                                    &p.power_kw,
                                    Range::NonNegative,
                                    kw_to_w,
                                ),
                            }
                        })
                        .collect(),
                },
                _ => {
                    c.push(
                        f.name.span(),
                        &key,
                        format!("{:?}", f.name.get_ref()),
                        "exactly one of power_kw (continuous) or pulses (intermittent)".into(),
                    );
                    ConsumerLoad::Continuous { power_w: f64::NAN }
                }
            };
            Consumer {
                name: f.name.get_ref().clone(),
                load,
            }
        })
        .collect();
    let scenario = HydraulicScenario {
        name: name.to_string(),
        period_s,
        consumers,
    };
    // Overlapping pulses of one consumer and similar cross-checks live with the physics.
    if c.problems.is_empty()
        && let Err(e) = scenario.validate()
    {
        c.push(
            period.span(),
            &format!("{prefix}.consumers"),
            String::new(),
            format!("inconsistent consumer set: {e}"),
        );
    }
    scenario
}

fn hydraulic(c: &mut Checker<'_>, h: &raw::HydraulicFile) -> HydraulicStudy {
    let mut scenarios = Vec::new();
    match (&h.period_s, h.scenarios.is_empty()) {
        (Some(period), true) => {
            scenarios.push(scenario(c, "hydraulic", "default", period, &h.consumers));
        }
        (None, false) if h.consumers.is_empty() => {
            let mut names = std::collections::BTreeSet::new();
            for (k, f) in h.scenarios.iter().enumerate() {
                let prefix = format!("hydraulic.scenarios[{k}]");
                let name = f.name.get_ref().trim();
                if name.is_empty() || !names.insert(name.to_string()) {
                    c.push(
                        f.name.span(),
                        &format!("{prefix}.name"),
                        format!("{:?}", f.name.get_ref()),
                        "a non-empty scenario name, distinct from the others".into(),
                    );
                }
                scenarios.push(scenario(c, &prefix, name, &f.period_s, &f.consumers));
            }
        }
        _ => {
            c.relation(
                "hydraulic.pump_speed_rpm",
                &h.pump_speed_rpm,
                "[hydraulic] to give either period_s with [[hydraulic.consumers]] (one scenario) \
                 or [[hydraulic.scenarios]], not both and not neither"
                    .into(),
            );
        }
    }
    HydraulicStudy {
        pump_speed_rad_s: c.num_si(
            "hydraulic.pump_speed_rpm",
            &h.pump_speed_rpm,
            Range::Positive,
            rpm_to_rad_s,
        ),
        scenarios,
        motors: c.selection("hydraulic.motors", &h.motors),
    }
}

fn list(c: &mut Checker<'_>, key: &str, l: &Spanned<Vec<f64>>, range: Range) -> Vec<f64> {
    if l.get_ref().is_empty() {
        c.push(l.span(), key, "[]".into(), "a non-empty list".into());
    }
    for &v in l.get_ref() {
        if !range.accepts(v) {
            c.push(
                l.span(),
                key,
                format!("{v}"),
                format!("every entry {}", range.describe()),
            );
        }
    }
    l.get_ref().clone()
}

fn sweep(
    c: &mut Checker<'_>,
    s: &raw::SweepFile,
    fan: &FanStudy,
    ratio_range: (f64, f64),
) -> SweepSettings {
    let road_profiles = match &s.road_profiles {
        Some(n) if (1..=100_000).contains(n.get_ref()) => *n.get_ref() as u32,
        Some(n) => {
            c.push(
                n.span(),
                "sweep.road_profiles",
                n.get_ref().to_string(),
                "an integer in [1, 100000]".into(),
            );
            1
        }
        None => 1,
    };
    let seed = match &s.seed {
        Some(n) if *n.get_ref() >= 0 => *n.get_ref() as u64,
        Some(n) => {
            c.push(
                n.span(),
                "sweep.seed",
                n.get_ref().to_string(),
                "an integer >= 0".into(),
            );
            0
        }
        None => 0,
    };
    let step = c.opt(
        "sweep.gear_ratio_step",
        &s.gear_ratio_step,
        Range::Positive,
        0.5,
    );
    let gear_ratios = match (&s.gear_ratios, &s.gear_ratio_step) {
        (Some(l), None) => {
            let mut v = list(c, "sweep.gear_ratios", l, Range::Between(0.05, 1000.0));
            v.sort_by(f64::total_cmp);
            v.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * a.abs().max(1.0));
            v
        }
        (Some(l), Some(_)) => {
            c.push(
                l.span(),
                "sweep.gear_ratios",
                String::new(),
                "either sweep.gear_ratios or sweep.gear_ratio_step, not both".into(),
            );
            Vec::new()
        }
        (None, _) if step.is_finite() && ratio_range.0.is_finite() && ratio_range.1.is_finite() => {
            let n = (ratio_range.1 - ratio_range.0) / step;
            if n > MAX_GEAR_RATIOS as f64 {
                if let Some(st) = &s.gear_ratio_step {
                    c.relation(
                        "sweep.gear_ratio_step",
                        st,
                        format!(
                            "a step giving at most {MAX_GEAR_RATIOS} ratios between \
                             gearbox.ratio_min and gearbox.ratio_max"
                        ),
                    );
                }
                Vec::new()
            } else {
                ratio_grid(ratio_range.0, ratio_range.1, step)
            }
        }
        (None, _) => Vec::new(),
    };
    let required_seed_fraction = match &s.required_seed_fraction {
        Some(n) => c.num("sweep.required_seed_fraction", n, Range::PositiveFraction),
        None => 1.0,
    };
    SweepSettings {
        gear_ratios,
        fan_periods_s: match &s.fan_periods_s {
            Some(l) => list(c, "sweep.fan_periods_s", l, Range::Positive),
            None => vec![fan.duty.period_s],
        },
        required_seed_fraction,
        fan_set_points_rad_s: match &s.fan_set_points_rpm {
            Some(l) => {
                let rad_s: Vec<f64> = list(c, "sweep.fan_set_points_rpm", l, Range::Positive)
                    .into_iter()
                    .map(rpm_to_rad_s)
                    .collect();
                // A valid set-point must stay finite and non-zero in rad/s (`5e-324`, `1e308`).
                for (&rpm, &w) in l.get_ref().iter().zip(&rad_s) {
                    if Range::Positive.accepts(rpm) && !(w.is_finite() && w > 0.0) {
                        c.push(
                            l.span(),
                            "sweep.fan_set_points_rpm",
                            format!("{rpm}"),
                            "every entry a finite number > 0 that stays finite and non-zero in rad/s"
                                .into(),
                        );
                    }
                }
                rad_s
            }
            None => vec![fan.set_point_rad_s],
        },
        fan_open_fractions: match &s.fan_open_fractions {
            Some(l) => list(c, "sweep.fan_open_fractions", l, Range::Fraction),
            None => vec![fan.duty.open_fraction],
        },
        road_profiles,
        seed,
    }
}

fn simulation(
    c: &mut Checker<'_>,
    s: &raw::SimulationFile,
    req: &Requirements,
    sweep: &SweepSettings,
    base_dir: &Path,
) -> SimulationSettings {
    let tau = c.opt(
        "simulation.current_loop_time_constant_s",
        &s.current_loop_time_constant_s,
        Range::Positive,
        0.010,
    );
    let fan_bw = c.opt(
        "simulation.fan_speed_bandwidth_rad_s",
        &s.fan_speed_bandwidth_rad_s,
        Range::Positive,
        0.25 / tau,
    );
    let traction_bw = c.opt(
        "simulation.traction_speed_bandwidth_rad_s",
        &s.traction_speed_bandwidth_rad_s,
        Range::Positive,
        0.25 / tau,
    );
    // The default bandwidths 0.25/τ overflow for a subnormal τ.
    if (fan_bw.is_infinite() || traction_bw.is_infinite())
        && let Some(n) = &s.current_loop_time_constant_s
    {
        c.relation(
            "simulation.current_loop_time_constant_s",
            n,
            "a time constant whose default speed-loop bandwidth 0.25/τ is finite".into(),
        );
    }
    for (key, bw, n) in [
        (
            "simulation.fan_speed_bandwidth_rad_s",
            fan_bw,
            &s.fan_speed_bandwidth_rad_s,
        ),
        (
            "simulation.traction_speed_bandwidth_rad_s",
            traction_bw,
            &s.traction_speed_bandwidth_rad_s,
        ),
    ] {
        if let Some(n) = n
            && bw * tau >= 1.0
        {
            c.relation(
                key,
                n,
                format!(
                    "a bandwidth below 1/current_loop_time_constant_s = {}",
                    1.0 / tau
                ),
            );
        }
    }
    let step_s = s
        .step_s
        .as_ref()
        .map(|n| c.num("simulation.step_s", n, Range::Between(1e-6, 10.0)));
    let fan_periods = match &s.fan_periods {
        Some(n) if (1..=10_000).contains(n.get_ref()) => *n.get_ref() as u32,
        Some(n) => {
            c.push(
                n.span(),
                "simulation.fan_periods",
                n.get_ref().to_string(),
                "an integer in [1, 10000]".into(),
            );
            1
        }
        None => 1,
    };
    let road = match &s.road {
        Some(r) if r.profile_csv.is_some() => {
            let p = r
                .profile_csv
                .as_ref()
                .map(|p| p.get_ref().clone())
                .unwrap_or_default();
            RoadSource::Csv(base_dir.join(p))
        }
        r => {
            let d = RandomRoadSettings::default();
            let (mission_s, change_interval_s, max_rate_pct_s, speed_kmh, bands) = match r {
                Some(r) => (
                    c.opt(
                        "simulation.road.mission_s",
                        &r.mission_s,
                        Range::Positive,
                        d.mission_s,
                    ),
                    c.opt(
                        "simulation.road.change_interval_s",
                        &r.change_interval_s,
                        Range::Positive,
                        d.change_interval_s,
                    ),
                    c.opt(
                        "simulation.road.max_rate_pct_s",
                        &r.max_rate_pct_s,
                        Range::Positive,
                        d.max_rate_pct_s,
                    ),
                    c.opt(
                        "simulation.road.speed_kmh",
                        &r.speed_kmh,
                        Range::Positive,
                        m_s_to_kmh(req.cleaning_speed_m_s),
                    ),
                    match &r.bands {
                        Some(b) => b
                            .iter()
                            .enumerate()
                            .map(|(i, b)| GradeBand {
                                lo_pct: c.num(
                                    &format!("simulation.road.bands[{i}].lo_pct"),
                                    &b.lo_pct,
                                    Range::Between(-100.0, 100.0),
                                ),
                                hi_pct: c.num(
                                    &format!("simulation.road.bands[{i}].hi_pct"),
                                    &b.hi_pct,
                                    Range::Between(-100.0, 100.0),
                                ),
                                time_fraction: c.num(
                                    &format!("simulation.road.bands[{i}].time_fraction"),
                                    &b.time_fraction,
                                    Range::Fraction,
                                ),
                            })
                            .collect(),
                        None => d.bands.clone(),
                    },
                ),
                None => (
                    d.mission_s,
                    d.change_interval_s,
                    d.max_rate_pct_s,
                    m_s_to_kmh(req.cleaning_speed_m_s),
                    d.bands.clone(),
                ),
            };
            let settings = RandomRoadSettings {
                bands,
                mission_s,
                change_interval_s,
                max_rate_pct_s,
                speed_kmh,
                seed: sweep.seed,
            };
            if mission_s / change_interval_s > MAX_ROAD_CHANGES
                && let Some(n) = r
                    .as_ref()
                    .and_then(|r| r.change_interval_s.as_ref().or(r.mission_s.as_ref()))
            {
                c.relation(
                    "simulation.road.change_interval_s",
                    n,
                    format!("at most {MAX_ROAD_CHANGES} grade changes per mission (mission_s / change_interval_s)"),
                );
            }
            // Cross-field checks (fractions summing to 1, lo <= hi) belong to the profile.
            if c.problems.is_empty()
                && let Err(e) = settings.validate()
                && let Some(r) = r
            {
                let span = r
                    .mission_s
                    .as_ref()
                    .map(|n| n.span())
                    .or_else(|| {
                        r.bands
                            .as_ref()
                            .and_then(|b| b.first())
                            .map(|b| b.lo_pct.span())
                    })
                    .unwrap_or(0..0);
                c.push(
                    span,
                    "simulation.road",
                    String::new(),
                    format!("inconsistent road settings: {e}"),
                );
            }
            RoadSource::Random(settings)
        }
    };
    SimulationSettings {
        current_loop_time_constant_s: tau,
        fan_speed_bandwidth_rad_s: fan_bw,
        traction_speed_bandwidth_rad_s: traction_bw,
        step_s,
        fan_periods,
        road,
    }
}

/// The gear ratios of the traction sweep: `lo, lo + step, …` up to `hi` (inclusive within a
/// rounding tolerance), computed as `lo + k·step` so no error accumulates.
pub(crate) fn ratio_grid(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    if hi <= lo || step <= 0.0 {
        return vec![lo];
    }
    let n = ((hi - lo) / step + 1e-9).floor() as usize;
    (0..=n).map(|k| lo + k as f64 * step).collect()
}

#[cfg(test)]
mod tests {
    use super::ratio_grid;

    #[test]
    fn ratio_grid_includes_both_ends_without_drift() {
        let g = ratio_grid(6.0, 16.0, 0.1);
        assert_eq!(g.len(), 101);
        assert!((g[100] - 16.0).abs() < 1e-12);
        assert!((g[37] - 9.7).abs() < 1e-12);
        assert_eq!(ratio_grid(10.0, 10.0, 0.5), vec![10.0]);
    }
}
