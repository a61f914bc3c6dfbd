//! Map formats, parsed from bytes or strings (no file I/O here; the CLI reads files and adds
//! the file name to errors).
//!
//! - [`movingai`]: MovingAI `.map` grids (the benchmark format; also how the shipped maps are
//!   stored).

pub mod movingai;

/// Why a map could not be parsed. Every variant names the line or field at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FormatError {
    /// The input ended before a required header line or map row.
    #[error("line {line}: unexpected end of input, expected {expected}")]
    Truncated {
        /// 1-based line number where more input was expected.
        line: usize,
        /// What was expected there.
        expected: String,
    },
    /// A header line is not the expected keyword / value pair.
    #[error("line {line}: expected {expected}, found `{found}`")]
    BadHeader {
        /// 1-based line number.
        line: usize,
        /// What was expected, e.g. "`height <rows>`".
        expected: String,
        /// The offending text (shortened).
        found: String,
    },
    /// A map row has the wrong number of cells.
    #[error("line {line}: row has {got} cells, expected {expected}")]
    RowLength {
        /// 1-based line number.
        line: usize,
        /// Cells found on the row.
        got: usize,
        /// Width declared in the header.
        expected: usize,
    },
    /// A map row holds a character the format does not define.
    #[error("line {line}, column {column}: unknown map character {ch:?}")]
    UnknownChar {
        /// 1-based line number.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The character.
        ch: char,
    },
    /// Text after the last map row.
    #[error("line {line}: unexpected text after the last map row")]
    TrailingData {
        /// 1-based line number.
        line: usize,
    },
    /// The grid has an impossible size or geometry.
    #[error("bad grid: {0}")]
    Grid(#[from] crate::grid::GridError),
}

/// Shortens a line for an error message.
pub(crate) fn snippet(s: &str) -> String {
    const MAX: usize = 40;
    let s = s.trim_end();
    if s.chars().count() <= MAX {
        s.to_string()
    } else {
        let cut: String = s.chars().take(MAX).collect();
        format!("{cut}…")
    }
}
