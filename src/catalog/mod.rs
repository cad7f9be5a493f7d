//! The motor catalog: a CSV file, one row per motor variant, units in the header names; and
//! the inverter catalog ([`inverter`], the same format rules), not yet used by the sizing.
//!
//! Reading is in two steps, so that no unvalidated value reaches the physics:
//! [`MotorRecord`] is one raw CSV row (plain serde data, every cell as text);
//! `Motor::try_from(MotorRecord)` parses and checks every cell and converts to SI.
//! [`Catalog::load`] reads a whole file and reports every problem of every bad row at once,
//! each with the file name and the 1-based physical line (quoted newlines are counted).
//!
//! The format (columns, units, accepted ranges) is documented in `catalogs/README.md`.

pub mod derive;
mod error;
pub mod inverter;
pub mod map;
pub mod motor;
mod record;
pub mod vecto;

pub use derive::Derived;
pub use error::{
    CatalogError, CatalogWarning, InverterCatalogError, RowProblem, RowProblemKind, WarningKind,
};
pub use inverter::{
    INVERTER_COLUMNS, INVERTER_OPTIONAL_COLUMNS, Inverter, InverterCatalog, InverterRecord,
};
pub use motor::{Cooling, Motor, Role};
pub use record::{
    COLUMNS, FieldProblem, FieldProblemKind, MotorRecord, OPTIONAL_COLUMNS, RecordError,
};

use std::collections::HashMap;
use std::io::Read;
use std::path::Path;

use crate::units::w_to_kw;
use map::EfficiencyMap;

/// Relative tolerance between `cont_power_kw` and `cont_torque_nm × base_speed` above which
/// [`WarningKind::ContPowerMismatch`] is raised.
pub const CONT_POWER_TOLERANCE: f64 = 0.15;

/// Relative margin by which `peak_power_kw` may exceed `peak_torque_nm × max_speed` (rounding
/// of catalog values) before [`WarningKind::PeakPowerUnreachable`] is raised.
pub const PEAK_POWER_MARGIN: f64 = 0.01;

/// A validated catalog.
#[derive(Debug, Clone)]
pub struct Catalog {
    name: String,
    motors: Vec<Motor>,
    warnings: Vec<CatalogWarning>,
    /// FNV-1a 64 of the file's bytes, when loaded from a file.
    source_hash: Option<u64>,
}

impl Catalog {
    /// FNV-1a 64 of the bytes this catalog was validated from (`None` for
    /// [`Catalog::from_reader`]).
    pub fn source_hash(&self) -> Option<u64> {
        self.source_hash
    }

    /// Reads and validates the catalog at `path`. Messages name the file as `path` displays.
    pub fn load(path: &Path) -> Result<Catalog, CatalogError> {
        let name = path.display().to_string();
        let bytes = crate::input_file::read(path).map_err(|source| CatalogError::Io {
            path: name.clone(),
            source,
        })?;
        Catalog::from_bytes(&name, &bytes)
    }

    /// Reads and validates a catalog from the bytes of a CSV file, as [`Catalog::load`] does
    /// (its [`Catalog::source_hash`] is theirs); `name` is used in messages in place of a
    /// path, and efficiency-map files are relative to its folder.
    pub fn from_bytes(name: &str, bytes: &[u8]) -> Result<Catalog, CatalogError> {
        let mut c = Catalog::from_reader(name, bytes)?;
        c.source_hash = Some(crate::input_file::fnv1a64(bytes));
        Ok(c)
    }

