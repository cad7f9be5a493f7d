//! The README's walk-through holds: an empty study names its three required keys, and the
//! finished study of the README validates, sweeps the designs the README counts and trades
//! motor mass against energy per shift.

use std::path::Path;
use std::process::Command;

use motorsizer::catalog::Catalog;
use motorsizer::study::Study;

/// The ```toml block of the README's walk-through (the one that defines `name = "my-van"`).
fn walk_through_study() -> String {
    let readme = std::fs::read_to_string("README.md").unwrap();
    readme
        .split("```toml\n")
        .skip(1)
        .filter_map(|b| b.split("```").next())
        .find(|b| b.contains("name = \"my-van\""))
        .expect("the README has the walk-through study")
        .to_string()
}

#[test]
fn an_empty_study_names_its_required_keys() {
    let dir = std::env::temp_dir().join(format!("motorsizer-readme-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let empty = dir.join("my-van.toml");
    std::fs::write(&empty, "").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_motorsizer"))
        .arg("run")
        .arg(&empty)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    for key in ["key `name`", "key `catalog`", "key `drive`"] {
        assert!(err.contains(key), "{key} in {err}");
    }
}

#[test]
fn the_walk_through_study_runs_and_trades_mass_against_energy() {
    let text = walk_through_study();
    let study = Study::from_toml("my-van.toml", &text, Path::new(".")).unwrap();
    let catalog = Catalog::load(&study.catalog_path).unwrap();
    let r = motorsizer::run::run::<motorsizer::reference::SizingError>(
        &study,
        &catalog,
        &mut |_| Ok(()),
        &|_| {},
    )
    .unwrap();
    // The README: 278 designs, 259 of them traction (37 motors x 7 ratios), 19 pump motors.
    assert_eq!(r.designs, 278);
    assert_eq!(r.sweep.drives[0].counts.designs, 259);
    assert_eq!(r.sweep.drives[1].counts.designs, 19);
    assert!(r.sets.front.len() >= 2, "a trade-off: {:?}", r.sets.front);
    let (first, last) = (&r.sets.front[0], r.sets.front.last().unwrap());
    assert!(first.v[0] < last.v[0] && first.v[1] > last.v[1]);
}
