//! Unit conversions at the boundaries.
//!
//! Everything inside the crate is SI: metres, seconds, kilograms, newtons, newton-metres,
//! radians per second, watts, kelvin (temperatures in degrees Celsius carry a `_c` suffix).
//! Values that cross a boundary (CSV columns, TOML keys, JSON keys, CLI flags) carry their
//! unit in the name (`speed_rpm`, `mass_kg`); these functions are the only place where a
//! non-SI unit is turned into SI or back.

use std::f64::consts::PI;

/// Standard gravity, m/s².
pub const STANDARD_GRAVITY_M_S2: f64 = 9.806_65;

/// min⁻¹ (rpm) to rad/s: ω = n·π/30.
pub fn rpm_to_rad_s(speed_rpm: f64) -> f64 {
    speed_rpm * PI / 30.0
}

/// rad/s to min⁻¹ (rpm): n = ω·30/π.
pub fn rad_s_to_rpm(speed_rad_s: f64) -> f64 {
    speed_rad_s * 30.0 / PI
}

/// km/h to m/s.
pub fn kmh_to_m_s(speed_kmh: f64) -> f64 {
    speed_kmh / 3.6
}

/// m/s to km/h.
pub fn m_s_to_kmh(speed_m_s: f64) -> f64 {
    speed_m_s * 3.6
}

/// Road grade in percent (rise over run × 100) to the road angle α in radians.
pub fn grade_pct_to_rad(grade_pct: f64) -> f64 {
    (grade_pct / 100.0).atan()
}

/// Road angle α in radians to road grade in percent (tan α × 100).
pub fn rad_to_grade_pct(angle_rad: f64) -> f64 {
    angle_rad.tan() * 100.0
}

/// kW to W.
pub fn kw_to_w(power_kw: f64) -> f64 {
    power_kw * 1e3
}

/// W to kW.
pub fn w_to_kw(power_w: f64) -> f64 {
    power_w * 1e-3
}

/// J to kWh.
pub fn j_to_kwh(energy_j: f64) -> f64 {
    energy_j / 3.6e6
}

/// The unit suffixes of the names in the result and study files, longest first, with the
/// unit as a person reads it: the one mapping every page and figure typesets units with.
const TYPESET: [(&str, &str); 27] = [
    ("nm_per_arms", "N·m/A"),
    ("wh_per_kg", "Wh/kg"),
    ("kg_m3", "kg/m³"),
    ("rad_s", "rad/s"),
    ("pct_s", "%/s"),
    ("kgm2", "kg·m²"),
    ("m_s2", "m/s²"),
    ("hours", "h"),
    ("m_s", "m/s"),
    ("kwh", "kWh"),
    ("kmh", "km/h"),
    ("rpm", "min⁻¹"),
    ("pct", "%"),
    ("kw", "kW"),
    ("nm", "N·m"),
    ("kg", "kg"),
    ("m2", "m²"),
    ("mm", "mm"),
    ("wh", "Wh"),
    ("w", "W"),
    ("m", "m"),
    ("s", "s"),
    ("v", "V"),
    ("a", "A"),
    ("c", "°C"),
    ("k", "K"),
    ("h", "h"),
];

/// The typeset unit of a unit suffix (`nm` → `N·m`, `kmh` → `km/h`, `rpm` → `min⁻¹`, `pct` →
/// `%`, `k` → `K`, `c` → `°C`), or `None` for a suffix that is not a unit.
pub fn typeset(suffix: &str) -> Option<&'static str> {
    TYPESET.iter().find(|(s, _)| *s == suffix).map(|(_, t)| *t)
}

/// The typeset unit of a name that carries its unit (`mass_kg` → `kg`, `top_speed_kmh` →
/// `km/h`, `hours` → `h`), or `None` when the name has no unit suffix.
pub fn unit_of_key(key: &str) -> Option<&'static str> {
    TYPESET.iter().find_map(|(s, t)| {
        let bare = key == *s && s.len() > 2;
        let suffixed = key.len() > s.len()
            && key.ends_with(s)
            && key.as_bytes()[key.len() - s.len() - 1] == b'_';
        (bare || suffixed).then_some(*t)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpm_round_trip_and_known_value() {
        // 3500 min⁻¹ is 366.519 rad/s (the paper's fan rated speed).
        assert!((rpm_to_rad_s(3500.0) - 366.519_142_918_809_2).abs() < 1e-9);
        assert!((rad_s_to_rpm(rpm_to_rad_s(1234.5)) - 1234.5).abs() < 1e-9);
    }

    #[test]
    fn grade_conversions() {
        // 100 % grade is 45°.
        assert!((grade_pct_to_rad(100.0) - PI / 4.0).abs() < 1e-12);
        assert!((rad_to_grade_pct(grade_pct_to_rad(15.0)) - 15.0).abs() < 1e-12);
    }

    #[test]
    fn speed_conversions() {
        assert!((kmh_to_m_s(36.0) - 10.0).abs() < 1e-12);
        assert!((m_s_to_kmh(kmh_to_m_s(50.0)) - 50.0).abs() < 1e-12);
    }

    #[test]
    fn units_are_typeset_from_their_suffixes() {
        assert_eq!(typeset("nm"), Some("N·m"));
        assert_eq!(typeset("rpm"), Some("min⁻¹"));
        assert_eq!(typeset("x"), None);
        for (key, unit) in [
            ("mass_kg", Some("kg")),
            ("cleaning_speed_kmh", Some("km/h")),
            ("grade_cont_pct", Some("%")),
            ("air_density_kg_m3", Some("kg/m³")),
            ("wheels_inertia_kgm2", Some("kg·m²")),
            ("coolant_temp_c", Some("°C")),
            ("thermal_margin_k", Some("K")),
            ("max_rate_pct_s", Some("%/s")),
            ("hours", Some("h")),
            ("zero_emission_hours", Some("h")),
            ("c_rr", None),
            ("c_d", None),
            ("efficiency", None),
            ("discharge_c_rate", None),
        ] {
            assert_eq!(unit_of_key(key), unit, "{key}");
        }
    }
}