    /// Reads and validates a catalog from `r`; `name` is used in messages in place of a path.
    pub fn from_reader(name: &str, r: impl Read) -> Result<Catalog, CatalogError> {
        let path = name.to_owned();
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(r);
        let mut rec = csv::ByteRecord::new();

        let headers = read_header(&mut rdr, &mut rec, &path)?;

        // Rows.
        let mut problems: Vec<RowProblem> = Vec::new();
        let mut motors: Vec<Motor> = Vec::new();
        let mut lines: Vec<u64> = Vec::new();
        let mut first_line_of_id: HashMap<String, u64> = HashMap::new();
        loop {
            match rdr.read_byte_record(&mut rec) {
                Ok(true) => {}
                Ok(false) => break,
                Err(e) => return Err(csv_fatal(path, e)),
            }
            let line = line_of(&rec);
            let Some(record) = row_record(&rec, &headers, line, &mut problems) else {
                continue;
            };
            check_duplicate_id(&record.id, line, &mut first_line_of_id, &mut problems);
            let map_file = record.efficiency_map.clone();
            match Motor::try_from(record) {
                Ok(mut m) => {
                    if !map_file.is_empty() {
                        match load_map(&path, &map_file) {
                            Ok(map) => m.efficiency_map = Some(map),
                            Err(kind) => problems.push(RowProblem { line, kind }),
                        }
                    }
                    motors.push(m);
                    lines.push(line);
                }
                Err(e) => {
                    for p in e.problems {
                        problems.push(RowProblem {
                            line,
                            kind: RowProblemKind::Field(p),
                        });
                    }
                }
            }
        }

        if !problems.is_empty() {
            return Err(CatalogError::Rows { path, problems });
        }
        if motors.is_empty() {
            return Err(CatalogError::Empty { path });
        }
        derive::apply_family_rules(&mut motors);
        let warnings = catalog_warnings(&path, &motors, &lines);
        Ok(Catalog {
            name: path,
            motors,
            warnings,
            source_hash: None,
        })
    }

    /// The name given to [`Catalog::from_reader`], or the path given to [`Catalog::load`].
    pub fn name(&self) -> &str {
        &self.name
    }

    /// All motors, in file order.
    pub fn motors(&self) -> &[Motor] {
        &self.motors
    }

    /// The motor with this id.
    pub fn get(&self, id: &str) -> Option<&Motor> {
        self.motors.iter().find(|m| m.id == id)
    }

    /// The index of the motor with this id.
    pub fn index_of(&self, id: &str) -> Option<usize> {
        self.motors.iter().position(|m| m.id == id)
    }

    /// The motors fit for `role`, in file order.
    pub fn by_role(&self, role: Role) -> impl Iterator<Item = &Motor> + '_ {
        self.motors.iter().filter(move |m| m.has_role(role))
    }

    /// How many motors are fit for each role, in [`Role::ALL`] order. A motor with several
    /// roles is counted once per role.
    pub fn count_by_role(&self) -> [(Role, usize); 3] {
        Role::ALL.map(|r| (r, self.by_role(r).count()))
    }

    /// Warnings found while loading (suspicious but valid rows), in file order.
    pub fn warnings(&self) -> &[CatalogWarning] {
        &self.warnings
    }
}

/// Read the header record of the catalog `path` into `rec`: UTF-8, with every required
/// column.
fn read_header<R: Read>(
    rdr: &mut csv::Reader<R>,
    rec: &mut csv::ByteRecord,
    path: &str,
) -> Result<csv::StringRecord, CatalogError> {
    match rdr.read_byte_record(rec) {
        Ok(true) => {}
        Ok(false) => {
            return Err(CatalogError::NoHeader {
                path: path.to_owned(),
            });
        }
        Err(e) => return Err(csv_fatal(path.to_owned(), e)),
    }
    let header_line = line_of(rec);
    let header = header_fields(rec).map_err(|(field, lossy)| CatalogError::HeaderNotUtf8 {
        path: path.to_owned(),
        line: header_line,
        field,
        lossy,
    })?;
    check_columns(path, header_line, &header)?;
    Ok(csv::StringRecord::from(header))
}

