//! `designs.csv`: one row per drive design, in design order, streamed to disk while the sweep
//! runs: the design, every figure, every check's required and available value and margin,
//! `feasible` and `binding_check`. Units are in the column names. The file is written under a
//! temporary name and renamed when complete, so a crash never leaves a half-written file.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use super::OutputError;
use crate::sweep::{DesignSpec, Outcome};
use crate::units::rad_s_to_rpm;

/// Every check of every drive, in column order, with its unit suffix.
pub const CHECK_COLUMNS: [(&str, &str); 13] = [
    ("grade_cont", "pct"),
    ("grade_peak", "pct"),
    ("top_speed", "kmh"),
    ("sim_rms_torque", "nm"),
    ("speed_tracking", "pct"),
    ("thermal", "k"),
    ("fan_allowed_speed", "rpm"),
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
        "design_id",
        "drive",
        "motor_id",
        "motor_mass_kg",
        "gear_ratio",
        "set_point_rpm",
        "open_fraction",
        "period_s",
        "seeds_passed",
        "seeds_total",
        "rms_torque_nm",
        "peak_torque_nm",
        "thermal_peak_winding_c",
        "thermal_margin_k",
        "energy_shaft_kwh",
        "energy_dc_kwh",
        "energy_zero_emission_kwh",
        "battery_mass_kg",
        "set_mass_kg",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for (name, unit) in CHECK_COLUMNS {
        h.push(format!("{name}_required_{unit}"));
        h.push(format!("{name}_available_{unit}"));
        h.push(format!("{name}_margin"));
    }
    h.extend(["feasible", "binding_check", "message"].map(String::from));
    h
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| x.to_string())
}

/// The design's parameters as (gear ratio, set-point rpm, open fraction, period s).
pub fn parameters(spec: &DesignSpec) -> (Option<f64>, Option<f64>, Option<f64>, Option<f64>) {
    match *spec {
        DesignSpec::Traction { ratio, .. } => (Some(ratio), None, None, None),
        DesignSpec::Fan {
            set_point_rad_s,
            open_fraction,
            period_s,
            ..
        } => (
            None,
            Some(rad_s_to_rpm(set_point_rad_s)),
            Some(open_fraction),
            Some(period_s),
        ),
        DesignSpec::Hydraulic { .. } => (None, None, None, None),
    }
}

/// One row, aligned with [`header`].
pub fn row(o: &Outcome) -> Vec<String> {
    let (ratio, sp, open, period) = parameters(&o.spec);
    let m = &o.metrics;
    let mut r = vec![
        o.id.to_string(),
        o.spec.drive().as_str().to_string(),
        o.motor_id.clone(),
        o.motor_mass_kg.to_string(),
        opt(ratio),
        opt(sp),
        opt(open),
        opt(period),
        o.seeds.map_or(String::new(), |s| s.0.to_string()),
        o.seeds.map_or(String::new(), |s| s.1.to_string()),
    ];
    for v in [
        m.rms_torque_nm,
        m.peak_torque_nm,
        m.thermal_peak_winding_c,
        m.thermal_margin_k,
        m.energy_shaft_kwh,
        m.energy_dc_kwh,
        m.energy_zero_emission_kwh,
        m.battery_mass_kg,
        m.set_mass_kg,
    ] {
        r.push(if o.numerical.is_some() {
            String::new()
        } else {
            v.to_string()
        });
    }
    for (name, _) in CHECK_COLUMNS {
        match o.checks.iter().find(|c| c.name == name) {
            Some(c) => {
                r.push(c.required.to_string());
                r.push(c.available.to_string());
                r.push(c.margin().to_string());
            }
            None => r.extend([String::new(), String::new(), String::new()]),
        }
    }
    r.push(o.feasible().to_string());
    r.push(o.binding_check().to_string());
    r.push(o.numerical.clone().unwrap_or_default());
    r
}

/// A `designs.csv` being written.
pub struct DesignsWriter {
    csv: csv::Writer<BufWriter<File>>,
    tmp: PathBuf,
    path: PathBuf,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.display().to_string(),
        source,
    }
}

