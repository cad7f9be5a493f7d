//! Shards and their merge without a scheduler: four shards of the small study merged give the
//! bytes of a single `run`; missing, foreign and tampered shards are refused with their names;
//! the generated Slurm scripts work when run by hand; the cost plan and the associativity of
//! Pareto fronts.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use motorsizer::batch::plan::{self, CostModel};
use motorsizer::catalog::Catalog;
use motorsizer::optim::pareto::{Point, front};
use motorsizer::study::Study;
use motorsizer::sweep::Context;
use proptest::prelude::*;

const SMALL: &str = "tests/data/studies/small.toml";
/// The result files compared byte for byte.
const COMPARED: [&str; 6] = common::RESULT_FILES;
const SCHEDULER_VARS: [&str; 5] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_COUNT",
    "JOB_COMPLETION_INDEX",
    "AWS_BATCH_JOB_ARRAY_INDEX",
    "AWS_BATCH_JOB_ARRAY_SIZE",
];

fn motorsizer(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_motorsizer"));
    for v in SCHEDULER_VARS {
        c.env_remove(v);
    }
    c.args(args)
        .envs(env.iter().copied())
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

fn ok(o: Output) -> Output {
    assert!(o.status.success(), "{}", text(&o));
    o
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("motorsizer-batch-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A single run and the four shards of the small study (shared by the tests).
fn base() -> &'static (PathBuf, Vec<PathBuf>) {
    static DIRS: std::sync::OnceLock<(PathBuf, Vec<PathBuf>)> = std::sync::OnceLock::new();
    DIRS.get_or_init(|| {
        let run = scratch("run");
        ok(motorsizer(&["run", SMALL, "--out", s(&run)], &[]));
        let shards: Vec<PathBuf> = (0..4)
            .map(|i| {
                let d = scratch(&format!("shard-{i}"));
                ok(motorsizer(
                    &[
                        "shard",
                        SMALL,
                        "--shard",
                        &format!("{i}/4"),
                        "--jobs",
                        "1",
                        "--out",
                        s(&d),
                    ],
                    &[],
                ));
                d
            })
            .collect();
        (run, shards)
    })
}

fn assert_same_bytes(a: &Path, b: &Path) {
    for f in COMPARED {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(!x.is_empty(), "{f} is empty");
        assert!(x == y, "{f} differs: {} vs {}", a.display(), b.display());
    }
}

fn merge(dirs: &[&Path], out: &Path, extra: &[&str]) -> Output {
    let mut a = vec!["merge"];
    a.extend(dirs.iter().map(|d| s(d)));
    a.extend(["--out", s(out)]);
    a.extend(extra);
    motorsizer(&a, &[])
}

#[test]
fn four_shards_merge_to_the_bytes_of_a_single_run_in_any_order() {
    let (run, shards) = base();
    let out = scratch("merged");
    let d: Vec<&Path> = shards.iter().map(PathBuf::as_path).collect();
    ok(merge(&d, &out, &["--study", SMALL]));
    assert_same_bytes(run, &out);
    assert!(out.join("report.html").is_file());
    // Any order of the folders; the study taken from the manifests.
    let out2 = scratch("merged-reversed");
    let rev: Vec<&Path> = d.iter().rev().copied().collect();
    ok(merge(&rev, &out2, &[]));
    assert_same_bytes(run, &out2);
    // The shards' rows are the run's rows, cut at the manifests' ranges.
    let all = std::fs::read_to_string(run.join("designs.csv")).unwrap();
    let mut lines = all.lines();
    let header = lines.next().unwrap();
    let rows: Vec<&str> = lines.collect();
    for dir in shards {
        let m: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.join("manifest.json")).unwrap()).unwrap();
        let (a, b) = (
            m["range"]["start"].as_u64().unwrap() as usize,
            m["range"]["end"].as_u64().unwrap() as usize,
        );
        let mine = std::fs::read_to_string(dir.join("designs.csv")).unwrap();
        let mut expect = format!("{header}\n");
        for r in &rows[a..b] {
            expect.push_str(r);
            expect.push('\n');
        }
        assert_eq!(mine, expect, "{}", dir.display());
        assert_eq!(m["tool_version"], env!("CARGO_PKG_VERSION"));
        assert!(m["study"]["hash"].as_str().unwrap().starts_with("fnv1a64:"));
    }
}

