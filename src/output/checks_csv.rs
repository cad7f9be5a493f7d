//! `checks.csv`: every check of every design, one row each (`design_id, drive, check, unit,
//! required, available, margin, pass`), the tidy form spreadsheets and pandas filter best.
//! Written from the complete `designs.csv` (streamed, row by row, through the one schema of
//! [`super::designs_csv`]), so a run, a resumed run and a merge of shards give the same bytes.
//! Numbers as in `designs.csv` ([`crate::numfmt::fmt`]); an unbounded value or margin (a zero
//! requirement) is an empty cell, its reason in the design's `message` there.

use std::path::Path;

use super::{OutputError, designs_csv};
use crate::numfmt::fmt;
use crate::sweep::Context;

/// The header of `checks.csv`.
pub const HEADER: [&str; 8] = [
    "design_id",
    "drive",
    "check",
    "unit",
    "required",
    "available",
    "margin",
    "pass",
];

/// Writes `out` from the complete `designs` file of the run of `ctx`: streamed to a
/// temporary file beside it, synced and renamed, so memory does not grow with the designs and
/// a crash never leaves a half-written file.
pub fn write(designs: &Path, out: &Path, ctx: &Context<'_>) -> Result<(), OutputError> {
    let err = |e: &dyn std::fmt::Display| OutputError::Serialize {
        path: out.display().to_string(),
        message: e.to_string(),
    };
    let tmp = out.with_file_name(format!(".checks.csv.{}.tmp", std::process::id()));
    let io = |e: std::io::Error| OutputError::Io {
        path: tmp.display().to_string(),
        source: e,
    };
    let file = std::fs::File::create(&tmp).map_err(io)?;
    let mut w = csv::Writer::from_writer(std::io::BufWriter::new(file));
    let result = (|| {
        w.write_record(HEADER).map_err(|e| err(&e))?;
        designs_csv::for_each_outcome(designs, &ctx.space, &ctx.study.drives, ctx.catalog, |o| {
            let drive = &ctx.study.drives[o.spec.drive].name;
            let id = o.id.map_or(String::new(), |i| i.to_string());
            for c in &o.checks {
                w.write_record([
                    id.as_str(),
                    drive,
                    c.name(),
                    c.unit().suffix(),
                    &fmt(c.required),
                    &fmt(c.available),
                    &fmt(c.margin()),
                    &c.passed().to_string(),
                ])
                .map_err(|e| e.to_string())?;
            }
            Ok(())
        })
        .map_err(|e| err(&e))?;
        let file = w
            .into_inner()
            .map_err(|e| err(&e))?
            .into_inner()
            .map_err(|e| err(&e.into_error()))?;
        file.sync_all().map_err(io)?;
        std::fs::rename(&tmp, out).map_err(|e| OutputError::Io {
            path: out.display().to_string(),
            source: e,
        })
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
