//! The `mace` command-line tool. This file parses the arguments, runs one subcommand and
//! turns its outcome into an exit status: 0 success, 2 bad input (clap's usage errors too),
//! 1 internal failure. Errors are printed once, as one line on stderr:
//! `error: <file>: line 3: row has 2 cells, expected 3`.

mod commands;
mod configload;
mod error;
mod mapload;
mod mcap_log;
mod plots;
mod render;
mod shipped;
mod stats;
mod windows_report;

use clap::Parser;
use std::io::Write;
use std::process::ExitCode;

/// Multi-robot exploration under intermittent communication: MACE and its baselines.
#[derive(Debug, Parser)]
#[command(name = "mace", version)]
struct Cli {
    #[command(subcommand)]
    command: commands::Command,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let result = commands::run(&cli.command, &mut out).and_then(|code| {
        out.flush()?;
        Ok(code)
    });
    match result {
        Ok(code) => code,
        // A closed pipe (`mace maps | head -1`) is the reader's choice, not a failure.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", error::one_line(&e));
            ExitCode::from(error::exit_status(&e))
        }
    }
}

fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        e.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}
