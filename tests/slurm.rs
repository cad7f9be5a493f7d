//! The small study on a real Slurm cluster on localhost: started by
//! `scripts/slurm-local-cluster.sh` (needs root and Debian's slurmd slurmctld slurm-client
//! munge, which `scripts/test.sh` installs), submitted as a 4-shard job array plus the merge
//! job by `motorsizer slurm --submit`; the merged files must be byte-identical to a local
//! `run`. Then one shard is cancelled: the dependent merge job is cancelled, `merge` refuses
//! naming the missing shard, and that shard rerun alone (`resubmit.sh 2`, i.e.
//! `sbatch --array=2 job.sh` plus the merge) completes the study with the same bytes.
//! The test stops exactly the daemons the script started (by the PIDs it recorded). When Slurm
//! cannot be started the test fails: it never skips.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

const SMALL: &str = "tests/data/studies/small.toml";
const COMPARED: [&str; 4] = ["designs.csv", "pareto.csv", "best.csv", "summary.json"];
const SCRIPT: &str = "scripts/slurm-local-cluster.sh";

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// The cluster: stopped (by recorded PIDs) when dropped, also when the test fails.
struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
}

impl Cluster {
    fn start(dir: PathBuf) -> Cluster {
        let o = Command::new("bash")
            .arg(SCRIPT)
            .arg("start")
            .arg(&dir)
            .output()
            .unwrap_or_else(|e| panic!("cannot run bash {SCRIPT}: {e}"));
        let cluster = Cluster {
            conf: dir.join("slurm.conf"),
            dir,
        };
        assert!(
            o.status.success(),
            "Slurm could not be started on localhost by {SCRIPT} (needs root and Debian's \
             slurmd slurmctld slurm-client munge: run scripts/test.sh, which installs them):\n{}",
            text(&o)
        );
        eprintln!("{}", text(&o));
        cluster
    }

    /// A command with this cluster's SLURM_CONF.
    fn cmd(&self, program: &str) -> Command {
        let mut c = Command::new(program);
        c.env("SLURM_CONF", &self.conf);
        for v in [
            "SLURM_ARRAY_TASK_ID",
            "SLURM_ARRAY_TASK_COUNT",
            "SLURM_JOB_ID",
        ] {
            c.env_remove(v);
        }
        c
    }

    fn run(&self, program: &str, args: &[&str]) -> String {
        let o = self.cmd(program).args(args).output().unwrap();
        assert!(o.status.success(), "{program} {args:?}: {}", text(&o));
        String::from_utf8_lossy(&o.stdout).trim().to_string()
    }

    fn sbatch(&self, args: &[&str]) -> String {
        let mut a = vec!["--parsable"];
        a.extend(args);
        let id = self.run("sbatch", &a);
        id.split(';').next().unwrap().to_string()
    }

    /// The state of a job (of an array: of each task), from scontrol.
    fn states(&self, job: &str) -> Vec<String> {
        let o = self
            .cmd("scontrol")
            .args(["show", "job", "-o", job])
            .output()
            .unwrap();
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .filter_map(|l| {
                l.split_whitespace()
                    .find_map(|w| w.strip_prefix("JobState="))
                    .map(String::from)
            })
            .collect()
    }

    /// Waits until no task of `jobs` is pending or running; panics after `limit`.
    fn wait(&self, jobs: &[&str], limit: Duration) {
        let t0 = Instant::now();
        loop {
            let busy = jobs.iter().any(|j| {
                let s = self.states(j);
                s.is_empty()
                    || s.iter().any(|x| {
                        [
                            "PENDING",
                            "RUNNING",
                            "CONFIGURING",
                            "COMPLETING",
                            "SUSPENDED",
                        ]
                        .contains(&x.as_str())
                    })
            });
            if !busy {
                return;
            }
            assert!(
                t0.elapsed() < limit,
                "jobs {jobs:?} not done after {limit:?}: {:?}\n{}",
                jobs.iter().map(|j| self.states(j)).collect::<Vec<_>>(),
                self.logs()
            );
            std::thread::sleep(Duration::from_millis(300));
        }
    }

    fn logs(&self) -> String {
        let mut s = String::new();
        for f in ["log/slurmctld.log"] {
            if let Ok(t) = std::fs::read_to_string(self.dir.join(f)) {
                let lines: Vec<&str> = t.lines().collect();
                s.push_str(&lines[lines.len().saturating_sub(30)..].join("\n"));
            }
        }
        s
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        match Command::new("bash")
            .arg(SCRIPT)
            .arg("stop")
            .arg(&self.dir)
            .output()
        {
            Ok(o) => eprintln!("{}", text(&o)),
            Err(e) => eprintln!("cannot stop the cluster in {}: {e}", self.dir.display()),
        }
    }
}