/// The raw record of the data row `rec` at `line`, or `None` with its problems (field
/// count, UTF-8, deserialisation) pushed to `problems`.
fn row_record(
    rec: &csv::ByteRecord,
    headers: &csv::StringRecord,
    line: u64,
    problems: &mut Vec<RowProblem>,
) -> Option<MotorRecord> {
    let mut push = |kind| problems.push(RowProblem { line, kind });
    if rec.len() != headers.len() {
        push(RowProblemKind::FieldCount {
            expected: headers.len(),
            found: rec.len(),
        });
        return None;
    }
    let mut fields: Vec<&str> = Vec::with_capacity(rec.len());
    let mut utf8_ok = true;
    for (column, field) in headers.iter().zip(rec.iter()) {
        match std::str::from_utf8(field) {
            Ok(s) => fields.push(s),
            Err(_) => {
                utf8_ok = false;
                push(RowProblemKind::NotUtf8 {
                    column: column.to_owned(),
                    lossy: String::from_utf8_lossy(field).into_owned(),
                });
            }
        }
    }
    if !utf8_ok {
        return None;
    }
    match csv::StringRecord::from(fields).deserialize(Some(headers)) {
        Ok(r) => Some(r),
        Err(e) => {
            push(RowProblemKind::Csv(e.to_string()));
            None
        }
    }
}

/// The map `file` named by a row of the catalog `catalog` (relative to the catalog's folder),
/// or the problem that names it with the map's own messages.
fn load_map(catalog: &str, file: &str) -> Result<std::sync::Arc<EfficiencyMap>, RowProblemKind> {
    let dir = Path::new(catalog).parent().unwrap_or(Path::new(""));
    let path = dir.join(file);
    let map = EfficiencyMap::load(&path).map_err(|e| {
        RowProblemKind::Field(FieldProblem {
            column: "efficiency_map".to_owned(),
            value: file.to_owned(),
            kind: FieldProblemKind::Invalid {
                reason: format!(
                    "the map does not load (expected a map file as in catalogs/README.md, \
                     relative to the catalog's folder): {e}"
                ),
            },
        })
    })?;
    if map.points.len() < map::MIN_FIT_POINTS {
        return Err(RowProblemKind::Field(FieldProblem {
            column: "efficiency_map".to_owned(),
            value: file.to_owned(),
            kind: FieldProblemKind::Invalid {
                reason: format!(
                    "the map has {} point(s): expected at least {} to fit the loss model",
                    map.points.len(),
                    map::MIN_FIT_POINTS
                ),
            },
        }));
    }
    Ok(std::sync::Arc::new(map))
}

/// Record the first line of a non-empty `id`; a later row with the same id is a problem.
fn check_duplicate_id(
    id: &str,
    line: u64,
    first_line_of_id: &mut HashMap<String, u64>,
    problems: &mut Vec<RowProblem>,
) {
    if id.is_empty() {
        return;
    }
    if let Some(&first_line) = first_line_of_id.get(id) {
        problems.push(RowProblem {
            line,
            kind: RowProblemKind::DuplicateId {
                id: id.to_owned(),
                first_line,
            },
        });
    } else {
        first_line_of_id.insert(id.to_owned(), line);
    }
}

/// The warnings of every motor of the catalog `path` (read at `lines`), in file order.
fn catalog_warnings(path: &str, motors: &[Motor], lines: &[u64]) -> Vec<CatalogWarning> {
    let mut warnings = Vec::new();
    for (m, &line) in motors.iter().zip(lines) {
        for kind in warnings_of(m) {
            warnings.push(CatalogWarning {
                path: path.to_owned(),
                line,
                id: m.id.clone(),
                kind,
            });
        }
    }
    warnings
}

/// 1-based physical line where the record starts.
fn line_of(rec: &csv::ByteRecord) -> u64 {
    rec.position().map_or(0, csv::Position::line)
}

