//! The library without the command line: load a study and its catalog, run it, look at every
//! design as it streams past, and read the lightest drive set.
//!
//! ```text
//! cargo run --release --example library_run [STUDY]     # default: tests/data/studies/small.toml
//! ```

use std::collections::BTreeMap;
use std::path::PathBuf;

use motorsizer::catalog::Catalog;
use motorsizer::reference::SizingError;
use motorsizer::run::{RunResult, run};
use motorsizer::study::Study;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).map_or_else(
        || PathBuf::from("tests/data/studies/small.toml"),
        PathBuf::from,
    );
    let study = Study::load(&path)?;
    let catalog = Catalog::load(&study.catalog_path)?;

    // Every outcome arrives here in design order (the same for any thread count); a real
    // application would write it somewhere. Here: why the infeasible designs fail.
    let mut binding: BTreeMap<&str, usize> = BTreeMap::new();
    let result: RunResult = run::<SizingError>(
        &study,
        &catalog,
        &mut |o| {
            if !o.feasible() {
                *binding.entry(o.binding_check()).or_default() += 1;
            }
            Ok(())
        },
        &|_progress| {},
    )?;

    println!("{} designs", result.designs);
    for (d, r) in study.drives.iter().zip(&result.sweep.drives) {
        let c = r.counts;
        println!(
            "  {} ({}): {} feasible of {}",
            d.name,
            d.kind().as_str(),
            c.feasible,
            c.designs
        );
    }
    println!("infeasible designs by binding check: {binding:?}");
    match result.sets.chosen() {
        Some(set) => {
            let members = result.members(&set.key).unwrap_or_default();
            let names: Vec<String> = members
                .iter()
                .map(|o| format!("{} {}", study.drives[o.spec.drive].name, o.motor_id))
                .collect();
            let values: Vec<String> = (study.objectives.list().iter().zip(set.v))
                .map(|(o, x)| {
                    let (name, unit) = o.label();
                    format!("{name} {x:.2} {unit}")
                })
                .collect();
            println!(
                "chosen set (least {}): {}: {}",
                study.objectives.list()[0].label().0,
                values.join(", "),
                names.join(", ")
            );
        }
        None => println!("no feasible drive set"),
    }
    Ok(())
}
