//! The `mace` binary. Minimal on this branch: it only dispatches `mace vop`; the full
//! command set and error-to-exit-status mapping live in the main branch's `main.rs`.

mod commands;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Multi-robot exploration under intermittent communication.
#[derive(Debug, Parser)]
#[command(name = "mace", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The budgeted vehicle-orienteering solver behind MACE's detour decision.
    Vop(commands::vop::VopArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Vop(args) => commands::vop::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // Every failure of `mace vop` is bad input (file, JSON, instance, option).
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
