//! ASCII-art map fixtures for tests: `#` is a wall, `.` free, and any other visible character
//! is a free cell remembered as a named marker (a robot start, a target), so a test reads like
//! the map it describes. Not a file format for users: no geometry, no escapes.
//!
//! Leading and trailing blank lines are ignored and the indentation common to all rows is
//! stripped, so fixtures can sit indented inside raw strings. Trailing spaces on a row are
//! ignored too (editors add and strip them invisibly). Resolution is 1 m per cell and the
//! origin `[0, 0]`.

use super::FormatError;
use crate::grid::{Cell, Grid, GridGeometry, Truth, TruthGrid};

/// A parsed fixture: the grid and its markers.
#[derive(Debug, Clone, PartialEq)]
pub struct AsciiMap {
    /// The map; marker cells are free.
    pub truth: TruthGrid,
    /// Every marker character with its cell, in reading order (row by row, west to east).
    pub markers: Vec<(char, Cell)>,
}

impl AsciiMap {
    /// The cell of the first marker `ch` in reading order, if any.
    pub fn marker(&self, ch: char) -> Option<Cell> {
        self.markers.iter().find(|(c, _)| *c == ch).map(|&(_, cell)| cell)
    }
}

/// Parses an ASCII fixture. Line numbers in errors count every line of `text`, blank ones
/// included, starting at 1.
///
/// # Errors
/// [`FormatError::Truncated`] when there is no row at all, [`FormatError::RowLength`] for a
/// row whose length differs from the first row's, [`FormatError::UnknownChar`] for a space or
/// control character inside a row, and [`FormatError::Grid`] for an impossible size.
pub fn parse(text: &str) -> Result<AsciiMap, FormatError> {
    let lines: Vec<(usize, &str)> = text
        .split('\n')
        .map(|l| l.strip_suffix('\r').unwrap_or(l).trim_end())
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .collect();
    let first = lines.iter().position(|(_, l)| !l.is_empty());
    let last = lines.iter().rposition(|(_, l)| !l.is_empty());
    let (Some(first), Some(last)) = (first, last) else {
        return Err(FormatError::Truncated { line: 1, expected: "a map row".into() });
    };
    let rows = &lines[first..=last];
    // Blank lines inside the map keep their zero width, so they are reported as short rows
    // rather than silently dropped.
    let indent = rows
        .iter()
        .filter(|(_, l)| !l.is_empty())
        .map(|(_, l)| l.len() - l.trim_start_matches([' ', '\t']).len())
        .min()
        .unwrap_or(0);

    let mut width = 0usize;
    let mut cells = Vec::new();
    let mut markers = Vec::new();
    for (row_idx, &(line, text)) in rows.iter().enumerate() {
        // `indent` counts leading ASCII spaces and tabs, present on every non-blank row, so
        // slicing there stays on a character boundary; a blank row is shorter and stays empty.
        let row = text.get(indent..).unwrap_or("");
        let got = row.chars().count();
        if row_idx == 0 {
            width = got;
        } else if got != width {
            return Err(FormatError::RowLength { line, got, expected: width });
        }
        for (col, ch) in row.chars().enumerate() {
            let column = indent + col + 1;
            cells.push(match ch {
                '#' => Truth::Occupied,
                '.' => Truth::Free,
                c if c.is_whitespace() || c.is_control() => {
                    return Err(FormatError::UnknownChar { line, column, ch });
                }
                c => {
                    markers.push((c, Cell::new(col as i32, row_idx as i32)));
                    Truth::Free
                }
            });
        }
    }
    let width = u32::try_from(width).unwrap_or(u32::MAX);
    let height = u32::try_from(rows.len()).unwrap_or(u32::MAX);
    let geom = GridGeometry::new(width, height, 1.0, [0.0, 0.0])?;
    Ok(AsciiMap { truth: Grid::from_cells(geom, cells)?, markers })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn indented_fixture_with_markers() {
        let map = parse(
            r"
            #####
            #A..#
            #.#B#
            #####
            ",
        )
        .unwrap();
        assert_eq!((map.truth.width(), map.truth.height()), (5, 4));
        assert_eq!(map.marker('A'), Some(Cell::new(1, 1)));
        assert_eq!(map.marker('B'), Some(Cell::new(3, 2)));
        assert_eq!(map.marker('C'), None);
        assert!(map.truth.is_free(Cell::new(1, 1)), "markers are free");
        assert!(!map.truth.is_free(Cell::new(2, 2)));
        assert_eq!(map.truth.free_count(), 5);
        assert_eq!(map.truth.geometry().resolution_m(), 1.0);
        assert_eq!(map.truth.geometry().origin_m(), [0.0, 0.0]);
    }

    #[test]
    fn markers_in_reading_order() {
        let map = parse("1.2\n3.1\n").unwrap();
        let want = [('1', Cell::new(0, 0)), ('2', Cell::new(2, 0)), ('3', Cell::new(0, 1))];
        assert_eq!(map.markers[..3], want);
        assert_eq!(map.markers[3], ('1', Cell::new(2, 1)));
        assert_eq!(map.marker('1'), Some(Cell::new(0, 0)), "first occurrence wins");
    }

    #[test]
    fn crlf_and_trailing_spaces() {
        let a = parse("#.#  \r\n...\r\n").unwrap();
        let b = parse("#.#\n...").unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn errors_name_the_line() {
        let cases = [
            ("", "line 1: unexpected end of input"),
            ("\n   \n", "line 1: unexpected end of input"),
            ("\n...\n..\n", "line 3: row has 2 cells, expected 3"),
            ("...\n\n...\n", "line 2: row has 0 cells, expected 3"),
            ("  ...\n  . .\n", "line 2, column 4: unknown map character ' '"),
            ("..\t.\n", "line 1, column 3"),
        ];
        for (text, want) in cases {
            let err = parse(text).unwrap_err().to_string();
            assert!(err.contains(want), "{text:?}: got {err:?}, want {want:?}");
        }
    }

    #[test]
    fn uneven_indentation_keeps_the_offset() {
        // The second row is indented one more space, so it starts with a space cell.
        let err = parse("  ..\n   ..\n").unwrap_err().to_string();
        assert!(err.contains("line 2: row has 3 cells"), "{err}");
    }

    proptest! {
        #[test]
        fn never_panics(text in "\\PC*") {
            let _ = parse(&text);
        }

        #[test]
        fn never_panics_on_map_like_text(text in "[#.AB \n\r\t]{0,80}") {
            if let Ok(map) = parse(&text) {
                prop_assert_eq!(map.truth.len(), map.truth.cells().len());
            }
        }
    }
}