#[test]
fn a_missing_or_unfinished_shard_is_refused_by_name() {
    let (_, shards) = base();
    let out = scratch("merged-missing");
    let o = merge(&[&shards[0], &shards[1], &shards[3]], &out, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("shard 2/4 is missing"), "{}", text(&o));
    assert!(!out.join("summary.json").exists());
    // A shard killed mid-run: its folder has rows but no manifest.
    let killed = scratch("killed");
    std::fs::create_dir_all(&killed).unwrap();
    std::fs::copy(shards[2].join("designs.csv"), killed.join("designs.csv")).unwrap();
    let o = merge(&[&shards[0], &shards[1], &killed, &shards[3]], &out, &[]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(
        t.contains(&format!("{}", killed.join("manifest.json").display())),
        "{t}"
    );
    assert!(t.contains("shard 2/4 is missing"), "{t}");
    assert!(!t.contains("panicked"), "{t}");
}

#[test]
fn a_shard_of_another_study_is_refused_by_name() {
    let (_, shards) = base();
    let foreign = scratch("foreign");
    // The last of 100 shards of the paper's study: a few cheap designs.
    ok(motorsizer(
        &[
            "shard",
            "studies/paper-2018.toml",
            "--shard",
            "99/100",
            "--out",
            s(&foreign),
        ],
        &[],
    ));
    let out = scratch("merged-foreign");
    let o = merge(
        &[&shards[0], &shards[1], &foreign, &shards[3]],
        &out,
        &["--study", SMALL],
    );
    let t = text(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(
        t.contains(&format!("{}: a shard of another study", foreign.display())),
        "{t}"
    );
    assert!(t.contains("shard 2/4 is missing"), "{t}");
    // Twice the same shard.
    let o = merge(&[&shards[0], &shards[1], &shards[1], &shards[3]], &out, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("shard 1/4 is given twice"),
        "{}",
        text(&o)
    );
}

#[test]
fn changed_rows_are_refused_by_name() {
    let (_, shards) = base();
    let bad = scratch("tampered");
    std::fs::create_dir_all(&bad).unwrap();
    for f in ["designs.csv", "manifest.json"] {
        std::fs::copy(shards[1].join(f), bad.join(f)).unwrap();
    }
    let csv = bad.join("designs.csv");
    let t = std::fs::read_to_string(&csv).unwrap();
    let cut = t[..t.len() - 1].rfind('\n').unwrap() + 1; // drop the last row
    std::fs::write(&csv, &t[..cut]).unwrap();
    let out = scratch("merged-tampered");
    let o = merge(&[&shards[0], &bad, &shards[2], &shards[3]], &out, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains(&format!("{}: hash", csv.display())),
        "{}",
        text(&o)
    );
}

#[test]
fn shard_ids_from_the_environment_and_bad_ones() {
    let (_, shards) = base();
    let d = scratch("auto");
    // Slurm resubmitting shard 1 alone: the array has one task, --shard-count keeps its place.
    ok(motorsizer(
        &[
            "shard",
            SMALL,
            "--shard",
            "auto",
            "--shard-count",
            "4",
            "--out",
            s(&d),
        ],
        &[
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "1"),
        ],
    ));
    for f in ["designs.csv", "manifest.json"] {
        assert!(
            std::fs::read(d.join(f)).unwrap() == std::fs::read(shards[1].join(f)).unwrap(),
            "{f}"
        );
    }
    let k8s = scratch("k8s");
    ok(motorsizer(
        &[
            "shard",
            SMALL,
            "--shard",
            "auto",
            "--shard-count",
            "4",
            "--out",
            s(&k8s),
        ],
        &[("JOB_COMPLETION_INDEX", "3")],
    ));
    assert!(
        std::fs::read(k8s.join("designs.csv")).unwrap()
            == std::fs::read(shards[3].join("designs.csv")).unwrap()
    );
    let aws = scratch("aws");
    ok(motorsizer(
        &["shard", SMALL, "--shard", "auto", "--out", s(&aws)],
        &[
            ("AWS_BATCH_JOB_ARRAY_INDEX", "0"),
            ("AWS_BATCH_JOB_ARRAY_SIZE", "4"),
        ],
    ));
    assert!(
        std::fs::read(aws.join("designs.csv")).unwrap()
            == std::fs::read(shards[0].join("designs.csv")).unwrap()
    );
    let nowhere = scratch("never");
    for (args, env, expect) in [
        (
            vec!["--shard", "auto"],
            vec![],
            "none of SLURM_ARRAY_TASK_ID",
        ),
        (
            vec!["--shard", "auto"],
            vec![("JOB_COMPLETION_INDEX", "1")],
            "--shard-count",
        ),
        (
            vec!["--shard", "auto"],
            vec![
                ("SLURM_ARRAY_TASK_ID", "x"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ],
            "SLURM_ARRAY_TASK_ID",
        ),
        (
            vec!["--shard", "auto"],
            vec![
                ("SLURM_ARRAY_TASK_ID", "4"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ],
            "not below",
        ),
        (vec!["--shard", "4/4"], vec![], "not below"),
        (vec!["--shard", "1/0"], vec![], "count is 0"),
        (vec!["--shard", "one"], vec![], "I/N"),
    ] {
        let mut a = vec!["shard", SMALL, "--out", s(&nowhere)];
        a.extend(args);
        let o = motorsizer(&a, &env);
        assert_eq!(o.status.code(), Some(2), "{a:?} {env:?}: {}", text(&o));
        assert!(text(&o).contains(expect), "{a:?}: {}", text(&o));
        assert!(!text(&o).contains("panicked"));
    }
    assert!(!nowhere.exists(), "a refused shard writes nothing");
}

#[test]
fn the_slurm_scripts_run_by_hand_give_the_same_bytes() {
    let (run, _) = base();
    let dir = scratch("slurm-scripts");
    let o = ok(motorsizer(
        &[
            "slurm",
            SMALL,
            "--shards",
            "4",
            "--partition",
            "debug",
            "--out",
            s(&dir),
        ],
        &[],
    ));
    assert!(text(&o).contains("submit with: bash"), "{}", text(&o));
    let job = std::fs::read_to_string(dir.join("job.sh")).unwrap();
    let exe = std::fs::canonicalize(env!("CARGO_BIN_EXE_motorsizer")).unwrap();
    for want in [
        "#SBATCH --array=0-3",
        "#SBATCH --partition=debug",
        "--shard auto --shard-count 4",
        s(&exe),
    ] {
        assert!(job.contains(want), "job.sh lacks {want}:\n{job}");
    }
    let submit = std::fs::read_to_string(dir.join("submit.sh")).unwrap();
    for want in [
        "sbatch --parsable",
        "--dependency=afterok:\"$array\"",
        "--kill-on-invalid-dep=yes",
    ] {
        assert!(submit.contains(want), "submit.sh lacks {want}:\n{submit}");
    }
    // Run the array's tasks and the merge as Slurm would, without Slurm.
    for k in 0..4 {
        let o = Command::new("bash")
            .arg(dir.join("job.sh"))
            .env("SLURM_ARRAY_TASK_ID", k.to_string())
            .env("SLURM_ARRAY_TASK_COUNT", "4")
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", text(&o));
    }
    let o = Command::new("bash")
        .arg(dir.join("merge.sh"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert_same_bytes(run, &dir.join("merged"));
    // Bad arguments.
    for (args, expect) in [
        (vec!["--shards", "0"], "--shards 0"),
        (
            vec!["--shards", "2", "--jobs-per-shard", "0"],
            "--jobs-per-shard 0",
        ),
        (vec!["--shards", "2", "--partition", "a b"], "--partition"),
    ] {
        let mut a = vec!["slurm", SMALL, "--out", s(&dir)];
        a.extend(args);
        let o = motorsizer(&a, &[]);
        assert_eq!(o.status.code(), Some(2), "{a:?}: {}", text(&o));
        assert!(text(&o).contains(expect), "{}", text(&o));
    }
}

#[test]
fn balanced_ranges_tile_the_small_study_and_beat_equal_counts() {
    let study = Study::load(Path::new(SMALL)).unwrap();
    let catalog = Catalog::load(&study.catalog_path).unwrap();
    let ctx = Context::new(&study, &catalog).unwrap();
    let model = CostModel::new(&study).unwrap();
    let w = model.weights(&ctx.space);
    assert_eq!(w.len(), ctx.space.len());
    for n in 1..=30 {
        let r = plan::balanced_ranges(&w, n);
        assert_eq!(r.len(), n);
        assert_eq!(r[0].start, 0);
        assert_eq!(r[n - 1].end, w.len());
        assert!(r.windows(2).all(|x| x[0].end == x[1].start), "{n}: {r:?}");
    }
    // Traction (road_profiles × mission_s = 1200 s each) dominates this study.
    let worst = |r: &[std::ops::Range<usize>]| r.iter().map(|x| plan::cost(&w, x)).max().unwrap();
    let (b, e) = (
        plan::balanced_ranges(&w, 4),
        plan::equal_count_ranges(w.len(), 4),
    );
    assert!(
        worst(&b) < worst(&e),
        "balanced {b:?} {} vs equal {e:?} {}",
        worst(&b),
        worst(&e)
    );
}

fn points(v: &[(u8, u8)], base: usize) -> Vec<Point<usize>> {
    v.iter()
        .enumerate()
        .map(|(k, &(a, b))| Point::two(f64::from(a), f64::from(b), base + k))
        .collect()
}

fn cat(mut x: Vec<Point<usize>>, y: Vec<Point<usize>>) -> Vec<Point<usize>> {
    x.extend(y);
    x
}

proptest! {
    /// front(A ∪ B ∪ C) = front(front(A) ∪ front(B) ∪ front(C)) = front(front(front(A) ∪
    /// front(B)) ∪ front(C)) = front(front(A) ∪ front(front(B) ∪ front(C))), ties included
    /// (small integer objectives make equal points common).
    #[test]
    fn pareto_fronts_merge_associatively(
        a in proptest::collection::vec((0u8..20, 0u8..20), 0..30),
        b in proptest::collection::vec((0u8..20, 0u8..20), 0..30),
        c in proptest::collection::vec((0u8..20, 0u8..20), 0..30),
    ) {
        let (a, b, c) = (points(&a, 0), points(&b, 100), points(&c, 200));
        let all = front(cat(cat(a.clone(), b.clone()), c.clone()));
        let (fa, fb, fc) = (front(a), front(b), front(c));
        let flat = front(cat(cat(fa.clone(), fb.clone()), fc.clone()));
        let left = front(cat(front(cat(fa.clone(), fb.clone())), fc.clone()));
        let right = front(cat(fa.clone(), front(cat(fb.clone(), fc.clone()))));
        let swapped = front(cat(cat(fc, fa), fb));
        prop_assert_eq!(&all, &flat);
        prop_assert_eq!(&all, &left);
        prop_assert_eq!(&all, &right);
        prop_assert_eq!(&all, &swapped);
    }
}

#[test]
fn shards_of_broken_studies_exit_2_and_write_nothing() {
    let out = scratch("bad-studies");
    let mut n = 0;
    for e in std::fs::read_dir("tests/data/bad_studies").unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let o = motorsizer(&["shard", s(&p), "--shard", "0/2", "--out", s(&out)], &[]);
        assert_eq!(o.status.code(), Some(2), "{}: {}", p.display(), text(&o));
        assert!(!text(&o).contains("panicked"), "{}", text(&o));
        assert!(
            !out.exists(),
            "{}: a refused shard writes nothing",
            p.display()
        );
        n += 1;
    }
    assert!(n >= 20, "{n}");
}

/// `run --shard I/N` is the same as `shard --shard I/N`.
#[test]
fn run_with_shard_is_the_shard_command() {
    let base = std::env::temp_dir().join(format!("motorsizer-runshard-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    for (cmd, dir) in [("run", "a"), ("shard", "b")] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_motorsizer"))
            .args([
                cmd,
                "tests/data/studies/small.toml",
                "--shard",
                "1/3",
                "--out",
            ])
            .arg(base.join(dir))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    for f in ["designs.csv", "manifest.json"] {
        assert_eq!(
            std::fs::read(base.join("a").join(f)).unwrap(),
            std::fs::read(base.join("b").join(f)).unwrap(),
            "{f}"
        );
    }
    std::fs::remove_dir_all(&base).unwrap();
}

/// `merge --out` into one of its own shard folders would overwrite that shard's rows while it
/// reads them: refused (exit 2), the shard untouched; a shard folder held by another writer is
/// refused naming the holder.
#[test]
fn merge_never_writes_into_one_of_its_inputs_or_a_locked_folder() {
    let (_, shards) = base();
    let d: Vec<&Path> = shards.iter().map(PathBuf::as_path).collect();
    let before = std::fs::read(shards[1].join("designs.csv")).unwrap();
    let o = merge(&d, &shards[1], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("one of the shard folders"),
        "{}",
        text(&o)
    );
    assert_eq!(
        std::fs::read(shards[1].join("designs.csv")).unwrap(),
        before
    );
    let out = scratch("merged-locked");
    std::fs::create_dir_all(&out).unwrap();
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap();
    std::fs::write(
        out.join(".motorsizer.lock"),
        format!("{} {}\n", std::process::id(), host.trim()),
    )
    .unwrap();
    let o = merge(&d, &out, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("another motorsizer process"),
        "{}",
        text(&o)
    );
    assert!(!out.join("designs.csv").exists());
    let _ = std::fs::remove_dir_all(&out);
}

/// `shard --out` over a complete run is refused (it used to replace the run's `designs.csv`
/// with the shard's rows, exit 0), as is `merge --out` over another study's run; a merge
/// into its own earlier merge replaces it with the same bytes, and leaves a run's folder
/// (`run --resume` there reproduces it).
#[test]
fn shard_and_merge_respect_the_folders_of_runs() {
    let (run, shards) = base();
    let before = std::fs::read(run.join("designs.csv")).unwrap();
    let o = motorsizer(&["shard", SMALL, "--shard", "0/4", "--out", s(run)], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("holds the results of a run"),
        "{}",
        text(&o)
    );
    assert_eq!(std::fs::read(run.join("designs.csv")).unwrap(), before);
    let d: Vec<&Path> = shards.iter().map(PathBuf::as_path).collect();
    let paper = scratch("paper-run");
    ok(motorsizer(
        &["run", "studies/paper-2018.toml", "--out", s(&paper)],
        &[],
    ));
    let paper_summary = std::fs::read(paper.join("summary.json")).unwrap();
    let o = merge(&d, &paper, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("holds results of study"), "{}", text(&o));
    assert_eq!(
        std::fs::read(paper.join("summary.json")).unwrap(),
        paper_summary
    );
    let out = scratch("merged-twice");
    ok(merge(&d, &out, &[]));
    ok(merge(&d, &out, &[]));
    assert_same_bytes(run, &out);
    ok(motorsizer(
        &["run", SMALL, "--out", s(&out), "--resume"],
        &[],
    ));
    assert_same_bytes(run, &out);
    let _ = std::fs::remove_dir_all(&paper);
    let _ = std::fs::remove_dir_all(&out);
}