fn motorsizer(c: &Cluster, args: &[&str]) -> Output {
    c.cmd(env!("CARGO_BIN_EXE_motorsizer"))
        .args(args)
        .output()
        .unwrap()
}

fn same_bytes(a: &Path, b: &Path) {
    for f in COMPARED {
        let x = std::fs::read(a.join(f)).unwrap_or_else(|e| panic!("{}: {e}", a.join(f).display()));
        let y = std::fs::read(b.join(f)).unwrap_or_else(|e| panic!("{}: {e}", b.join(f).display()));
        assert!(!x.is_empty(), "{f} is empty");
        assert!(x == y, "{f} differs: {} vs {}", a.display(), b.display());
    }
}

fn job_ids(stdout: &str) -> (String, String) {
    let get = |k: &str| {
        stdout
            .lines()
            .find_map(|l| l.strip_prefix(k))
            .unwrap_or_else(|| panic!("no {k} in:\n{stdout}"))
            .to_string()
    };
    (get("array_job="), get("merge_job="))
}

#[test]
fn a_study_sharded_on_slurm_merges_to_the_bytes_of_a_local_run() {
    let t0 = Instant::now();
    let root = std::env::temp_dir().join(format!("motorsizer-slurm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).unwrap();
    let cluster = Cluster::start(root.join("cluster"));
    let started = t0.elapsed();

    let local = root.join("local");
    let o = motorsizer(&cluster, &["run", SMALL, "--out", local.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));

    // 1. The array and the dependent merge, submitted by motorsizer itself.
    let a = root.join("a");
    let o = motorsizer(
        &cluster,
        &[
            "slurm",
            SMALL,
            "--shards",
            "4",
            "--partition",
            "debug",
            "--out",
            a.to_str().unwrap(),
            "--submit",
        ],
    );
    assert!(o.status.success(), "{}", text(&o));
    let (array, merge) = job_ids(&String::from_utf8_lossy(&o.stdout));
    cluster.wait(&[&array, &merge], Duration::from_secs(300));
    assert!(
        cluster.states(&array).iter().all(|s| s == "COMPLETED"),
        "{:?}",
        cluster.states(&array)
    );
    assert_eq!(cluster.states(&merge), ["COMPLETED"], "{}", cluster.logs());
    same_bytes(&local, &a.join("merged"));
    let first = t0.elapsed();

    // 2. Shard 2 cancelled (scancel): the merge job is cancelled with it, merge refuses.
    let b = root.join("b");
    let o = motorsizer(
        &cluster,
        &[
            "slurm",
            SMALL,
            "--shards",
            "4",
            "--out",
            b.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", text(&o));
    let job = b.join("job.sh");
    let array = cluster.sbatch(&["--hold", job.to_str().unwrap()]);
    cluster.run("scancel", &[&format!("{array}_2")]);
    cluster.run("scontrol", &["release", &array]);
    let merge = cluster.sbatch(&[
        &format!("--dependency=afterok:{array}"),
        "--kill-on-invalid-dep=yes",
        b.join("merge.sh").to_str().unwrap(),
    ]);
    cluster.wait(&[&array, &merge], Duration::from_secs(120));
    // scontrol lists the tasks that ran; the one cancelled while pending is gone.
    let states = cluster.states(&array);
    assert_eq!(states, ["COMPLETED"; 3], "{}", cluster.logs());
    assert_eq!(cluster.states(&merge), ["CANCELLED"]);
    assert!(!b.join("merged/summary.json").exists());
    assert!(!b.join("shard-2/manifest.json").exists());
    let dirs: Vec<String> = (0..4)
        .map(|k| b.join(format!("shard-{k}")).display().to_string())
        .collect();
    let mut args = vec!["merge"];
    args.extend(dirs.iter().map(String::as_str));
    let check = b.join("check");
    args.extend(["--out", check.to_str().unwrap()]);
    let o = motorsizer(&cluster, &args);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(t.contains(&format!("{}/manifest.json", dirs[2])), "{t}");
    assert!(t.contains("shard 2/4 is missing"), "{t}");

    // 3. Shard 2 rerun alone (sbatch --array=2 job.sh) and the merge after it.
    let o = cluster
        .cmd("bash")
        .arg(b.join("resubmit.sh"))
        .arg("2")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let (array, merge) = job_ids(&String::from_utf8_lossy(&o.stdout));
    cluster.wait(&[&array, &merge], Duration::from_secs(120));
    assert_eq!(cluster.states(&merge), ["COMPLETED"], "{}", cluster.logs());
    same_bytes(&local, &b.join("merged"));
    eprintln!(
        "slurm test: cluster up in {:.1} s, array + merge done at {:.1} s, all in {:.1} s",
        started.as_secs_f64(),
        first.as_secs_f64(),
        t0.elapsed().as_secs_f64()
    );
    drop(cluster);
    let _ = std::fs::remove_dir_all(&root);
}
