//! `motorsizer shard STUDY --shard I/N|auto [--shard-count N] --out DIR [--jobs N]`: one
//! cost-balanced slice of a study's designs, for `merge` (`run --shard` is this command).

use std::path::PathBuf;

use clap::Args;
use motorsizer::batch::{self, shard_id};

use super::{Failure, common};

#[derive(Debug, Args)]
pub struct ShardArgs {
    /// The study TOML file (give `merge` the same path: summary.json records the catalog path
    /// as the study resolves it).
    pub study: PathBuf,
    /// Which shard: I/N (0-based, e.g. 0/4), or `auto` from SLURM_ARRAY_TASK_ID,
    /// JOB_COMPLETION_INDEX or AWS_BATCH_JOB_ARRAY_INDEX.
    #[arg(long)]
    pub shard: String,
    /// The number of shards, for `--shard auto` (required with JOB_COMPLETION_INDEX; wins
    /// over SLURM_ARRAY_TASK_COUNT / AWS_BATCH_JOB_ARRAY_SIZE, so a shard resubmitted alone
    /// keeps its place).
    #[arg(long)]
    pub shard_count: Option<usize>,
    /// The shard's folder: designs.csv and manifest.json.
    #[arg(long)]
    pub out: PathBuf,
    /// Worker threads (default: all cores). The results are the same for any number.
    #[arg(long)]
    pub jobs: Option<usize>,
}

pub fn run(args: ShardArgs) -> Result<(), Failure> {
    let id = shard_id::resolve(&args.shard, args.shard_count, &|k| std::env::var(k).ok())
        .map_err(Failure::bad_input)?;
    let pool = common::pool(args.jobs)?;
    let (study, catalog) = common::load(&args.study)?;
    let bar = common::Progress::new(common::PROGRESS_LINE_INTERVAL_S)?;
    let m = pool.install(|| {
        batch::run_shard(&args.study, &study, &catalog, id, &args.out, &|p| {
            bar.update(p)
        })
    });
    bar.finish();
    let m = m.map_err(|e| match e {
        e @ batch::BatchError::Sizing(_) if e.is_bad_input() => {
            Failure::bad_input(format!("{}: {e}", args.study.display()))
        }
        e => common::batch_failure(e),
    })?;
    let share = 100.0 * m.cost.shard as f64 / (m.cost.total.max(1) as f64);
    println!(
        "shard {id} of study {}: designs {}..{} ({} of {}), expected cost {} of {} ({share:.1} %), \
         feasible per drive {}, on {} threads",
        m.study_name,
        m.range.start,
        m.range.end,
        m.designs,
        m.total_designs,
        m.cost.shard,
        m.cost.total,
        (m.counts.0.iter())
            .map(|c| c.feasible.to_string())
            .collect::<Vec<_>>()
            .join(" / "),
        pool.current_num_threads()
    );
    println!("wrote {}", args.out.join("designs.csv").display());
    println!("wrote {}", args.out.join(batch::manifest::FILE).display());
    Ok(())
}
