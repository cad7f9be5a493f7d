//! A fuzz harness on stable Rust: proptest generates the inputs (mutated valid files and
//! arbitrary bytes) from a fixed seed, each parser runs under `catch_unwind` with a time limit,
//! and every accepted input must satisfy the invariants of the validated type.

pub mod invariants;
pub mod mutate;

use std::cell::RefCell;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Once;
use std::time::{Duration, Instant};

use motorsizer::catalog::Catalog;
use motorsizer::losses::EfficiencyMap;
use motorsizer::sim::RoadProfile;
use motorsizer::study::Study;
use proptest::strategy::Strategy;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestError, TestRng, TestRunner};

/// One parser under test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parser {
    /// `Catalog::from_reader`.
    Catalog,
    /// `Study::from_toml` (and `Study::load` for replayed files).
    Study,
    /// `EfficiencyMap::from_reader`.
    Map,
    /// `RoadProfile::from_csv_reader`.
    Road,
}

impl Parser {
    /// Every parser.
    pub const ALL: [Parser; 4] = [Parser::Catalog, Parser::Study, Parser::Map, Parser::Road];

    /// Folder name under `tests/data/fuzz_regressions/`.
    pub fn name(self) -> &'static str {
        match self {
            Parser::Catalog => "catalog",
            Parser::Study => "study",
            Parser::Map => "map",
            Parser::Road => "road",
        }
    }

    /// The valid files the mutations start from.
    pub fn seeds(self) -> Vec<Vec<u8>> {
        let files: &[&str] = match self {
            Parser::Catalog => &[
                "catalogs/motors.csv",
                "tests/data/fuzz_seeds/catalog_small.csv",
            ],
            Parser::Study => &[
                "studies/paper-2018.toml",
                "studies/sweeper.toml",
                "tests/data/fuzz_seeds/study_full.toml",
                "tests/data/fuzz_seeds/study_csv_road.toml",
            ],
            Parser::Map => &["tests/data/fuzz_seeds/map.csv"],
            Parser::Road => &[
                "tests/data/fuzz_seeds/road.csv",
                "tests/data/fuzz_seeds/road_extra_columns.csv",
            ],
        };
        files
            .iter()
            .map(|f| std::fs::read(f).unwrap_or_else(|e| panic!("seed {f}: {e}")))
            .collect()
    }

    /// The first line of the first seed, with its newline.
    pub fn header(self) -> Vec<u8> {
        let seed = &self.seeds()[0];
        let end = seed
            .iter()
            .position(|&b| b == b'\n')
            .map_or(seed.len(), |i| i + 1);
        seed[..end].to_vec()
    }

    /// Parses `input`. `Ok(true)`: accepted and valid; `Ok(false)`: rejected with an error
    /// whose message could be formatted; `Err`: accepted but violates an invariant.
    fn parse(self, input: &[u8]) -> Result<bool, String> {
        let accepted = match self {
            Parser::Catalog => match Catalog::from_reader("fuzz.csv", input) {
                Ok(c) => invariants::catalog(&c).map(|()| true)?,
                Err(e) => reject(&e),
            },
            Parser::Study => {
                let text = String::from_utf8_lossy(input);
                match Study::from_toml("fuzz.toml", &text, Path::new("studies")) {
                    Ok(s) => invariants::study(&s).map(|()| true)?,
                    Err(e) => reject(&e),
                }
            }
            Parser::Map => match EfficiencyMap::from_reader("fuzz.csv", input) {
                Ok(m) => invariants::map(&m).map(|()| true)?,
                Err(e) => reject(&e),
            },
            Parser::Road => match RoadProfile::from_csv_reader(input, "fuzz.csv") {
                Ok(r) => invariants::road(&r).map(|()| true)?,
                Err(e) => reject(&e),
            },
        };
        Ok(accepted)
    }

    /// Parses a file from disk the way the program does (`Study::load` checks UTF-8 itself).
    fn parse_file(self, path: &Path) -> Result<bool, String> {
        match self {
            Parser::Study => match Study::load(path) {
                Ok(s) => invariants::study(&s).map(|()| true),
                Err(e) => Ok(reject(&e)),
            },
            _ => {
                let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
                self.parse(&bytes)
            }
        }
    }
}

/// A rejection: the error must format (no panic in `Display`) and say something.
fn reject(e: &dyn std::fmt::Display) -> bool {
    let msg = e.to_string();
    assert!(!msg.is_empty(), "empty error message");
    false
}

thread_local! {
    /// Set while this thread runs a parser under the harness: its panics are recorded, not
    /// printed.
    static CAPTURE: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Installs (once) a panic hook that records the message of a panic on a thread running under
/// [`check`] instead of printing it, and defers to the previous hook otherwise.
fn quiet_panics() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let captured = CAPTURE.with(|c| {
                let mut c = c.borrow_mut();
                if c.is_some() {
                    *c = Some(info.to_string());
                    true
                } else {
                    false
                }
            });
            if !captured {
                previous(info);
            }
        }));
    });
}

