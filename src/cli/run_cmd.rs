//! `motorsizer run STUDY [--out DIR]`.

use std::path::PathBuf;

use clap::Args;
use motorsizer::study::Study;

use super::Failure;

#[derive(Debug, Args)]
pub struct RunArgs {
    /// The study TOML file.
    #[arg(default_value = super::DEFAULT_STUDY)]
    pub study: PathBuf,
    /// Output folder (default: results/<study name>/).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn run(args: RunArgs) -> Result<(), Failure> {
    let study = Study::load(&args.study).map_err(Failure::bad_input)?;
    let _ = (study, args.out);
    Err(Failure::other("run is not implemented yet"))
}
