//! The `mace` subcommands, one module each with an `Args` struct (clap derive) and a `run`
//! function that writes its report to `out` and returns the exit status for success paths
//! (failures are `Err`, classified by [`crate::error`]).

pub mod analyze;
pub mod experiment;
pub mod map;
pub mod maps;
pub mod merge;
pub mod run;
pub mod scen;
pub mod tune;
pub mod vop;

use std::io::Write;
use std::process::ExitCode;

/// Every subcommand.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// List the maps shipped inside the binary.
    Maps(maps::Args),
    /// Render a map to a PNG (`mace map show`) or generate one with a shipped map's
    /// generator at another size or seed (`mace map generate`).
    Map(map::Args),
    /// Check a MovingAI scenario file's optimal path lengths on a map.
    Scen(scen::Args),
    /// The reported experiment end to end: the four maps x every strategy x 100 seeds, the
    /// connectivity analysis, and docs/results.md with its figures.
    Experiment(experiment::Args),
    /// Connectivity metrics of a map: graph sizes, top-5 % current-flow betweenness,
    /// P_encounter.
    Analyze(analyze::Args),
    /// Solve budgeted vehicle-orienteering instances (the MACE detour planner on its own).
    Vop(vop::VopArgs),
    /// Run exploration trials: maps x strategies x seeds, with CSVs, plots and MCAP logs.
    Run(run::Args),
    /// Combine the shard directories of a `mace run --shard K/N` sweep.
    Merge(merge::Args),
    /// Tune MACE's window parameters (Δc, δ, missed_limit) for a map on tuning seeds
    /// (100-119 by default): a grid in two stages, the lowest mean finish among active
    /// configurations, written as a `windows:` overlay for `mace run --config`. Exits 3 when
    /// no configuration was active (nothing chosen).
    Tune(tune::Args),
}

/// A count on the command line (`--seeds`, `--threads`, `--seed-base`): a whole number. With
/// `allow_negative_numbers` on the argument, `--seeds -1` reaches this parser instead of
/// clap reading `-1` as an unknown option.
///
/// # Errors
/// Text for clap's one-line report, e.g. ``expected a whole number (0 or more), got `-1` ``.
pub(crate) fn whole_number(text: &str) -> Result<u64, String> {
    text.trim()
        .parse::<u64>()
        .map_err(|_| format!("expected a whole number (0 or more), got `{text}`"))
}

/// As [`whole_number`], for `usize` values.
///
/// # Errors
/// As [`whole_number`].
pub(crate) fn whole_usize(text: &str) -> Result<usize, String> {
    whole_number(text).and_then(|n| usize::try_from(n).map_err(|e| e.to_string()))
}

/// `n` and `noun`, plural unless `n` is 1: "1 trial", "3 trials".
pub(crate) fn plural(n: usize, noun: &str) -> String {
    plural_as(n, noun, &format!("{noun}s"))
}

/// `n` and `one` or `many`: "1 vertex", "3 vertices".
pub(crate) fn plural_as(n: usize, one: &str, many: &str) -> String {
    if n == 1 { format!("1 {one}") } else { format!("{n} {many}") }
}

/// Runs `command`, writing its report to `out`.
///
/// # Errors
/// Whatever the command reports; see [`crate::error`] for the exit statuses.
pub fn run(command: &Command, out: &mut dyn Write) -> anyhow::Result<ExitCode> {
    match command {
        Command::Maps(args) => maps::run(args, out),
        Command::Map(args) => map::run(args, out),
        Command::Scen(args) => scen::run(args, out),
        Command::Analyze(args) => analyze::run(args, out),
        Command::Experiment(args) => experiment::run(args, out),
        Command::Vop(args) => {
            // Every failure of `vop` is about its input file or arguments.
            vop::run_to(args, out).map_err(|e| crate::error::bad_input(format!("{e:#}")))?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Run(args) => run::run(args, out),
        Command::Merge(args) => merge::run(args, out),
        Command::Tune(args) => tune::run(args, out),
    }
}
