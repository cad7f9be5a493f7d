//! The report's inputs table: every key of the study file in the study's own names
//! (`vehicle.mass_kg`, `drive "fan" · duty.period_s`), in the file's order, with its value as
//! written and its unit typeset from the key's suffix ([`crate::units::unit_of_key`]).
//!
//! Read from the study text that was validated ([`Study::source_text`]), so only what the
//! user wrote is listed (no absent optional key) and every scenario and phase is there.

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::report::InputRow;
use crate::study::Study;
use crate::units::unit_of_key;

/// The rows of the inputs table of `study` (empty if its text does not parse, which a
/// validated study's does).
pub fn input_rows(study: &Study) -> Vec<InputRow> {
    let mut out = Vec::new();
    if let Ok(root) = DeTable::parse(&study.source_text) {
        table_rows("", root.get_ref(), &mut out);
    }
    out
}

/// `prefix` joined with `key`: dotted, except after an array element's " · ".
fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() || prefix.ends_with(' ') {
        format!("{prefix}{key}")
    } else {
        format!("{prefix}.{key}")
    }
}

/// The entries of a table in the file's order.
fn in_file_order<'a, 'i>(
    t: &'a DeTable<'i>,
) -> Vec<(
    &'a Spanned<std::borrow::Cow<'i, str>>,
    &'a Spanned<DeValue<'i>>,
)> {
    let mut entries: Vec<_> = t.iter().collect();
    entries.sort_by_key(|(k, _)| k.span().start);
    entries
}

fn table_rows(prefix: &str, t: &DeTable<'_>, out: &mut Vec<InputRow>) {
    for (k, v) in in_file_order(t) {
        let key = join(prefix, k.get_ref());
        value_rows(&key, k.get_ref(), v.get_ref(), out);
    }
}

/// The rows of one value at `key` (its last part `leaf`).
fn value_rows(key: &str, leaf: &str, v: &DeValue<'_>, out: &mut Vec<InputRow>) {
    match v {
        DeValue::Table(t) => table_rows(key, t, out),
        DeValue::Array(a) if !a.is_empty() && a.iter().all(|e| is_table(e.get_ref())) => {
            for (i, e) in a.iter().enumerate() {
                element_rows(key, i, e, out);
            }
        }
        _ => out.push(InputRow {
            key: key.to_owned(),
            value: scalar(v),
            unit: unit_of_key(leaf).unwrap_or("").to_owned(),
        }),
    }
}

fn is_table(v: &DeValue<'_>) -> bool {
    matches!(v, DeValue::Table(_))
}

/// One element of an array of tables: a named one (`drive "fan"`) is listed key by key
/// under its name; an unnamed one of plain values (`rings[1]`) in one row.
fn element_rows(key: &str, i: usize, e: &Spanned<DeValue<'_>>, out: &mut Vec<InputRow>) {
    let DeValue::Table(t) = e.get_ref() else {
        return;
    };
    let name = t.iter().find_map(|(k, v)| match v.get_ref() {
        DeValue::String(s) if k.get_ref() == "name" => Some(s.to_string()),
        _ => None,
    });
    let plain = t
        .iter()
        .all(|(_, v)| !matches!(v.get_ref(), DeValue::Table(_) | DeValue::Array(_)));
    match name {
        None if plain => out.push(InputRow {
            key: format!("{key}[{}]", i + 1),
            value: inline(t),
            unit: String::new(),
        }),
        _ => {
            let label =
                name.map_or_else(|| format!("{key}[{}]", i + 1), |n| format!("{key} \"{n}\""));
            for (k, v) in in_file_order(t)
                .into_iter()
                .filter(|(k, _)| k.get_ref() != "name")
            {
                value_rows(
                    &format!("{label} · {}", k.get_ref()),
                    k.get_ref(),
                    v.get_ref(),
                    out,
                );
            }
        }
    }
}

/// A table of plain values in one line, each with its unit: `length_m = 0.003 m, …`.
fn inline(t: &DeTable<'_>) -> String {
    in_file_order(t)
        .into_iter()
        .map(|(k, v)| {
            let unit = unit_of_key(k.get_ref()).map_or(String::new(), |u| format!(" {u}"));
            format!("{} = {}{unit}", k.get_ref(), scalar(v.get_ref()))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// A plain value as written (numbers in the file's own digits; arrays joined by ", ").
fn scalar(v: &DeValue<'_>) -> String {
    match v {
        DeValue::String(s) => s.to_string(),
        DeValue::Integer(i) if i.radix() == 10 => i.as_str().to_owned(),
        DeValue::Integer(i) => i.to_string(),
        DeValue::Float(f) => f.as_str().to_owned(),
        DeValue::Boolean(b) => b.to_string(),
        DeValue::Datetime(d) => d.to_string(),
        DeValue::Array(a) => a
            .iter()
            .map(|e| scalar(e.get_ref()))
            .collect::<Vec<_>>()
            .join(", "),
        DeValue::Table(t) => format!("{{ {} }}", inline(t)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(text: &str) -> Vec<(String, String, String)> {
        let mut out = Vec::new();
        table_rows("", DeTable::parse(text).unwrap().get_ref(), &mut out);
        out.into_iter().map(|r| (r.key, r.value, r.unit)).collect()
    }

    #[test]
    fn keys_values_and_units_are_the_study_s_own() {
        let text = r#"
name = "x"
[vehicle]
mass_kg = 4500.0
c_rr = 0.015
[[drive]]
name = "fan"
kind = "fan"
set_points_rpm = [3000.0, 3012.5]
[drive.duty]
period_s = 460.0
[drive.geometry]
rings = [{ length_m = 0.003, inner_radius_m = 0.16 }]
[[drive]]
name = "hydraulic"
[[drive.scenarios]]
name = "a"
period_s = 100
[[drive.scenarios]]
name = "b"
period_s = 200
"#;
        let r = rows(text);
        let has = |k: &str, v: &str, u: &str| {
            assert!(
                r.iter()
                    .any(|x| (x.0.as_str(), x.1.as_str(), x.2.as_str()) == (k, v, u)),
                "{k} = {v} {u} not in {r:#?}"
            );
        };
        has("name", "x", "");
        has("vehicle.mass_kg", "4500.0", "kg");
        has("vehicle.c_rr", "0.015", "");
        has("drive \"fan\" · kind", "fan", "");
        has("drive \"fan\" · set_points_rpm", "3000.0, 3012.5", "min⁻¹");
        has("drive \"fan\" · duty.period_s", "460.0", "s");
        has(
            "drive \"fan\" · geometry.rings[1]",
            "length_m = 0.003 m, inner_radius_m = 0.16 m",
            "",
        );
        has(
            "drive \"hydraulic\" · scenarios \"a\" · period_s",
            "100",
            "s",
        );
        has(
            "drive \"hydraulic\" · scenarios \"b\" · period_s",
            "200",
            "s",
        );
        assert!(r.iter().all(|x| x.1 != "null" && !x.1.is_empty()));
        // In the file's order.
        let keys: Vec<&str> = r.iter().map(|x| x.0.as_str()).collect();
        assert_eq!(keys[..3], ["name", "vehicle.mass_kg", "vehicle.c_rr"]);
    }
}
