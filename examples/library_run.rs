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
use motorsizer::sweep::Drive;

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
    for d in Drive::ALL {
        let c = result.sweep.counts(d);
        println!("  {d:?}: {} feasible of {}", c.feasible, c.designs);
    }
    println!("infeasible designs by binding check: {binding:?}");
    match result.sets.min_mass() {
        Some(set) => {
            let (t, f, h) = set.key;
            let motor = |d: Drive, id: usize| {
                result
                    .front_outcome(d, id)
                    .map_or("?", |o| o.motor_id.as_str())
                    .to_string()
            };
            println!(
                "lightest set: {:.1} kg, {:.2} kWh per shift: traction {}, fan {}, pump {}",
                set.a,
                set.b,
                motor(Drive::Traction, t),
                motor(Drive::Fan, f),
                motor(Drive::Hydraulic, h)
            );
        }
        None => println!("no feasible drive set"),
    }
    Ok(())
}
