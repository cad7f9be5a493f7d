//! Argument parsing (clap) and dispatch to the subcommands.

mod catalog_cmd;
mod common;
mod import_cmd;
mod merge_cmd;
mod run_cmd;
mod shard_cmd;
mod simulate_cmd;
mod slurm_cmd;
mod table;

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// The study `motorsizer` runs when called without a subcommand.
pub const DEFAULT_STUDY: &str = "studies/sweeper.toml";

/// Exit code for bad input: catalog, study or arguments (clap also uses 2).
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit code for any other failure.
pub const EXIT_OTHER: u8 = 1;

/// Picks a vehicle's electric drives (traction, centrifugal fan, electrohydraulic pump) from
/// real motor catalogs by simulation and optimisation.
///
/// Without a subcommand, runs the default study `studies/sweeper.toml` into `results/sweeper/`
/// (continuing, or reproducing, an earlier run there).
#[derive(Debug, Parser)]
#[command(name = "motorsizer", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Largest input file read (study, catalog, profile or map CSV, manifest), MiB.
    #[arg(long, global = true, default_value_t = motorsizer::input_file::DEFAULT_MAX_BYTES >> 20,
          value_parser = clap::value_parser!(u64).range(1..=1 << 24))]
    max_input_mb: u64,
    /// Largest number of designs a study may have before `run` refuses it (shard it instead).
    #[arg(long, global = true, default_value_t = DEFAULT_MAX_DESIGNS)]
    max_designs: u64,
}

/// The default of `--max-designs`: about 9 h on 2 cores and 13 GB of results.
pub const DEFAULT_MAX_DESIGNS: u64 = 10_000_000;

static MAX_DESIGNS: std::sync::atomic::AtomicU64 =
    std::sync::atomic::AtomicU64::new(DEFAULT_MAX_DESIGNS);

/// The `--max-designs` of this process.
fn max_designs() -> u64 {
    MAX_DESIGNS.load(std::sync::atomic::Ordering::Relaxed)
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a study: size every drive of the study from the catalog and write the results.
    Run(run_cmd::RunArgs),
    /// Evaluate one cost-balanced shard of a study's designs (`run --shard` is this).
    Shard(shard_cmd::ShardArgs),
    /// Merge a study's shards into the result of a single run (byte-identical files).
    Merge(merge_cmd::MergeArgs),
    /// Write (and optionally submit) the Slurm job-array scripts of a sharded study.
    Slurm(slurm_cmd::SlurmArgs),
    /// Simulate one drive in closed loop and write its trace and summary.
    Simulate(simulate_cmd::SimulateArgs),
    /// Inspect a motor catalog.
    #[command(subcommand)]
    Catalog(catalog_cmd::CatalogCommand),
}

/// A failed command: what to print and the exit code.
#[derive(Debug)]
pub struct Failure {
    /// Exit code (2 bad input, 1 other).
    pub code: u8,
    /// Message, possibly several lines.
    pub message: String,
}

impl Failure {
    fn bad_input(e: impl std::fmt::Display) -> Failure {
        Failure {
            code: EXIT_BAD_INPUT,
            message: e.to_string(),
        }
    }

    fn other(e: impl std::fmt::Display) -> Failure {
        Failure {
            code: EXIT_OTHER,
            message: e.to_string(),
        }
    }
}

/// Runs the parsed command line.
pub fn dispatch(cli: Cli) -> Result<(), Failure> {
    motorsizer::input_file::set_max_bytes(cli.max_input_mb << 20);
    MAX_DESIGNS.store(cli.max_designs, std::sync::atomic::Ordering::Relaxed);
    match cli.command {
        None => run_cmd::run(run_cmd::RunArgs {
            study: PathBuf::from(DEFAULT_STUDY),
            out: None,
            jobs: None,
            // Without arguments, a second run continues or reproduces the first one.
            resume: true,
            force: false,
            shard: None,
            shard_count: None,
            progress_every_s: common::PROGRESS_LINE_INTERVAL_S,
        }),
        Some(Command::Run(args)) => run_cmd::run(args),
        Some(Command::Shard(args)) => shard_cmd::run(args),
        Some(Command::Merge(args)) => merge_cmd::run(args),
        Some(Command::Slurm(args)) => slurm_cmd::run(args),
        Some(Command::Simulate(args)) => simulate_cmd::run(args),
        Some(Command::Catalog(c)) => catalog_cmd::run(c),
    }
}
