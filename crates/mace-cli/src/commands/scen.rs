//! `mace scen`: recomputes the shortest path of every line of a MovingAI `.scen` file on a
//! map and reports how many match the file's optimal length, listing the mismatches. Exit
//! status 0 when all match, 1 when any does not, 2 for bad input.

use crate::error::BadInputExt;
use crate::mapload;
use mace_core::scen::{self, LENGTH_TOLERANCE_CELLS};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `mace scen`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The map the scenarios were made for: a shipped name or a map file.
    #[arg(long, value_name = "NAME|PATH")]
    pub map: String,
    /// The MovingAI .scen file.
    #[arg(long, value_name = "PATH")]
    pub scen: PathBuf,
}

/// Runs `mace scen`.
///
/// # Errors
/// Bad input for an unloadable map, an unreadable or malformed scenario file, or scenarios
/// made for a map of another size.
pub fn run(args: &Args, out: &mut dyn Write) -> anyhow::Result<ExitCode> {
    let map = mapload::load(&args.map)?;
    let shown = args.scen.display();
    let text = std::fs::read_to_string(&args.scen).bad_input(|| format!("{shown}: cannot read"))?;
    let parsed = scen::parse(&text).bad_input(|| shown.to_string())?;
    let checks = scen::check(&parsed, &map.truth).bad_input(|| shown.to_string())?;

    let fmt_len =
        |l: Option<f64>| l.map_or_else(|| "unreachable".to_string(), |l| format!("{l:.8}"));
    let mut mismatches = 0usize;
    for c in checks.iter().filter(|c| !c.matches()) {
        mismatches += 1;
        writeln!(
            out,
            "line {}: start ({}, {}) goal ({}, {}): expected {:.8}, computed {}",
            c.line,
            c.start.x,
            c.start.y,
            c.goal.x,
            c.goal.y,
            c.expected_cells,
            fmt_len(c.computed_cells),
        )?;
    }
    writeln!(
        out,
        "{shown} on map `{}`: {} of {} scenarios match the optimal length (within {LENGTH_TOLERANCE_CELLS:e} cells)",
        map.name,
        checks.len() - mismatches,
        checks.len(),
    )?;
    Ok(if mismatches == 0 { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}
