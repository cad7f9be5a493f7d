//! `designs.csv`: one row per screened design, every check's required and available value and
//! margin, `feasible` and `binding_check`. Units are in the column names.

use crate::screen::{Screened, Screening};

/// The checks of every drive, in column order, with their unit suffix.
pub const CHECK_COLUMNS: [(&str, &str); 10] = [
    ("grade_cont", "pct"),
    ("grade_peak", "pct"),
    ("top_speed", "kmh"),
    ("fan_rms_torque", "nm"),
    ("fan_accel_torque", "nm"),
    ("fan_max_speed", "rpm"),
    ("fan_required_speed", "rpm"),
    ("hyd_rms_power", "kw"),
    ("hyd_peak_power", "kw"),
    ("hyd_max_speed", "rpm"),
];

/// The header row.
pub fn header() -> Vec<String> {
    let mut h: Vec<String> = [
        "drive",
        "motor_id",
        "mass_kg",
        "gear_ratio",
        "set_point_rpm",
        "open_fraction",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for (name, unit) in CHECK_COLUMNS {
        h.push(format!("{name}_required_{unit}"));
        h.push(format!("{name}_available_{unit}"));
        h.push(format!("{name}_margin"));
    }
    h.push("feasible".into());
    h.push("binding_check".into());
    h
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| x.to_string())
}

/// One row, aligned with [`header`].
pub fn row(d: &Screened) -> Vec<String> {
    let mut r = vec![
        d.drive.as_str().to_string(),
        d.motor_id.clone(),
        d.mass_kg.to_string(),
        opt(d.gear_ratio),
        opt(d.set_point_rpm),
        opt(d.open_fraction),
    ];
    for (name, unit) in CHECK_COLUMNS {
        match d.checks.iter().find(|c| c.name == name) {
            Some(c) => {
                debug_assert_eq!(c.unit, unit, "unit of check {name}");
                r.push(c.required.to_string());
                r.push(c.available.to_string());
                r.push(c.margin().to_string());
            }
            None => r.extend([String::new(), String::new(), String::new()]),
        }
    }
    r.push(d.feasible().to_string());
    r.push(d.binding().map_or(String::new(), |c| c.name.to_string()));
    r
}

/// The whole file as bytes.
pub fn to_bytes(s: &Screening) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header())?;
    for d in &s.designs {
        w.write_record(row(d))?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}