fn csv_err(path: &Path, e: csv::Error) -> OutputError {
    OutputError::Serialize {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// The name a `designs.csv` has while it is being written (`designs.csv.partial`): complete
/// rows are flushed as they come, so an interrupted run leaves every finished row there for
/// `--resume`, and never a half-written `designs.csv`.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map_or_else(|| "designs.csv".into(), |n| n.to_os_string());
    name.push(".partial");
    path.with_file_name(name)
}

impl DesignsWriter {
    /// Starts `path`, written as [`partial_path`] until [`finish`](Self::finish).
    pub fn create(path: &Path) -> Result<DesignsWriter, OutputError> {
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let tmp = partial_path(path);
        let file = File::create(&tmp).map_err(io(&tmp))?;
        let mut csv = csv::Writer::from_writer(BufWriter::new(file));
        csv.write_record(header()).map_err(|e| csv_err(&tmp, e))?;
        csv.flush().map_err(io(&tmp))?;
        Ok(DesignsWriter {
            csv,
            tmp,
            path: path.to_path_buf(),
        })
    }

    /// Continues the partial file of `path` after its first `keep_bytes` bytes (the header and
    /// the complete rows read back by [`read_outcomes`]); anything after them is cut off.
    pub fn resume(path: &Path, keep_bytes: u64) -> Result<DesignsWriter, OutputError> {
        let tmp = partial_path(path);
        let file = std::fs::OpenOptions::new()
            .write(true)
            .open(&tmp)
            .map_err(io(&tmp))?;
        file.set_len(keep_bytes).map_err(io(&tmp))?;
        let mut file = file;
        std::io::Seek::seek(&mut file, std::io::SeekFrom::End(0)).map_err(io(&tmp))?;
        let csv = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(BufWriter::new(file));
        Ok(DesignsWriter {
            csv,
            tmp,
            path: path.to_path_buf(),
        })
    }

    /// Appends one outcome and flushes it to the file.
    pub fn write(&mut self, o: &Outcome) -> Result<(), OutputError> {
        self.csv
            .write_record(row(o))
            .map_err(|e| csv_err(&self.tmp, e))?;
        self.csv.flush().map_err(io(&self.tmp))
    }

    /// Flushes, syncs and renames the file into place.
    pub fn finish(self) -> Result<(), OutputError> {
        let DesignsWriter { csv, tmp, path } = self;
        let buf = csv
            .into_inner()
            .map_err(|e| csv_err(&tmp, e.into_error().into()))?;
        let file = buf.into_inner().map_err(|e| OutputError::Io {
            path: tmp.display().to_string(),
            source: e.into_error(),
        })?;
        file.sync_all().map_err(io(&tmp))?;
        std::fs::rename(&tmp, &path).map_err(io(&path))
    }
}

/// Why a `designs.csv` cannot be read back.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be read or is not CSV.
    #[error("{path}: {message}")]
    Csv {
        /// File.
        path: String,
        /// Cause.
        message: String,
    },
    /// The header is not this version's.
    #[error("{path}: the header is not that of a motorsizer {} designs.csv", env!("CARGO_PKG_VERSION"))]
    Header {
        /// File.
        path: String,
    },
    /// A row does not belong to this study's design space.
    #[error("{path}:{line}: {message}")]
    Row {
        /// File.
        path: String,
        /// 1-based line.
        line: u64,
        /// What is wrong.
        message: String,
    },
}

/// Reads the rows of a `designs.csv` (or of an interrupted run's partial one) back into
/// outcomes, checking that each row is the design of that id in `space` with the same motor.
/// Floats are written in Rust's shortest round-trip form, so the outcomes are bit-identical to
/// the evaluated ones. A trailing partial line (a run killed mid-write) is ignored.
pub fn read_outcomes(
    path: &Path,
    space: &crate::sweep::DesignSpace,
    catalog: &crate::catalog::Catalog,
    required_seed_fraction: f64,
) -> Result<Vec<Outcome>, ReadError> {
    read_outcomes_with_length(path, space, catalog, required_seed_fraction).map(|(o, _)| o)
}

