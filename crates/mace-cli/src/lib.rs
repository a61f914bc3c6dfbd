//! The `mace` command-line tool as a library: the binary (`src/main.rs`) is [`main_with`]
//! over the process's arguments, and the Python package runs the same commands in process
//! (`mace.run` is [`commands::run::run_with`]). Parses the arguments, runs one subcommand and
//! turns its outcome into an exit status: 0 success, 2 bad input (clap's usage errors too),
//! 1 internal failure. Errors are printed once, as one line on stderr:
//! `error: <file>: line 3: row has 2 cells, expected 3`; clap's usage errors too
//! (`error: invalid value 'ful' for '--log <DETAIL>' [possible values: none, summary, full];
//! tip: a similar value exists: 'full'`).

pub mod commands;
pub mod configload;
pub mod error;
pub mod mapload;
mod mcap_log;
mod plots;
mod render;
pub mod shipped;
mod stats;
mod windows_report;

use clap::Parser;
use std::ffi::OsString;
use std::io::Write;
use std::process::ExitCode;

/// Multi-robot exploration under intermittent communication: MACE and its baselines.
#[derive(Debug, Parser)]
#[command(name = "mace", version)]
struct Cli {
    #[command(subcommand)]
    command: commands::Command,
}

/// Runs the command line `argv` (its first word is the program name) as the `mace` binary
/// does, printing to stdout and stderr, and returns the exit status.
pub fn main_with<I, T>(argv: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(argv) {
        Ok(cli) => cli,
        Err(e) => return clap_exit(&e),
    };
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

/// A clap outcome that is not a parsed command line: help and version go to stdout as clap
/// writes them (status 0); usage errors become one line on stderr, like every other error,
/// with status 2.
fn clap_exit(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            let _ = e.print();
            ExitCode::SUCCESS
        }
        // `mace map` without a subcommand: the help says what there is (on stderr).
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            let _ = e.print();
            ExitCode::from(error::EXIT_BAD_INPUT)
        }
        _ => {
            eprintln!("{}", clap_one_line(&e.render().to_string()));
            ExitCode::from(error::EXIT_BAD_INPUT)
        }
    }
}

/// clap's several-line report as one line: the message with its details and tips, then the
/// usage when clap gives one: `error: invalid value 'ful' for '--log <DETAIL>' [possible
/// values: none, summary, full]; tip: a similar value exists: 'full'`.
fn clap_one_line(rendered: &str) -> String {
    let mut message = String::new();
    let mut usage = None;
    for line in rendered.lines().map(str::trim).filter(|l| !l.is_empty()) {
        if let Some(u) = line.strip_prefix("Usage: ") {
            usage = Some(u.to_string());
        } else if line.starts_with("For more information") {
            continue;
        } else if line.starts_with("tip:") || line.starts_with("note:") {
            message.push_str("; ");
            message.push_str(line);
        } else {
            if !message.is_empty() {
                message.push(' ');
            }
            message.push_str(line);
        }
    }
    match usage {
        Some(u) => format!("{message}; usage: {u}"),
        None => message,
    }
}

fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        e.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clap_errors_become_one_line() {
        let e = Cli::try_parse_from(["mace", "run", "--log", "ful"]).unwrap_err();
        assert_eq!(
            clap_one_line(&e.render().to_string()),
            "error: invalid value 'ful' for '--log <DETAIL>' [possible values: none, summary, \
             full]; tip: a similar value exists: 'full'"
        );
        let e = Cli::try_parse_from(["mace", "analyze"]).unwrap_err();
        assert_eq!(
            clap_one_line(&e.render().to_string()),
            "error: the following required arguments were not provided: --map <NAME|PATH>; \
             usage: mace analyze --map <NAME|PATH>"
        );
    }
}
