//! Numbers without float noise: no number in any result file of the shipped studies (their
//! `run` and `simulate` outputs) has a run of six or more `0`s or `9`s after the decimal point,
//! and none is `inf` or `NaN` (README, "Numbers in the result files").

use std::path::{Path, PathBuf};
use std::process::Command;

use motorsizer::numfmt::is_noisy;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("motorsizer-numbers-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run_binary(args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_motorsizer"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Every noisy or non-finite number of `text` (CSV cells, JSON tokens) as `file:line: value`.
fn scan_text(file: &str, text: &str) -> Vec<String> {
    let separators = |c: char| c == ',' || c.is_whitespace() || "\"[]{}:".contains(c);
    text.lines()
        .enumerate()
        .flat_map(|(n, line)| {
            line.split(separators)
                .filter(|t| is_noisy(t))
                .map(move |t| format!("{file}:{}: {t}", n + 1))
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The noisy numbers of every CSV and JSON file under `dir`.
fn scan_dir(dir: &Path) -> Vec<String> {
    let mut found = Vec::new();
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "csv" || x == "json"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{}: no result files", dir.display());
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        found.extend(scan_text(&f.display().to_string(), &text));
    }
    found
}

fn assert_clean(dir: &Path) {
    let found = scan_dir(dir);
    assert!(
        found.is_empty(),
        "{} noisy numbers, first: {:#?}",
        found.len(),
        &found[..found.len().min(20)]
    );
}

fn run_study(study: &str) {
    let name = Path::new(study).file_stem().unwrap().to_str().unwrap();
    let dir = scratch(name);
    run_binary(&["run", study, "--out", dir.to_str().unwrap(), "--force"]);
    assert!(dir.join("designs.csv").is_file());
    assert_clean(&dir);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_scanner_finds_noise_and_non_finite_values() {
    let csv = "a,b,c\n1,58.699999999999996,x\n2,inf,3300.0000000000005\n3,58.7,\"NaN\"\n";
    let found = scan_text("s.csv", csv);
    assert_eq!(
        found,
        [
            "s.csv:2: 58.699999999999996",
            "s.csv:3: inf",
            "s.csv:3: 3300.0000000000005",
            "s.csv:4: NaN"
        ]
    );
    let json = "{\n  \"x\": 1999.9999999999998,\n  \"y\": [1e-7, 2000],\n  \"m\": \"info\"\n}";
    assert_eq!(scan_text("s.json", json), ["s.json:2: 1999.9999999999998"]);
}

#[test]
fn the_paper_study_writes_no_noise() {
    run_study("studies/paper-2018.toml");
}

#[test]
fn the_municipal_van_writes_no_noise() {
    run_study("studies/municipal-van.toml");
}

#[test]
fn the_refuse_truck_writes_no_noise() {
    run_study("studies/refuse-truck.toml");
}

/// The default study: ~2 min in a release build, too long for the debug suite
/// (`cargo test --release --test numbers -- --ignored`).
#[test]
#[ignore]
fn the_default_study_writes_no_noise() {
    run_study("studies/sweeper.toml");
}

#[test]
fn simulate_writes_no_noise() {
    for (study, drive, extra) in [
        ("studies/paper-2018.toml", "fan", &[][..]),
        ("studies/paper-2018.toml", "traction", &[][..]),
        (
            "studies/paper-2018.toml",
            "hydraulic",
            &["--motor", "emrax-208-hv-lc"][..],
        ),
        (
            "studies/refuse-truck.toml",
            "compactor",
            &["--motor", "emrax-268-hv-lc"][..],
        ),
    ] {
        let dir = scratch(drive);
        let mut args = vec![
            "simulate",
            study,
            "--drive",
            drive,
            "--out",
            dir.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        run_binary(&args);
        assert!(dir.join("trace.csv").is_file(), "{drive}");
        assert_clean(&dir);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
