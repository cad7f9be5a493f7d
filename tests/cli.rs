//! The binary, run as a user would: exit codes and messages for good and broken input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn motorsizer(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_motorsizer"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("motorsizer-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Runs every file of a corpus folder through `args(file)`; each must exit 2 with every
/// substring of its `.expect` file in the output, and none may panic.
fn corpus(dir: &str, ext: &str, args: impl Fn(&Path) -> Vec<String>) -> usize {
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != ext) {
            continue;
        }
        let a = args(&path);
        let out = motorsizer(&a.iter().map(String::as_str).collect::<Vec<_>>());
        let all = text(&out);
        assert_eq!(out.status.code(), Some(2), "{}: {all}", path.display());
        assert!(!all.contains("panicked"), "{}: {all}", path.display());
        let expect = std::fs::read_to_string(path.with_extension("expect")).unwrap();
        for needle in expect.lines().filter(|l| !l.trim().is_empty()) {
            assert!(
                all.contains(needle),
                "{}: lacks {needle:?}:\n{all}",
                path.display()
            );
        }
        n += 1;
    }
    n
}

#[test]
fn broken_catalogs_exit_2_with_located_messages() {
    let n = corpus("tests/data/bad_catalogs", "csv", |p| {
        vec!["catalog".into(), "check".into(), p.display().to_string()]
    });
    assert!(n >= 14, "only {n} broken catalogs");
}

#[test]
fn broken_studies_exit_2_with_located_messages() {
    let out = scratch("bad-studies");
    let n = corpus("tests/data/bad_studies", "toml", |p| {
        vec![
            "run".into(),
            p.display().to_string(),
            "--out".into(),
            out.display().to_string(),
        ]
    });
    assert!(n >= 20, "only {n} broken studies");
    assert!(!out.exists(), "a failed run must not write results");
}

#[test]
fn shipped_catalog_checks_out() {
    let out = motorsizer(&["catalog", "check", "catalogs/motors.csv"]);
    let all = text(&out);
    assert_eq!(out.status.code(), Some(0), "{all}");
    for role in ["traction", "fan", "hydraulic"] {
        assert!(all.contains(role), "{all}");
    }
}

#[test]
fn catalog_list_filters_by_role() {
    let out = motorsizer(&["catalog", "list", "--role", "fan"]);
    let all = text(&out);
    assert_eq!(out.status.code(), Some(0), "{all}");
    assert!(all.lines().count() > 2, "{all}");
    let bad = motorsizer(&["catalog", "list", "--role", "pump"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad).contains("traction, fan, hydraulic"));
}

#[test]
fn unknown_subcommand_and_missing_file_are_bad_input() {
    assert_eq!(motorsizer(&["frobnicate"]).status.code(), Some(2));
    let o = motorsizer(&["catalog", "check", "no/such/file.csv"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("no/such/file.csv"));
}

#[test]
fn every_subcommand_has_help() {
    for args in [
        vec!["--help"],
        vec!["run", "--help"],
        vec!["catalog", "--help"],
        vec!["catalog", "check", "--help"],
        vec!["catalog", "list", "--help"],
    ] {
        let o = motorsizer(&args);
        assert_eq!(o.status.code(), Some(0), "{args:?}");
        assert!(text(&o).contains("Usage"), "{args:?}");
    }
}
