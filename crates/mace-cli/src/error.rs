//! The two kinds of failure the `mace` binary reports: **bad input** (the user's files or
//! arguments are wrong; exit status 2, like clap's usage errors) and **internal failure**
//! (a bug or an environment problem; exit status 1). Commands use `anyhow`; an error is bad
//! input when a [`BadInput`] sits anywhere in its context chain.
//!
//! This module only classifies and formats; printing happens once, in `main`.

use std::fmt;

/// Exit status for malformed or unreadable input, unknown names and bad arguments.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit status for internal failures.
pub const EXIT_INTERNAL: u8 = 1;

/// Marks an error as the user's input being wrong. Its text is part of the message (usually
/// the file name), so wrapping costs nothing in the output.
#[derive(Debug)]
pub struct BadInput(pub String);

impl fmt::Display for BadInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// A bad-input error with no underlying cause, e.g. an unknown map name.
pub fn bad_input(message: impl fmt::Display) -> anyhow::Error {
    anyhow::Error::new(BadInput(message.to_string()))
}

/// Marks a failing result as bad input, with context (typically the file name).
pub trait BadInputExt<T> {
    /// On error, adds `context()` as a [`BadInput`] layer of context.
    fn bad_input<C: fmt::Display>(self, context: impl FnOnce() -> C) -> anyhow::Result<T>;
}

impl<T, E: Into<anyhow::Error>> BadInputExt<T> for Result<T, E> {
    fn bad_input<C: fmt::Display>(self, context: impl FnOnce() -> C) -> anyhow::Result<T> {
        self.map_err(|e| e.into().context(BadInput(context().to_string())))
    }
}

/// Whether `err` is bad input: a [`BadInput`] is its context or cause at any depth.
pub fn is_bad_input(err: &anyhow::Error) -> bool {
    err.downcast_ref::<BadInput>().is_some() || err.chain().any(|e| e.is::<BadInput>())
}

/// The exit status for `err`.
pub fn exit_status(err: &anyhow::Error) -> u8 {
    if is_bad_input(err) { EXIT_BAD_INPUT } else { EXIT_INTERNAL }
}

/// The whole chain on one line, outermost context first, joined by `": "`. Newlines inside
/// messages (some decoders produce them) become spaces so the report stays one line.
pub fn one_line(err: &anyhow::Error) -> String {
    let text = format!("{err:#}");
    text.split(['\n', '\r']).map(str::trim).filter(|s| !s.is_empty()).collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use anyhow::Context as _;

    fn io_failure() -> Result<(), std::io::Error> {
        Err(std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"))
    }

    #[test]
    fn bad_input_is_found_at_any_depth() {
        let err = io_failure().bad_input(|| "maps/a.map: cannot read").unwrap_err();
        assert!(is_bad_input(&err));
        assert_eq!(one_line(&err), "maps/a.map: cannot read: no such file");
        let outer = Err::<(), _>(err).context("loading the map").unwrap_err();
        assert!(is_bad_input(&outer));
        assert_eq!(exit_status(&outer), EXIT_BAD_INPUT);
        let wrapped = Err::<(), _>(bad_input("unknown map `x`")).context("outer").unwrap_err();
        assert_eq!(exit_status(&wrapped), EXIT_BAD_INPUT);
    }

    #[test]
    fn other_errors_are_internal() {
        let err = io_failure().context("writing a log").unwrap_err();
        assert!(!is_bad_input(&err));
        assert_eq!(exit_status(&err), EXIT_INTERNAL);
    }

    #[test]
    fn report_is_one_line() {
        let err = bad_input("first\nsecond\r\n");
        assert_eq!(one_line(&err), "first second");
    }
}
