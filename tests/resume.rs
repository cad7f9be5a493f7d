//! Interrupted runs: `kill -9` at a random point of a real run leaves no half-written output
//! file, and `--resume` ends with output byte-identical to an uninterrupted run. Output folders
//! of another study are never overwritten without `--force`.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const MEDIUM: &str = "tests/data/studies/medium.toml";
/// The result files compared byte for byte.
const FILES: [&str; 6] = common::RESULT_FILES;

fn motorsizer() -> Command {
    Command::new(env!("CARGO_BIN_EXE_motorsizer"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("motorsizer-resume-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run(study: &str, out: &Path, extra: &[&str]) -> std::process::Output {
    motorsizer()
        .args(["run", study, "--out"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

/// A pseudo-random fraction in [0, 1) from the clock: each test run kills at another point.
fn random_fraction() -> f64 {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .subsec_nanos();
    f64::from(nanos % 1_000_000) / 1_000_000.0
}

#[test]
fn a_killed_run_resumes_to_the_same_bytes() {
    let reference = scratch("reference");
    let t0 = Instant::now();
    let o = run(MEDIUM, &reference, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let full = t0.elapsed();

    let dir = scratch("killed");
    let partial = dir.join("designs.csv.partial");
    let rows = |p: &Path| std::fs::read(p).map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count());
    let mut killed_mid_run = false;
    for attempt in 0..6 {
        let _ = std::fs::remove_dir_all(&dir);
        let mut child = motorsizer()
            .args(["run", MEDIUM, "--out"])
            .arg(&dir)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Wait for the first completed block, then kill at a random point of the first half of
        // what is left of the run (as long as the uninterrupted one took); the last two
        // attempts kill at once, so a loaded machine cannot make every attempt late.
        let t = Instant::now();
        while rows(&partial) < 2 && t.elapsed() < full * 2 {
            std::thread::sleep(Duration::from_millis(2));
        }
        let left = full.saturating_sub(t.elapsed()).as_secs_f64();
        let f = if attempt < 4 {
            0.5 * random_fraction() / f64::from(1 + attempt)
        } else {
            0.0
        };
        std::thread::sleep(Duration::from_secs_f64(left * f));
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        if rows(&partial) >= 2 && !dir.join("summary.json").exists() {
            killed_mid_run = true;
            break;
        }
    }
    assert!(
        killed_mid_run,
        "could not kill the run while it was sweeping"
    );
    // Nothing half-written is in place: no final file exists, only the partial one.
    for f in FILES {
        assert!(!dir.join(f).exists(), "{f} exists after the kill");
    }
    // Without --resume the same study refuses, naming the way out.
    let o = run(MEDIUM, &dir, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--resume"));
    // --resume completes it, byte for byte as the uninterrupted run.
    let o = run(MEDIUM, &dir, &["--resume"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in FILES {
        assert!(
            std::fs::read(dir.join(f)).unwrap() == std::fs::read(reference.join(f)).unwrap(),
            "{f} differs after resuming"
        );
    }
    assert!(!dir.join("designs.csv.partial").exists());
}

#[test]
fn results_are_never_silently_overwritten() {
    let dir = scratch("guard");
    let small = "tests/data/studies/small.toml";
    assert!(run(small, &dir, &[]).status.success());
    let before = std::fs::read(dir.join("summary.json")).unwrap();
    // Another study: refused, exit 2, the folder's study named.
    let o = run("studies/paper-2018.toml", &dir, &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("\"small\"") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(std::fs::read(dir.join("summary.json")).unwrap(), before);
    // The same study again: refused too (complete results), unless resumed or forced.
    let o = run(small, &dir, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--force"));
    let o = run(small, &dir, &["--resume"]);
    assert!(o.status.success());
    assert_eq!(std::fs::read(dir.join("summary.json")).unwrap(), before);
    // --force overwrites with the other study's results.
    let o = run("studies/paper-2018.toml", &dir, &["--force"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_ne!(std::fs::read(dir.join("summary.json")).unwrap(), before);
}

/// Two runs started together into one empty folder (the issue's `medium & small`): the folder
/// is locked by whichever starts writing first, the other exits 2 naming the holder and writes
/// nothing, and the folder ends with one study's complete, consistent results. Then a lock
/// left by a killed run (its process gone) does not block the next run.
#[test]
fn concurrent_runs_into_one_folder_one_runs_the_other_is_refused() {
    let dir = scratch("concurrent");
    let small = "tests/data/studies/small.toml";
    let spawn = |study: &str| {
        motorsizer()
            .args(["run", study, "--out"])
            .arg(&dir)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn(MEDIUM), spawn(small));
    let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    let codes = [a.status.code(), b.status.code()];
    let winner = match codes {
        [Some(0), Some(2)] => "medium",
        [Some(2), Some(0)] => "small",
        _ => panic!(
            "{codes:?}: {} | {}",
            String::from_utf8_lossy(&a.stderr),
            String::from_utf8_lossy(&b.stderr)
        ),
    };
    let loser = if winner == "medium" { &b } else { &a };
    let err = String::from_utf8_lossy(&loser.stderr);
    assert!(
        err.contains("another motorsizer process") || err.contains("--force"),
        "{err}"
    );
    // The folder holds the winner's complete results and nothing of the loser's.
    let summary = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    assert!(summary.contains(&format!("\"{winner}\"")), "{winner}");
    let o = run(
        if winner == "medium" { MEDIUM } else { small },
        &dir,
        &["--resume"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(dir.join("summary.json")).unwrap(),
        summary,
        "the resumed (complete) run writes the same bytes: the folder was consistent"
    );
    assert!(!dir.join(".motorsizer.lock").exists(), "released on exit");
    // A stale lock of a process that is gone (on this host) is taken over.
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap();
    std::fs::write(
        dir.join(".motorsizer.lock"),
        format!("99999999 {}\n", host.trim()),
    )
    .unwrap();
    let o = run(small, &dir, &["--force"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // A live holder (this test process) blocks it: exit 2, the folder untouched.
    std::fs::write(
        dir.join(".motorsizer.lock"),
        format!("{} {}\n", std::process::id(), host.trim()),
    )
    .unwrap();
    let before = std::fs::read(dir.join("summary.json")).unwrap();
    let o = run(small, &dir, &["--force"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains(&std::process::id().to_string()));
    assert_eq!(std::fs::read(dir.join("summary.json")).unwrap(), before);
    let _ = std::fs::remove_dir_all(&dir);
}

/// An interrupted run's partial file whose first rows were deleted (ids 3, 4, …) is refused by
/// `--resume` (exit 2, the partial file named), not resumed into a file with ids 0–2 missing.
#[test]
fn a_partial_file_that_does_not_start_at_design_0_is_refused() {
    let dir = scratch("gap");
    let small = "tests/data/studies/small.toml";
    assert!(run(small, &dir, &[]).status.success());
    let text = std::fs::read_to_string(dir.join("designs.csv")).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines.drain(1..4);
    std::fs::write(dir.join("designs.csv.partial"), lines.join("\n") + "\n").unwrap();
    std::fs::remove_file(dir.join("designs.csv")).unwrap();
    let o = run(small, &dir, &["--resume"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("designs.csv.partial") && err.contains("not 0"),
        "{err}"
    );
    assert!(!dir.join("designs.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Result folders: a folder without the marker that holds a user's files is never written,
/// not even with `--force`; `--force` removes exactly the files the last run listed (no stale
/// plots of another study) and keeps the user's; a folder whose `report.html` is gone is not
/// "complete" and `--resume` writes it again, byte for byte; the temporary files of a killed
/// writer are removed on resume.
#[test]
fn result_folders_keep_users_files_and_force_removes_only_its_own() {
    let small = "tests/data/studies/small.toml";
    // A user's folder.
    let user = scratch("user");
    std::fs::create_dir_all(user.join("plots")).unwrap();
    std::fs::write(user.join("report.html"), "mine").unwrap();
    std::fs::write(user.join("plots/fig1.svg"), "mine").unwrap();
    for extra in [&[][..], &["--force"][..]] {
        let o = run(small, &user, extra);
        assert_eq!(o.status.code(), Some(2), "{extra:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("did not write") && err.contains("report.html"),
            "{err}"
        );
        assert_eq!(std::fs::read(user.join("report.html")).unwrap(), b"mine");
        assert_eq!(std::fs::read(user.join("plots/fig1.svg")).unwrap(), b"mine");
        assert!(!user.join("designs.csv").exists());
    }
    // A run of the paper study, then --force with the small one: none of the paper's plots
    // survive, a file the user put beside them does.
    let dir = scratch("force");
    assert!(run("studies/paper-2018.toml", &dir, &[]).status.success());
    let paper_plots: Vec<String> = std::fs::read_dir(dir.join("plots"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    std::fs::write(dir.join(".report.html.4242.tmp"), "half").unwrap();
    let o = run(small, &dir, &["--force"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let list: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("motorsizer-files.json")).unwrap()).unwrap();
    let listed: Vec<&str> = list["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["path"].as_str().unwrap())
        .collect();
    for p in &paper_plots {
        let rel = format!("plots/{p}");
        assert!(
            listed.contains(&rel.as_str()) || !dir.join(&rel).exists(),
            "stale {rel} of the paper study survived --force"
        );
    }
    assert_eq!(std::fs::read(dir.join("notes.txt")).unwrap(), b"mine");
    assert!(!dir.join(".report.html.4242.tmp").exists());
    // report.html removed: not complete; --resume writes it again, the same bytes.
    let report = std::fs::read(dir.join("report.html")).unwrap();
    std::fs::remove_file(dir.join("report.html")).unwrap();
    std::fs::write(dir.join("plots/.fig1.svg.4242.tmp"), "half").unwrap();
    let o = run(small, &dir, &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("report.html is missing") && err.contains("--resume"),
        "{err}"
    );
    let o = run(small, &dir, &["--resume"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(dir.join("report.html")).unwrap(), report);
    assert!(!dir.join("plots/.fig1.svg.4242.tmp").exists());
    let o = run(small, &dir, &[]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("already holds the complete results"));
    let _ = std::fs::remove_dir_all(&user);
    let _ = std::fs::remove_dir_all(&dir);
}
