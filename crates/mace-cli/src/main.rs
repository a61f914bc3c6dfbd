//! The `mace` command-line tool (the commands are in the library, `src/lib.rs`).

fn main() -> std::process::ExitCode {
    mace_cli::main_with(std::env::args_os())
}
