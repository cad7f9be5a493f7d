//! Helpers shared by the subcommands (`run`, `shard`, `merge`, `slurm`): loading the inputs,
//! the worker pool, the progress bar and the exit code of a batch error.

use std::path::Path;

use indicatif::{ProgressBar, ProgressStyle};
use motorsizer::batch::BatchError;
use motorsizer::catalog::Catalog;
use motorsizer::study::Study;

use super::Failure;

/// The study at `path` and its catalog; study and catalog warnings go to standard error.
pub fn load(path: &Path) -> Result<(Study, Catalog), Failure> {
    let study = Study::load(path).map_err(Failure::bad_input)?;
    for w in study.warnings() {
        eprintln!("warning: {}: {w}", path.display());
    }
    let catalog = Catalog::load(&study.catalog_path).map_err(Failure::bad_input)?;
    for w in catalog.warnings() {
        eprintln!("warning: {w}");
    }
    Ok((study, catalog))
}

/// Bytes of `designs.csv` plus `checks.csv` per design (the default study: 17.0 MB for
/// 12 718 designs on 2026-12-21).
const BYTES_PER_DESIGN: f64 = 1_340.0;

/// Designs per second and core (the default study's mix of traction, fan and pump designs on
/// the 2-core CI machine: 300 designs/s on 2 threads).
const DESIGNS_PER_CORE_S: f64 = 150.0;

/// A study of more designs than `--max-designs` is refused by `run` before anything runs,
/// with its count and an estimate of time and disk (`shard` and `slurm`, which spread the
/// work over a cluster, are not bounded by it).
pub fn check_size(path: &Path, study: &Study, catalog: &Catalog) -> Result<(), Failure> {
    let Ok(space) = motorsizer::sweep::DesignSpace::new(study, catalog) else {
        // The run reports the study's error itself.
        return Ok(());
    };
    let (n, max) = (space.len(), super::max_designs());
    if n as u64 <= max {
        return Ok(());
    }
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let hours = n as f64 / (DESIGNS_PER_CORE_S * cores as f64) / 3600.0;
    let gb = n as f64 * BYTES_PER_DESIGN / 1e9;
    Err(Failure::bad_input(format!(
        "{}: {n} designs, more than --max-designs {max}: about {hours:.1} h on {cores} cores \
         and {gb:.1} GB of designs.csv and checks.csv; narrow the sweep, shard it over a \
         cluster (docs/cluster.md), or raise --max-designs to run it here",
        path.display()
    )))
}

/// The most worker threads `--jobs` accepts.
pub const MAX_JOBS: usize = 1024;

/// A rayon pool of `jobs` threads (default: all cores, at most [`MAX_JOBS`]).
pub fn pool(jobs: Option<usize>) -> Result<rayon::ThreadPool, Failure> {
    if jobs == Some(0) {
        return Err(Failure::bad_input("--jobs 0: expected at least 1 thread"));
    }
    if let Some(n) = jobs.filter(|&n| n > MAX_JOBS) {
        return Err(Failure::bad_input(format!(
            "--jobs {n}: expected at most {MAX_JOBS} threads (the results are the same for \
             any number; more threads than cores only add overhead)"
        )));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .map_err(Failure::other)
}

/// Seconds between two progress lines when standard error is not a terminal (a log file, a
/// pipe, a batch scheduler's output).
pub const PROGRESS_LINE_INTERVAL_S: f64 = 10.0;

/// The sweep's progress on standard error: a bar on a terminal; otherwise one line at most
/// every [`PROGRESS_LINE_INTERVAL_S`] (designs done, rate, estimated time left) and a last
/// line when the sweep is done (designs, rate, time taken), so a short run says so too. Both
/// estimate the time left from each design's expected cost ([`motorsizer::sweep::cost`]), not
/// from the count of designs: the costly traction designs come first.
pub struct Progress {
    bar: Option<ProgressBar>,
    started: std::time::Instant,
    /// When the last line was printed, and the furthest progress seen with its time, s.
    last_line: std::sync::Mutex<(
        std::time::Instant,
        Option<(motorsizer::sweep::Progress, f64)>,
    )>,
    interval: std::time::Duration,
}

impl Progress {
    /// A reporter for this process's standard error, with a line at most every
    /// `line_interval_s` when it is not a terminal (finite and ≥ 0, else bad input).
    pub fn new(line_interval_s: f64) -> Result<Progress, Failure> {
        use std::io::IsTerminal as _;
        if !(line_interval_s.is_finite() && line_interval_s >= 0.0) {
            return Err(Failure::bad_input(format!(
                "--progress-every-s: {line_interval_s} is not valid: expected a finite number of \
                 seconds ≥ 0"
            )));
        }
        let bar = if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(0);
            bar.set_style(
                ProgressStyle::with_template("{spinner} {bar:40} {msg}").map_err(Failure::other)?,
            );
            Some(bar)
        } else {
            None
        };
        let now = std::time::Instant::now();
        Ok(Progress {
            bar,
            started: now,
            last_line: std::sync::Mutex::new((now, None)),
            interval: std::time::Duration::from_secs_f64(line_interval_s),
        })
    }

    /// Reports `p` (called from the worker threads).
    pub fn update(&self, p: motorsizer::sweep::Progress) {
        let Ok(mut last) = self.last_line.lock() else {
            return;
        };
        let now = std::time::Instant::now();
        let elapsed = now.duration_since(self.started).as_secs_f64();
        let (last_line, furthest) = &mut *last;
        if furthest.is_none_or(|(f, _)| p.done > f.done) {
            *furthest = Some((p, elapsed));
        }
        let left = p.seconds_left(elapsed);
        if let Some(bar) = &self.bar {
            bar.set_length(p.work_total);
            bar.set_position(p.work_done);
            bar.set_message(format!(
                "{}/{} designs  {}",
                p.done,
                p.total,
                left.map_or(String::new(), |s| format!("about {s:.0} s left"))
            ));
            return;
        }
        if now.duration_since(*last_line) < self.interval || p.done >= p.total {
            return;
        }
        *last_line = now;
        let left = left.map_or("? s".into(), |s| format!("{s:.0} s"));
        eprintln!("{}, about {left} left", line(&p, elapsed));
    }

    /// Clears the bar; without one, prints the last line if the sweep evaluated its last
    /// design, with the time it took.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
            return;
        }
        let Ok(last) = self.last_line.lock() else {
            return;
        };
        if let (_, Some((p, elapsed))) = &*last
            && p.done >= p.total
        {
            eprintln!("{}, swept in {elapsed:.1} s", line(p, *elapsed));
        }
    }
}

/// A progress line's designs, share of the expected work and rate.
fn line(p: &motorsizer::sweep::Progress, elapsed_s: f64) -> String {
    format!(
        "progress: {}/{} designs ({:.1} % of the expected work), {:.0} designs/s",
        p.done,
        p.total,
        100.0 * p.work_done as f64 / p.work_total.max(1) as f64,
        p.done.saturating_sub(p.at_start.0) as f64 / elapsed_s.max(1e-9),
    )
}

/// A batch error as a failure: exit 2 for bad input, 1 otherwise.
pub fn batch_failure(e: BatchError) -> Failure {
    if e.is_bad_input() {
        Failure::bad_input(e)
    } else {
        Failure::other(e)
    }
}