/// Turns a reader error (only I/O is possible with `flexible(true)` byte records) into an error.
fn csv_fatal(path: String, e: csv::Error) -> CatalogError {
    let line = e.position().map(csv::Position::line);
    match e.into_kind() {
        csv::ErrorKind::Io(source) => CatalogError::Io { path, source },
        other => CatalogError::Rows {
            path,
            problems: vec![RowProblem {
                line: line.unwrap_or(0),
                kind: RowProblemKind::Csv(format!("{other:?}")),
            }],
        },
    }
}

/// The header record's fields as text, or the first field (1-based) that is not UTF-8 with
/// its lossy text (shared by the motor and inverter catalogs).
pub(crate) fn header_fields(rec: &csv::ByteRecord) -> Result<Vec<String>, (usize, String)> {
    rec.iter()
        .enumerate()
        .map(|(i, field)| {
            std::str::from_utf8(field)
                .map(str::to_owned)
                .map_err(|_| (i + 1, String::from_utf8_lossy(field).into_owned()))
        })
        .collect()
}

/// The column names that occur more than once in `header`, each once, in order of their
/// second occurrence (linear time: a header of 10⁵ names is checked at once).
pub(crate) fn duplicated_columns(header: &[String]) -> Vec<String> {
    let mut seen = std::collections::HashSet::with_capacity(header.len());
    let mut reported = std::collections::HashSet::new();
    header
        .iter()
        .filter(|h| !seen.insert(h.as_str()) && reported.insert(h.as_str()))
        .cloned()
        .collect()
}

fn check_columns(path: &str, line: u64, header: &[String]) -> Result<(), CatalogError> {
    let missing: Vec<String> = record::required_columns()
        .filter(|c| !header.iter().any(|h| h == c))
        .map(str::to_owned)
        .collect();
    let unknown: Vec<String> = header
        .iter()
        .filter(|h| !COLUMNS.contains(&h.as_str()))
        .cloned()
        .collect();
    let duplicated = duplicated_columns(header);
    if missing.is_empty() && unknown.is_empty() && duplicated.is_empty() {
        Ok(())
    } else {
        Err(CatalogError::Columns {
            path: path.to_owned(),
            line,
            missing,
            unknown,
            duplicated,
        })
    }
}