/// As [`read_outcomes`], also giving the length in bytes of the complete rows read (where a
/// resumed run continues writing).
pub fn read_outcomes_with_length(
    path: &Path,
    space: &crate::sweep::DesignSpace,
    catalog: &crate::catalog::Catalog,
    required_seed_fraction: f64,
) -> Result<(Vec<Outcome>, u64), ReadError> {
    let shown = path.display().to_string();
    let text = std::fs::read(path).map_err(|e| ReadError::Csv {
        path: shown.clone(),
        message: e.to_string(),
    })?;
    // Only complete lines: a killed writer may leave half a row at the end.
    let end = text.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let mut rdr = csv::ReaderBuilder::new().from_reader(&text[..end]);
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| ReadError::Csv {
            path: shown.clone(),
            message: e.to_string(),
        })?
        .iter()
        .map(String::from)
        .collect();
    if header != self::header() {
        return Err(ReadError::Header { path: shown });
    }
    let mut out = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| ReadError::Csv {
            path: shown.clone(),
            message: e.to_string(),
        })?;
        let line = rec.position().map_or(0, |p| p.line());
        let bad = |message: String| ReadError::Row {
            path: shown.clone(),
            line,
            message,
        };
        let f = |k: usize| -> Result<f64, ReadError> {
            rec[k].parse::<f64>().map_err(|_| {
                bad(format!(
                    "column {}: {:?} is not a number",
                    header[k], &rec[k]
                ))
            })
        };
        let id: usize = rec[0]
            .parse()
            .map_err(|_| bad(format!("design_id {:?}", &rec[0])))?;
        if let Some(prev) = out.last().map(|o: &Outcome| o.id)
            && id != prev + 1
        {
            return Err(bad(format!(
                "design_id {id} follows {prev}: rows out of order"
            )));
        }
        let spec = space
            .get(id)
            .ok_or_else(|| bad(format!("design_id {id} is not in this study's space")))?;
        let motor = &catalog.motors()[spec.motor()];
        if rec[1] != *spec.drive().as_str() || rec[2] != motor.id {
            return Err(bad(format!(
                "design {id} is {} {} in this study, not {} {}",
                spec.drive().as_str(),
                motor.id,
                &rec[1],
                &rec[2]
            )));
        }
        let numerical =
            (!rec[header.len() - 1].is_empty()).then(|| rec[header.len() - 1].to_string());
        let metric = |k: usize| -> Result<f64, ReadError> {
            if numerical.is_some() { Ok(0.0) } else { f(k) }
        };
        let metrics = crate::sweep::Metrics {
            rms_torque_nm: metric(10)?,
            peak_torque_nm: metric(11)?,
            thermal_peak_winding_c: metric(12)?,
            thermal_margin_k: metric(13)?,
            energy_shaft_kwh: metric(14)?,
            energy_dc_kwh: metric(15)?,
            energy_zero_emission_kwh: metric(16)?,
            battery_mass_kg: metric(17)?,
            set_mass_kg: metric(18)?,
        };
        let mut checks = Vec::new();
        for (k, (name, unit)) in CHECK_COLUMNS.iter().enumerate() {
            let c = 19 + 3 * k;
            if !rec[c].is_empty() {
                checks.push(crate::check::Check::at_least(name, f(c)?, f(c + 1)?, unit));
            }
        }
        let seeds = if rec[8].is_empty() {
            None
        } else {
            Some((
                rec[8].parse().map_err(|_| bad("seeds_passed".into()))?,
                rec[9].parse().map_err(|_| bad("seeds_total".into()))?,
            ))
        };
        out.push(Outcome {
            id,
            spec,
            motor_id: motor.id.clone(),
            motor_mass_kg: f(3)?,
            checks,
            metrics,
            seeds,
            numerical,
            required_seed_fraction,
        });
    }
    Ok((out, end as u64))
}
