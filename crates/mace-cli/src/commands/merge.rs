//! `mace merge DIR… --out DIR`: combines the directories of a sharded `mace run` into one
//! set of CSVs and plots equal to an unsharded run's (the work is in `run/merge.rs`).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `mace merge`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Shard directories written by `mace run --shard K/N` (any order).
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Output directory (must not exist, or be empty).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// Runs `mace merge`.
///
/// # Errors
/// See [`super::run::merge::merge`].
pub fn run(args: &Args, out: &mut dyn Write) -> anyhow::Result<ExitCode> {
    super::run::merge::merge(&args.dirs, &args.out, super::run::command_line(), out)?;
    Ok(ExitCode::SUCCESS)
}