/// Longest time one input may take before it counts as a hang. Inputs are at most
/// [`mutate::MAX_LEN`] bytes; a linear parser needs well under a millisecond for that.
pub const HANG_LIMIT: Duration = Duration::from_secs(2);

/// Runs `parser` on `input` under `catch_unwind` and the time limit. `Ok(accepted)` or a
/// description of the failure.
pub fn check(parser: Parser, input: &[u8], limit: Duration) -> Result<bool, String> {
    quiet_panics();
    CAPTURE.with(|c| *c.borrow_mut() = Some(String::new()));
    let start = Instant::now();
    let result = catch_unwind(AssertUnwindSafe(|| parser.parse(input)));
    let elapsed = start.elapsed();
    let panic_msg = CAPTURE.with(|c| c.borrow_mut().take()).unwrap_or_default();
    match result {
        Err(_) => Err(format!("{} parser panicked: {panic_msg}", parser.name())),
        Ok(_) if elapsed > limit => Err(format!(
            "{} parser took {elapsed:?} (> {limit:?}) on {} bytes",
            parser.name(),
            input.len()
        )),
        Ok(Err(violation)) => Err(format!(
            "{} parser accepted an invalid input: {violation}",
            parser.name()
        )),
        Ok(Ok(accepted)) => Ok(accepted),
    }
}

/// As [`check`] for a file on disk.
pub fn check_file(parser: Parser, path: &Path, limit: Duration) -> Result<bool, String> {
    quiet_panics();
    CAPTURE.with(|c| *c.borrow_mut() = Some(String::new()));
    let start = Instant::now();
    let result = catch_unwind(AssertUnwindSafe(|| parser.parse_file(path)));
    let elapsed = start.elapsed();
    let panic_msg = CAPTURE.with(|c| c.borrow_mut().take()).unwrap_or_default();
    match result {
        Err(_) => Err(format!("panicked: {panic_msg}")),
        Ok(_) if elapsed > limit => Err(format!("took {elapsed:?} (> {limit:?})")),
        Ok(Err(violation)) => Err(format!("accepted an invalid input: {violation}")),
        Ok(Ok(accepted)) => Ok(accepted),
    }
}

/// The input generators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// A valid seed with a few structure-aware edits.
    Mutated,
    /// Arbitrary bytes.
    Arbitrary,
    /// The seed's header line, then bytes from a number/CSV/TOML alphabet.
    AfterHeader,
}

/// What one campaign did.
#[derive(Debug, Clone, Copy, Default)]
pub struct Stats {
    /// Inputs run.
    pub cases: u64,
    /// Inputs accepted (and valid).
    pub accepted: u64,
}

/// Seed of the generator: `MOTORSIZER_FUZZ_SEED` (any u64) if set, else `default`.
pub fn seed(default: u64) -> u64 {
    std::env::var("MOTORSIZER_FUZZ_SEED")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(default)
}

/// Runs `cases` inputs of `mode` through `parser` from a fixed `seed`. On a failure the
/// (shrunk) input is written to `target/fuzz-failures/<parser>/` and the error names it; copy
/// it to `tests/data/fuzz_regressions/<parser>/` once the bug is fixed.
pub fn campaign(parser: Parser, mode: Mode, cases: u32, seed: u64) -> Result<Stats, String> {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key[8] = parser as u8;
    key[9] = mode as u8;
    let config = Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 4096,
        rng_algorithm: RngAlgorithm::ChaCha,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &key));
    let strategy = match mode {
        Mode::Mutated => mutate::mutated(parser.seeds()).boxed(),
        Mode::Arbitrary => mutate::arbitrary().boxed(),
        Mode::AfterHeader => mutate::after_header(parser.header()).boxed(),
    };
    let stats = std::cell::Cell::new(Stats::default());
    let result = runner.run(&strategy, |input| {
        let accepted = check(parser, &input, HANG_LIMIT).map_err(TestCaseError::fail)?;
        let mut s = stats.get();
        s.cases += 1;
        s.accepted += u64::from(accepted);
        stats.set(s);
        Ok(())
    });
    match result {
        Ok(()) => Ok(stats.get()),
        Err(TestError::Fail(why, input)) => {
            let path = save_failure(parser, &input);
            Err(format!(
                "{} fuzz ({mode:?}, seed {seed}) found: {why}\ninput saved to {}\ninput: {:?}",
                parser.name(),
                path.display(),
                String::from_utf8_lossy(&input[..input.len().min(2000)])
            ))
        }
        Err(TestError::Abort(why)) => Err(format!("{} fuzz aborted: {why}", parser.name())),
    }
}

fn save_failure(parser: Parser, input: &[u8]) -> PathBuf {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    input.hash(&mut h);
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("fuzz-failures")
        .join(parser.name());
    let path = dir.join(format!("{:016x}", h.finish()));
    if std::fs::create_dir_all(&dir).is_ok() {
        let _ = std::fs::write(&path, input);
    }
    path
}
