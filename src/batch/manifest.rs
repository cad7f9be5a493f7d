//! `manifest.json` of a shard: what it was run from, which designs it holds, and its partial
//! per-drive Pareto fronts.
//!
//! ```json
//! {
//!   "format": "motorsizer-shard/1",
//!   "tool_version": "0.1.0",
//!   "study_name": "small",
//!   "study": { "path": "tests/data/studies/small.toml", "hash": "fnv1a64:…" },
//!   "catalog": { "path": "tests/data/studies/../../../catalogs/motors.csv", "hash": "fnv1a64:…" },
//!   "shard": { "index": 1, "count": 4 },
//!   "range": { "start": 6, "end": 9 },
//!   "designs": 3,
//!   "total_designs": 19,
//!   "cost": { "model": { "traction": 1200, "fan_periods": 3, "hydraulic": 1 }, "shard": 3600, "total": 14403 },
//!   "designs_csv": { "path": "designs.csv", "hash": "fnv1a64:…" },
//!   "counts": { "traction": { "designs": 3, "feasible": 2, "numerical": 0 }, … },
//!   "fronts": { "traction": [ { "design_id": 7, "objectives": [41.2, 9.8] } ], … }
//! }
//! ```
//!
//! Paths are as the shard was given them (the study) or as the study resolves them (the
//! catalog); the hashes ([`hash`](super::hash)) are what the merge compares. The fronts are
//! those of the shard's feasible designs in the study's objectives (`[objectives]`, in its
//! order); the merge recomputes every front from the rows and checks these against it.

use serde::{Deserialize, Serialize};

use crate::sweep::SweepResult;

use super::plan::CostModel;

/// The manifest format tag.
pub const FORMAT: &str = "motorsizer-shard/2";
/// The manifest's file name in a shard folder.
pub const FILE: &str = "manifest.json";

/// A file and the hash of its bytes.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileRef {
    /// Path.
    pub path: String,
    /// `fnv1a64:` and 16 hex digits.
    pub hash: String,
}

/// Index and count of a shard.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardRef {
    /// 0-based index.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

/// A half-open range of design ids.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct IdRange {
    /// First id.
    pub start: usize,
    /// One past the last id.
    pub end: usize,
}

/// The cost of a shard under the study's cost model.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Cost {
    /// The weights.
    pub model: CostModel,
    /// This shard's summed weight.
    pub shard: u64,
    /// The study's summed weight.
    pub total: u64,
}

/// Counts of one drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Counts {
    /// Designs evaluated.
    pub designs: usize,
    /// Designs feasible.
    pub feasible: usize,
    /// Designs that failed numerically.
    pub numerical: usize,
}

/// Counts per drive, in study order.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct DriveCountsByDrive(pub Vec<Counts>);

/// A member of a per-drive front.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrontPoint {
    /// Design id.
    pub design_id: usize,
    /// Its objective values, in the study's order.
    pub objectives: Vec<f64>,
}

/// The per-drive fronts, in study order.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Fronts(pub Vec<Vec<FrontPoint>>);

impl Fronts {
    /// The fronts of a sweep over `dims` objectives.
    pub fn of(s: &SweepResult, dims: usize) -> Fronts {
        Fronts(
            s.drives
                .iter()
                .map(|d| {
                    d.front
                        .iter()
                        .map(|(p, _)| FrontPoint {
                            design_id: p.key,
                            objectives: p.v[..dims].to_vec(),
                        })
                        .collect()
                })
                .collect(),
        )
    }
}

impl DriveCountsByDrive {
    /// The counts of a sweep.
    pub fn of(s: &SweepResult) -> DriveCountsByDrive {
        DriveCountsByDrive(
            s.drives
                .iter()
                .map(|d| Counts {
                    designs: d.counts.designs,
                    feasible: d.counts.feasible,
                    numerical: d.counts.numerical,
                })
                .collect(),
        )
    }
}

/// A shard's manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`FORMAT`].
    pub format: String,
    /// The motorsizer version that ran the shard.
    pub tool_version: String,
    /// The study's name.
    pub study_name: String,
    /// The study file as given to `shard`.
    pub study: FileRef,
    /// The catalog file as the study resolves it.
    pub catalog: FileRef,
    /// Which shard.
    pub shard: ShardRef,
    /// Its design ids.
    pub range: IdRange,
    /// Number of designs in the shard (`range.end - range.start`).
    pub designs: usize,
    /// Number of designs in the study.
    pub total_designs: usize,
    /// Expected cost.
    pub cost: Cost,
    /// The shard's rows (path relative to the shard folder).
    pub designs_csv: FileRef,
    /// Counts per drive.
    pub counts: DriveCountsByDrive,
    /// Per-drive Pareto fronts of the shard's designs.
    pub fronts: Fronts,
}
