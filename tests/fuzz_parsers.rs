//! Fuzzing of every parser (catalog CSV, study TOML, efficiency-map CSV, road-profile CSV):
//! no panic, no hang, and no accepted value that the physics forbids.
//!
//! - The CI budget (`cargo test`): a few thousand inputs per parser from fixed seeds, so every
//!   run sees the same inputs.
//! - The long campaign (not in CI): `MOTORSIZER_FUZZ_CASES` inputs per parser, optionally
//!   from another `MOTORSIZER_FUZZ_SEED`:
//!   `MOTORSIZER_FUZZ_CASES=250000 cargo test --release --test fuzz_parsers -- --ignored`.
//! - The replay: every file of `tests/data/fuzz_regressions/<parser>/` (inputs that once broke
//!   a parser, and hand-made nasty ones) must now be rejected cleanly or accepted validly.
//!
//! See `docs/reliability.md`.

mod fuzz_support;

use std::path::Path;
use std::time::{Duration, Instant};

use fuzz_support::{HANG_LIMIT, Mode, Parser, Stats, campaign, check, check_file, seed};

/// Seed of the CI budget.
const CI_SEED: u64 = 2018;

/// Seed of the long campaign unless `MOTORSIZER_FUZZ_SEED` is set (differs from [`CI_SEED`] so
/// the long run explores new inputs).
const LONG_SEED: u64 = 0x5eed_f022;

/// CI budget per parser: (mode, cases).
const CI_BUDGET: [(Mode, u32); 3] = [
    (Mode::Mutated, 8000),
    (Mode::Arbitrary, 2000),
    (Mode::AfterHeader, 2000),
];

fn run_all(parser: Parser, budget: &[(Mode, u32)], seed: u64) -> Stats {
    let mut total = Stats::default();
    for &(mode, cases) in budget {
        match campaign(parser, mode, cases, seed) {
            Ok(s) => {
                total.cases += s.cases;
                total.accepted += s.accepted;
            }
            Err(e) => panic!("{e}"),
        }
    }
    total
}

fn ci(parser: Parser) {
    let stats = run_all(parser, &CI_BUDGET, CI_SEED);
    let expected: u64 = CI_BUDGET.iter().map(|&(_, n)| u64::from(n)).sum();
    assert_eq!(stats.cases, expected);
    // The mutations must not be so destructive that nothing valid is ever parsed.
    assert!(
        stats.accepted > 0,
        "{}: no generated input was accepted",
        parser.name()
    );
}

#[test]
fn fuzz_catalog() {
    ci(Parser::Catalog);
}

#[test]
fn fuzz_study() {
    ci(Parser::Study);
}

#[test]
fn fuzz_map() {
    ci(Parser::Map);
}

#[test]
fn fuzz_road_profile() {
    ci(Parser::Road);
}

/// `MOTORSIZER_FUZZ_CASES` inputs through `parser` (60 % mutated seeds, 20 % arbitrary bytes,
/// 20 % header + alphabet); prints the count and the time.
fn long(parser: Parser) {
    let cases: u32 = std::env::var("MOTORSIZER_FUZZ_CASES")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(250_000);
    let budget = [
        (Mode::Mutated, cases - 2 * (cases / 5)),
        (Mode::Arbitrary, cases / 5),
        (Mode::AfterHeader, cases / 5),
    ];
    let seed = seed(LONG_SEED);
    let start = Instant::now();
    let stats = run_all(parser, &budget, seed);
    eprintln!(
        "fuzz {}: {} inputs ({} accepted) in {:.1} s, seed {seed}",
        parser.name(),
        stats.cases,
        stats.accepted,
        start.elapsed().as_secs_f64()
    );
}

#[test]
#[ignore = "long fuzz campaign: MOTORSIZER_FUZZ_CASES=250000 cargo test --release --test fuzz_parsers -- --ignored"]
fn long_fuzz_catalog() {
    long(Parser::Catalog);
}

#[test]
#[ignore = "long fuzz campaign"]
fn long_fuzz_study() {
    long(Parser::Study);
}

#[test]
#[ignore = "long fuzz campaign"]
fn long_fuzz_map() {
    long(Parser::Map);
}

#[test]
#[ignore = "long fuzz campaign"]
fn long_fuzz_road_profile() {
    long(Parser::Road);
}

/// Every regression file is rejected cleanly or accepted validly; a file named `reject-*`
/// must be rejected, `accept-*` accepted.
#[test]
fn regressions_replay() {
    let root = Path::new("tests/data/fuzz_regressions");
    let mut failures = Vec::new();
    let mut replayed = 0;
    for parser in Parser::ALL {
        let dir = root.join(parser.name());
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_file())
            .collect();
        files.sort();
        assert!(!files.is_empty(), "{} is empty", dir.display());
        for path in files {
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            replayed += 1;
            match check_file(parser, &path, HANG_LIMIT) {
                Err(e) => failures.push(format!("{}: {e}", path.display())),
                Ok(true) if name.starts_with("reject-") => {
                    failures.push(format!("{}: accepted", path.display()));
                }
                Ok(false) if name.starts_with("accept-") => {
                    failures.push(format!("{}: rejected", path.display()));
                }
                Ok(_) => {}
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(replayed >= 8);
}

/// Inputs too big to keep as files: a 10 MB line, ten thousand rows and one huge cell must
/// each be answered in time linear in their size.
#[test]
fn huge_inputs_are_answered_quickly() {
    let limit = Duration::from_secs(20);
    let ten_mb_line = vec![b'7'; 10 * 1024 * 1024];
    for parser in Parser::ALL {
        let mut one_line = parser.header();
        one_line.extend_from_slice(&ten_mb_line);
        one_line.push(b'\n');
        let accepted = check(parser, &one_line, limit).unwrap_or_else(|e| panic!("10 MB: {e}"));
        assert!(!accepted, "{}: a 10 MB line was accepted", parser.name());
    }

    // A valid catalog row repeated under distinct ids.
    let seed = String::from_utf8(Parser::Catalog.seeds()[1].clone()).unwrap();
    let mut lines = seed.lines();
    let mut text = format!("{}\n", lines.next().unwrap());
    let row = lines.next().unwrap();
    for i in 0..10_000 {
        text.push_str(&format!("m{i}{}\n", &row[1..]));
    }
    assert_eq!(check(Parser::Catalog, text.as_bytes(), limit), Ok(true));

    // A 10 000-row road profile and map.
    let mut road = String::from("time_s,speed_kmh,grade_pct\n");
    let mut map = String::from("speed_rpm,torque_nm,efficiency_pct\n");
    for i in 0..10_000 {
        road.push_str(&format!("{i},5,{}\n", i % 30));
        map.push_str(&format!("{},{},90\n", 100 + i, 1 + i % 300));
    }
    assert_eq!(check(Parser::Road, road.as_bytes(), limit), Ok(true));
    assert_eq!(check(Parser::Map, map.as_bytes(), limit), Ok(true));

    // A study whose description is 1 MB.
    let study = std::fs::read_to_string("studies/paper-2018.toml").unwrap();
    let big = study.replacen(
        "description = \"",
        &format!("description = \"{}", "x".repeat(1 << 20)),
        1,
    );
    assert_eq!(check(Parser::Study, big.as_bytes(), limit), Ok(true));
}
