//! The paper's published numbers, for the side-by-side comparison of the paper study.
//!
//! Each entry names the `summary.json` key it is compared with, the paper's figure as printed,
//! and how a computed value is judged against it: within a tolerance (the printed precision)
//! or beyond a bound (the paper's "more than 14 %"). See `docs/paper-errata.md` for why some
//! printed figures are only reproduced under a particular reading of the text.

use serde::Serialize;

/// How the computed value is compared with the paper's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Relation {
    /// |computed − paper| ≤ tolerance.
    Within {
        /// Absolute tolerance, in the key's unit.
        tolerance: f64,
    },
    /// computed > paper ("more than").
    GreaterThan,
}

/// One published figure of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PaperValue {
    /// The dotted `summary.json` key.
    pub key: &'static str,
    /// The figure as printed, in the key's unit.
    pub value: f64,
    /// How to judge the computed value.
    pub relation: Relation,
    /// Where the paper states it.
    pub source: &'static str,
}

/// Every published figure the paper study reproduces.
pub const PAPER_VALUES: &[PaperValue] = &[
    PaperValue {
        key: "traction.gradeability_cont_pct",
        value: 14.0,
        relation: Relation::GreaterThan,
        source: "section 2.1: \"more than 14 % continuously\"",
    },
    PaperValue {
        key: "traction.gradeability_peak_pct",
        value: 30.0,
        relation: Relation::GreaterThan,
        source: "section 2.1: \"more than 30 % intermittently\"",
    },
    PaperValue {
        key: "traction.top_speed_kmh",
        value: 50.0,
        relation: Relation::GreaterThan,
        source: "Table 1: v_max = 50 km/h (a requirement)",
    },
    PaperValue {
        key: "fan.k1_nms2_per_rad2",
        value: 2.94e-4,
        relation: Relation::Within {
            tolerance: 0.005e-4,
        },
        source: "eq. (5)",
    },
    PaperValue {
        key: "fan.k2_nms2_per_rad2",
        value: 2.06e-4,
        relation: Relation::Within {
            tolerance: 0.005e-4,
        },
        source: "eq. (5)",
    },
    PaperValue {
        key: "fan.rms_torque_nm",
        value: 27.85,
        relation: Relation::Within { tolerance: 0.05 },
        source: "section 3.3, at 3300 min^-1",
    },
    PaperValue {
        key: "fan.n_max_rpm",
        value: 3424.0,
        relation: Relation::Within { tolerance: 2.0 },
        source: "section 3.2, rated motor torque 30 Nm",
    },
    PaperValue {
        key: "fan.inertia_kgm2",
        value: 1.0,
        relation: Relation::Within { tolerance: 0.05 },
        source: "section 3.2: \"around 1 kgm2\"",
    },
    PaperValue {
        key: "fan.accel_time_fraction",
        value: 0.02,
        relation: Relation::Within { tolerance: 0.001 },
        source: "section 3.2: acceleration lasts 2 % of the period",
    },
    PaperValue {
        key: "hydraulic.p_rms_intermittent_kw",
        value: 0.63,
        relation: Relation::Within { tolerance: 0.01 },
        source: "section 4.1, P_RMS,I",
    },
    PaperValue {
        key: "hydraulic.p_peak_intermittent_kw",
        value: 4.59,
        relation: Relation::Within { tolerance: 0.01 },
        source: "section 4.1, P_MAX,I",
    },
    PaperValue {
        key: "hydraulic.p_rms_continuous_kw",
        value: 7.74,
        relation: Relation::Within { tolerance: 0.01 },
        source: "section 4.1, P_RMS,C",
    },
    PaperValue {
        key: "hydraulic.p_rms_total_kw",
        value: 8.37,
        relation: Relation::Within { tolerance: 0.01 },
        source: "eq. (12), P_RMS",
    },
];

/// One row of the comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// The dotted `summary.json` key.
    pub key: &'static str,
    /// The paper's figure.
    pub paper: f64,
    /// Ours (`None` if the study did not compute it).
    pub computed: Option<f64>,
    /// computed − paper.
    pub difference: Option<f64>,
    /// How they are judged.
    pub relation: Relation,
    /// Whether ours agrees with the paper under `relation`.
    pub agrees: bool,
    /// Where the paper states it.
    pub source: &'static str,
}

/// Compares every [`PAPER_VALUES`] entry with the value `lookup` gives for its key.
pub fn compare(lookup: impl Fn(&str) -> Option<f64>) -> Vec<Comparison> {
    PAPER_VALUES
        .iter()
        .map(|p| {
            let computed = lookup(p.key);
            let agrees = computed.is_some_and(|c| match p.relation {
                Relation::Within { tolerance } => (c - p.value).abs() <= tolerance,
                Relation::GreaterThan => c > p.value,
            });
            Comparison {
                key: p.key,
                paper: p.value,
                computed,
                difference: computed.map(|c| c - p.value),
                relation: p.relation,
                agrees,
                source: p.source,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comparison_judges_both_relations() {
        let rows = compare(|k| match k {
            "fan.rms_torque_nm" => Some(27.90),
            "traction.gradeability_cont_pct" => Some(13.9),
            _ => None,
        });
        let get = |k: &str| rows.iter().find(|r| r.key == k).unwrap();
        assert!(get("fan.rms_torque_nm").agrees);
        assert!(!get("traction.gradeability_cont_pct").agrees);
        assert!(
            !get("fan.k1_nms2_per_rad2").agrees,
            "missing values never agree"
        );
        let d = get("fan.rms_torque_nm").difference.unwrap();
        assert!((d - 0.05).abs() < 1e-12);
    }
}
