//! The `mace` subcommands, one file each. (Minimal on this branch: only `vop`.)

pub mod vop;