/// Consistency warnings of one valid motor.
fn warnings_of(m: &Motor) -> Vec<WarningKind> {
    let mut out = Vec::new();
    let txw = m.cont_torque_nm * m.base_speed_rad_s;
    let rel_diff = (m.cont_power_w - txw).abs() / txw;
    if rel_diff > CONT_POWER_TOLERANCE {
        out.push(WarningKind::ContPowerMismatch {
            cont_power_kw: w_to_kw(m.cont_power_w),
            torque_times_speed_kw: w_to_kw(txw),
            rel_diff,
        });
    }
    let reachable = m.peak_torque_nm * m.max_speed_rad_s;
    if m.peak_power_w > reachable * (1.0 + PEAK_POWER_MARGIN) {
        out.push(WarningKind::PeakPowerUnreachable {
            peak_power_kw: w_to_kw(m.peak_power_w),
            reachable_kw: w_to_kw(reachable),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicated_columns_are_each_named_once_in_a_header_of_any_length() {
        let h = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(
            duplicated_columns(&h(&["a", "b", "a", "c", "b", "a"])),
            h(&["a", "b"])
        );
        assert!(duplicated_columns(&h(&["a", "b"])).is_empty());
        // 10⁵ names, every one twice: each named once (the check is a hash set, not a scan).
        let big: Vec<String> = (0..100_000).map(|i| format!("c{}", i % 50_000)).collect();
        let d = duplicated_columns(&big);
        assert_eq!(d.len(), 50_000);
        assert_eq!((d[0].as_str(), d[49_999].as_str()), ("c0", "c49999"));
    }

    const HEADER: &str = "id,manufacturer,model,variant,role,type,cooling,mass_kg,cont_torque_nm,\
        peak_torque_nm,peak_duration_s,base_speed_rpm,max_speed_rpm,cont_power_kw,peak_power_kw,\
        dc_voltage_v,peak_eff_pct,rotor_inertia_kgm2,thermal_time_const_s,max_winding_temp_c,\
        source,assumed,notes";

    fn row(id: &str, mass: &str) -> String {
        format!(
            "{id},EMRAX,EMRAX 268,MV CC,traction,axial-flux PMSM,air+liquid,{mass},250,500,2,\
             4087,4500,107,200,650,98,0.0922,203,120,https://example.org,base_speed_rpm,"
        )
    }

    fn load(text: &str) -> Result<Catalog, CatalogError> {
        Catalog::from_reader("t.csv", text.as_bytes())
    }

    fn err(text: &str) -> String {
        match load(text) {
            Ok(_) => panic!("expected an error"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn loads_and_queries() {
        let text = format!(
            "{HEADER}\n{}\n{}\n",
            row("a", "20"),
            row("b", "21").replace(",traction,", ",fan|hydraulic,")
        );
        let cat = load(&text).expect("valid");
        assert_eq!(cat.name(), "t.csv");
        assert_eq!(cat.motors().len(), 2);
        assert!(cat.get("b").is_some() && cat.get("c").is_none());
        assert_eq!(
            cat.count_by_role(),
            [(Role::Traction, 1), (Role::Fan, 1), (Role::Hydraulic, 1)]
        );
        assert_eq!(
            cat.by_role(Role::Fan)
                .map(|m| m.id.as_str())
                .collect::<Vec<_>>(),
            ["b"]
        );
        assert!(cat.warnings().is_empty(), "{:?}", cat.warnings());
    }

    #[test]
    fn optional_columns_may_be_absent() {
        let header = HEADER.replace(",variant", "").replace(",notes", "");
        let r = row("a", "20").replace(",MV CC", "");
        let r = r.strip_suffix(',').unwrap_or(&r);
        assert!(load(&format!("{header}\n{r}\n")).is_ok());
    }

    #[test]
    fn a_header_of_datasheet_columns_loads_and_the_family_fills_its_gaps() {
        let text = "id,manufacturer,model,role,type,cooling,mass_kg,cont_torque_nm,\
                    max_speed_rpm,cont_power_kw,dc_voltage_v,source,peak_duration_s,\
                    thermal_time_const_s\n\
                    a,Acme,A1,fan,PMSM,liquid,10,40,6000,20,400,https://example.org,,\n\
                    b,Acme,B1,fan,PMSM,liquid,20,80,6000,40,400,https://example.org,30,150\n\
                    c,Other,C1,fan,PMSM,liquid,10,40,6000,20,400,https://example.org,,\n";
        let cat = load(text).expect("valid");
        let rule = |id: &str, c: &str| {
            let m = cat.get(id).expect("motor");
            m.derived
                .iter()
                .find(|d| d.column == c)
                .map(|d| (d.value, d.rule))
        };
        // a: Acme's b states 30 s and 150 s / 20 kg = 7.5 s/kg → 75 s for its 10 kg.
        assert_eq!(
            rule("a", "peak_duration_s"),
            Some((30.0, "D4 maker's shortest stated"))
        );
        assert_eq!(
            rule("a", "thermal_time_const_s"),
            Some((75.0, "D5 maker's shortest stated per kg"))
        );
        let a = cat.get("a").expect("a");
        assert_eq!((a.peak_duration_s, a.thermal_time_const_s), (30.0, 75.0));
        // b states both; c's maker states nothing: the defaults, 2 s and 10 s/kg.
        assert_eq!(rule("b", "peak_duration_s"), None);
        assert_eq!(rule("c", "peak_duration_s"), Some((2.0, "D4 default 2 s")));
        assert_eq!(
            rule("c", "thermal_time_const_s"),
            Some((100.0, "D5 10 s/kg"))
        );
        assert!(cat.get("c").expect("c").is_assumed("rotor_inertia_kgm2"));
    }

    #[test]
    fn missing_unknown_and_duplicate_columns_in_one_error() {
        let header = HEADER
            .replace(",mass_kg", ",weight")
            .replace(",source", ",source,source");
        let e = err(&format!("{header}\n"));
        assert!(
            e.contains("t.csv:1: missing required column \"mass_kg\""),
            "{e}"
        );
        assert!(e.contains("t.csv:1: unknown column \"weight\""), "{e}");
        assert!(
            e.contains("t.csv:1: column \"source\" appears more than once"),
            "{e}"
        );
    }

    #[test]
    fn every_bad_row_is_reported_with_its_line() {
        let text = format!(
            "{HEADER}\n{}\n{}\n{}\n{}\n",
            row("a", "-3"),
            row("b", "20"),
            row("c", "abc"),
            row("a", "20")
        );
        let e = err(&text);
        assert!(
            e.contains(
                r#"t.csv:2: column mass_kg: value "-3" is out of range: expected a number > 0"#
            ),
            "{e}"
        );
        assert!(
            e.contains(r#"t.csv:4: column mass_kg: value "abc" is not a number"#),
            "{e}"
        );
        assert!(
            e.contains(r#"t.csv:5: column id: value "a" is a duplicate: the same id is on line 2"#),
            "{e}"
        );
        assert!(e.starts_with("t.csv: 3 problem(s) in 3 row(s)"), "{e}");
    }

    #[test]
    fn quoted_newline_keeps_physical_lines() {
        let first = row("a", "20").replacen("MV CC", "\"MV\nCC\"", 1);
        let text = format!("{HEADER}\n{first}\n{}\n", row("b", "0"));
        let e = err(&text);
        assert!(e.contains("t.csv:4: column mass_kg"), "{e}");
    }

    #[test]
    fn empty_and_header_only() {
        assert!(matches!(load(""), Err(CatalogError::NoHeader { .. })));
        assert!(matches!(
            load(&format!("{HEADER}\n")),
            Err(CatalogError::Empty { .. })
        ));
        assert!(err(HEADER).contains("no motors"));
    }

    #[test]
    fn short_row_and_bad_utf8() {
        let text = format!("{HEADER}\na,b,c\n");
        assert!(err(&text).contains("t.csv:2: wrong number of fields: found 3, expected 23"));
        let mut bytes = format!("{HEADER}\n{}\n", row("a", "20")).into_bytes();
        let pos = bytes.len() - 40;
        bytes[pos] = 0xff;
        let e = match Catalog::from_reader("t.csv", &bytes[..]) {
            Ok(_) => panic!("expected an error"),
            Err(e) => e.to_string(),
        };
        assert!(
            e.contains("t.csv:2: column ") && e.contains("not valid UTF-8"),
            "{e}"
        );
    }

    #[test]
    fn warnings_for_inconsistent_power() {
        // 250 N·m × 4087 rpm = 107 kW; claim 150 kW continuous, and 300 kW peak while
        // 500 N·m × 4500 rpm = 235.6 kW.
        let r = row("a", "20").replace(",107,200,", ",150,300,");
        let cat = load(&format!("{HEADER}\n{r}\n")).expect("valid");
        let w: Vec<String> = cat.warnings().iter().map(ToString::to_string).collect();
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(
            w[0].starts_with("t.csv:2: warning: motor \"a\": cont_power_kw 150.000 kW"),
            "{w:?}"
        );
        assert!(
            w[1].contains("peak_power_kw 300.000 kW is unreachable"),
            "{w:?}"
        );
    }

    #[test]
    fn load_reports_missing_file() {
        let e = Catalog::load(Path::new("/nonexistent/motors.csv"));
        assert!(matches!(e, Err(CatalogError::Io { .. })));
    }
}
