//! Map formats, parsed from bytes or strings (no file I/O here; the CLI reads files and adds
//! the file name to errors).
//!
//! - [`movingai`]: MovingAI `.map` grids (the benchmark format; also how the shipped maps are
//!   stored).
//! - [`ros`]: ROS map_server YAML + PGM/PNG maps (metres, origin, thresholds).
//! - [`ascii`]: ASCII-art fixtures with named markers, for readable tests.
//!
//! MovingAI `.scen` scenario files live in [`crate::scen`] and share [`FormatError`].

pub mod ascii;
pub mod movingai;
pub mod ros;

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
    /// Text that is not valid YAML.
    #[error("line {line}, column {column}: bad YAML: {message}")]
    Yaml {
        /// 1-based line number.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The YAML parser's description.
        message: String,
    },
    /// A YAML document that is not a mapping of fields (empty, a list, a plain value).
    #[error(
        "line 1: expected a YAML mapping of map_server fields (`image: ...`, `resolution: ...`)"
    )]
    NotAMapping,
    /// A required field is absent (or empty).
    #[error("field `{field}`: missing")]
    MissingField {
        /// The field's name.
        field: &'static str,
    },
    /// A field has the wrong type or an invalid value.
    #[error("field `{field}`: {problem}")]
    BadField {
        /// The field's name.
        field: &'static str,
        /// What is wrong, with the value found.
        problem: String,
    },
    /// The image a map names could not be decoded.
    #[error("image `{image}`: cannot decode: {message}")]
    Image {
        /// The image file as named in the metadata.
        image: String,
        /// The decoder's description.
        message: String,
    },
    /// A record line has the wrong number of fields.
    #[error("line {line}: {got} fields, expected {expected}")]
    FieldCount {
        /// 1-based line number.
        line: usize,
        /// Fields found.
        got: usize,
        /// Fields the format defines.
        expected: usize,
    },
    /// A field of a record line does not hold the right kind of value.
    #[error("line {line}: {field}: expected {expected}, found `{found}`")]
    ScenField {
        /// 1-based line number.
        line: usize,
        /// The field's name, e.g. "start x".
        field: &'static str,
        /// What was expected, e.g. "a whole number".
        expected: &'static str,
        /// The offending text (shortened).
        found: String,
    },
    /// A cell lies outside the map the line declares.
    #[error("line {line}: {what} ({x}, {y}) is outside the {width} x {height} map")]
    OutOfBounds {
        /// 1-based line number.
        line: usize,
        /// Which cell, e.g. "start".
        what: &'static str,
        /// Column.
        x: i32,
        /// Row.
        y: i32,
        /// Declared width in cells.
        width: u32,
        /// Declared height in cells.
        height: u32,
    },
    /// A scenario was made for a map of another size.
    #[error(
        "line {line}: scenario is for a {scen_width} x {scen_height} map, but the map is \
         {map_width} x {map_height}"
    )]
    MapSizeMismatch {
        /// 1-based line number in the scenario file.
        line: usize,
        /// Width the scenario declares.
        scen_width: u32,
        /// Height the scenario declares.
        scen_height: u32,
        /// Width of the map given.
        map_width: u32,
        /// Height of the map given.
        map_height: u32,
    },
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

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn movingai_never_panics(text in "\\PC*") {
            let _ = super::movingai::parse(&text);
        }

        #[test]
        fn movingai_never_panics_on_map_like_text(
            h in 0u32..5, w in 0u32..5, body in "[.@TGSWx\n\r ]{0,40}",
        ) {
            let _ = super::movingai::parse(&format!("type octile\nheight {h}\nwidth {w}\nmap\n{body}"));
        }
    }
}
