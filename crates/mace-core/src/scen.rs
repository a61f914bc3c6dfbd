//! MovingAI `.scen` scenario files (start, goal and optimal path length per line) and a
//! checker that recomputes every length on a map with [`crate::paths::astar`].
//!
//! The benchmark's lengths use exactly the movement model of [`crate::paths`]: 8-connected,
//! diagonal √2, no corner cutting. So the checker is a test of the path code against public
//! ground truth, and of a map file against the scenarios published with it. Parsing takes a
//! string; reading the file is the caller's business.

use crate::formats::{FormatError, snippet};
use crate::grid::{Cell, TruthGrid};
use crate::paths::{PathScratch, astar};

/// How far a computed length may be from the file's optimal length and still match, in cells.
/// The files print eight decimals; float sums over a few thousand moves stay far inside this.
pub const LENGTH_TOLERANCE_CELLS: f64 = 1e-4;

/// One scenario line.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenEntry {
    /// 1-based line number in the file.
    pub line: usize,
    /// Difficulty bucket (the benchmark groups lines by optimal length).
    pub bucket: u32,
    /// The map file the scenario was made for, as written.
    pub map_name: String,
    /// Width of that map in cells.
    pub map_width: u32,
    /// Height of that map in cells.
    pub map_height: u32,
    /// Start cell (`x` column, `y` row with row 0 on top).
    pub start: Cell,
    /// Goal cell.
    pub goal: Cell,
    /// Optimal 8-connected path length, in cells.
    pub optimal_length_cells: f64,
}

/// A parsed scenario file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scen {
    /// The scenario lines in file order.
    pub entries: Vec<ScenEntry>,
}

/// Parses a `.scen` file: `version 1` (or `version 1.0`), then one scenario per line with nine
/// tab- or space-separated fields: bucket, map name, map width, map height, start x, start y,
/// goal x, goal y, optimal length. Blank lines are skipped; CRLF is accepted. With tabs
/// present only tabs separate fields, so map names may contain spaces.
///
/// # Errors
/// A [`FormatError`] naming the line: a missing or wrong version line, a line with the wrong
/// number of fields, a field that is not a number of the right kind, a start or goal outside
/// the map size the line declares.
pub fn parse(text: &str) -> Result<Scen, FormatError> {
    let mut lines = text
        .split('\n')
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .enumerate()
        .map(|(i, l)| (i + 1, l));
    let expected_version = "`version 1`";
    let (_, first) = lines.next().unwrap_or((1, ""));
    let first = first.trim_start_matches('\u{feff}');
    let mut parts = first.split_whitespace();
    let version_ok = match (parts.next(), parts.next(), parts.next()) {
        (Some("version"), Some(v), None) => v.parse::<f64>().is_ok_and(|v| v == 1.0),
        _ => false,
    };
    if !version_ok {
        if first.trim().is_empty() && text.trim().is_empty() {
            return Err(FormatError::Truncated { line: 1, expected: expected_version.into() });
        }
        return Err(FormatError::BadHeader {
            line: 1,
            expected: expected_version.into(),
            found: snippet(first),
        });
    }

    let mut entries = Vec::new();
    for (line, text) in lines {
        let text = text.trim();
        if text.is_empty() {
            continue;
        }
        let fields: Vec<&str> = if text.contains('\t') {
            text.split('\t').map(str::trim).collect()
        } else {
            text.split_whitespace().collect()
        };
        if fields.len() != 9 {
            return Err(FormatError::FieldCount { line, got: fields.len(), expected: 9 });
        }
        let field = |i: usize, name: &'static str, expected: &'static str| FormatError::ScenField {
            line,
            field: name,
            expected,
            found: snippet(fields[i]),
        };
        let count = |i: usize, name: &'static str| {
            fields[i].parse::<u32>().map_err(|_| field(i, name, "a whole number"))
        };
        let size = |i: usize, name: &'static str| match fields[i].parse::<u32>() {
            Ok(n) if n > 0 => Ok(n),
            _ => Err(field(i, name, "a positive whole number")),
        };
        let coord = |i: usize, name: &'static str| {
            fields[i].parse::<i32>().map_err(|_| field(i, name, "a whole number"))
        };
        let bucket = count(0, "bucket")?;
        if fields[1].is_empty() {
            return Err(field(1, "map name", "a map file name"));
        }
        let map_width = size(2, "map width")?;
        let map_height = size(3, "map height")?;
        let start = Cell::new(coord(4, "start x")?, coord(5, "start y")?);
        let goal = Cell::new(coord(6, "goal x")?, coord(7, "goal y")?);
        let optimal_length_cells = match fields[8].parse::<f64>() {
            Ok(l) if l.is_finite() && l >= 0.0 => l,
            _ => return Err(field(8, "optimal length", "a non-negative number")),
        };
        for (what, cell) in [("start", start), ("goal", goal)] {
            let inside = cell.x >= 0
                && cell.y >= 0
                && (cell.x as u32) < map_width
                && (cell.y as u32) < map_height;
            if !inside {
                return Err(FormatError::OutOfBounds {
                    line,
                    what,
                    x: cell.x,
                    y: cell.y,
                    width: map_width,
                    height: map_height,
                });
            }
        }
        entries.push(ScenEntry {
            line,
            bucket,
            map_name: fields[1].to_string(),
            map_width,
            map_height,
            start,
            goal,
            optimal_length_cells,
        });
    }
    Ok(Scen { entries })
}

/// The outcome of one scenario line on a map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScenCheck {
    /// 1-based line number in the scenario file.
    pub line: usize,
    /// Start cell.
    pub start: Cell,
    /// Goal cell.
    pub goal: Cell,
    /// The file's optimal length, cells.
    pub expected_cells: f64,
    /// The length [`astar`] found, cells; `None` when the goal is unreachable or an end lies
    /// on a wall.
    pub computed_cells: Option<f64>,
}

impl ScenCheck {
    /// Whether the computed length equals the expected one within
    /// [`LENGTH_TOLERANCE_CELLS`]. An unreachable goal never matches.
    pub fn matches(&self) -> bool {
        self.computed_cells
            .is_some_and(|c| (c - self.expected_cells).abs() <= LENGTH_TOLERANCE_CELLS)
    }
}

/// Recomputes every scenario's shortest path on `truth` (through free cells, 8-connected,
/// no corner cutting) and pairs it with the expected length, in file order.
///
/// # Errors
/// [`FormatError::MapSizeMismatch`] naming the first line whose declared map size differs
/// from `truth`'s: such a scenario was made for another map.
///
/// # Complexity
/// One A* per line, each `O(k log k)` in the cells it expands (at worst the whole map), with
/// one [`PathScratch`] reused across lines.
pub fn check(scen: &Scen, truth: &TruthGrid) -> Result<Vec<ScenCheck>, FormatError> {
    if let Some(e) =
        scen.entries.iter().find(|e| (e.map_width, e.map_height) != (truth.width(), truth.height()))
    {
        return Err(FormatError::MapSizeMismatch {
            line: e.line,
            scen_width: e.map_width,
            scen_height: e.map_height,
            map_width: truth.width(),
            map_height: truth.height(),
        });
    }
    let geom = truth.geometry();
    let mut scratch = PathScratch::new(geom);
    let mut path = Vec::new();
    let passable = |idx: usize| truth.is_free(geom.cell(idx));
    Ok(scen
        .entries
        .iter()
        .map(|e| {
            // A* starts from any start cell; a scenario that starts on a wall is broken, and
            // reporting it as unreachable makes it a mismatch instead of a silent pass.
            let ends_free = truth.is_free(e.start) && truth.is_free(e.goal);
            let computed_cells = if ends_free {
                astar(geom, passable, e.start, e.goal, &mut scratch, &mut path)
            } else {
                None
            };
            ScenCheck {
                line: e.line,
                start: e.start,
                goal: e.goal,
                expected_cells: e.optimal_length_cells,
                computed_cells,
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formats::ascii;
    use proptest::prelude::*;

    const MAP: &str = r"
        ....
        .##.
        ....
    ";

    fn truth() -> TruthGrid {
        ascii::parse(MAP).unwrap().truth
    }

    #[test]
    fn parses_tabs_and_spaces() {
        let text = "version 1.0\r\n0\tm.map\t4\t3\t0\t0\t3\t2\t4.82842712\r\n\n\
                    1 m.map 4 3 3 0 0 0 3\n";
        let s = parse(text).unwrap();
        assert_eq!(s.entries.len(), 2);
        let e = &s.entries[0];
        assert_eq!((e.line, e.bucket, e.map_name.as_str()), (2, 0, "m.map"));
        assert_eq!((e.map_width, e.map_height), (4, 3));
        assert_eq!((e.start, e.goal), (Cell::new(0, 0), Cell::new(3, 2)));
        assert_eq!(s.entries[1].line, 4);
        assert_eq!(parse("version 1\n").unwrap(), Scen::default());
    }

    #[test]
    fn map_names_with_spaces_need_tabs() {
        let s = parse("version 1\n0\tmy map.map\t4\t3\t0\t0\t1\t0\t1\n").unwrap();
        assert_eq!(s.entries[0].map_name, "my map.map");
    }

    #[test]
    fn errors_name_the_line() {
        let row = "0\tm.map\t4\t3\t0\t0\t3\t2\t4.8";
        let cases = [
            (String::new(), "line 1: unexpected end of input, expected `version 1`"),
            ("version 2\n".into(), "line 1: expected `version 1`, found `version 2`"),
            (format!("{row}\n"), "line 1: expected `version 1`"),
            ("version 1\n0 m.map 4 3 0 0\n".into(), "line 2: 6 fields, expected 9"),
            (
                format!("version 1\n{row}\n{}\n", row.replace("4.8", "x")),
                "line 3: optimal length: expected a",
            ),
            (format!("version 1\n{}\n", row.replace("\t4\t", "\t0\t")), "map width"),
            (format!("version 1\n{}\n", row.replacen("\t0\t0", "\tx\t0", 1)), "start x: exp"),
            (format!("version 1\n{}\n", row.replacen("\t0\t0", "\t-1\t0", 1)), "start (-1, 0)"),
            (format!("version 1\n{}\n", row.replace("3\t2\t", "4\t2\t")), "line 2: goal (4, 2)"),
        ];
        for (text, want) in cases {
            let err = parse(&text).unwrap_err().to_string();
            assert!(err.contains(want), "{text:?}: got {err:?}, want {want:?}");
        }
    }

    #[test]
    fn check_recomputes_lengths() {
        // (0,0) → (3,2) goes round the wall block in 5 straight moves: every diagonal that
        // would shorten it touches a wall corner, and (1,0) → (0,1) may not cut past (1,1).
        let text = "version 1\n0 m 4 3 0 0 3 2 5\n0 m 4 3 0 0 3 0 3\n0 m 4 3 0 0 3 0 2.5\n\
                    0 m 4 3 0 0 1 1 1.41\n0 m 4 3 1 0 0 1 2\n";
        let checks = check(&parse(text).unwrap(), &truth()).unwrap();
        let got: Vec<(usize, bool)> = checks.iter().map(|c| (c.line, c.matches())).collect();
        assert_eq!(got, [(2, true), (3, true), (4, false), (5, false), (6, true)]);
        assert_eq!(checks[2].computed_cells, Some(3.0));
        assert_eq!(checks[3].computed_cells, None, "goal on a wall");

        // In open space a diagonal costs √2, and the file's 8 decimals are within tolerance.
        let open = ascii::parse("...\n...\n").unwrap().truth;
        let text = format!("version 1\n0 m 3 2 0 0 2 1 {:.8}\n", 1.0 + std::f64::consts::SQRT_2);
        assert!(check(&parse(&text).unwrap(), &open).unwrap()[0].matches());
    }

    #[test]
    fn check_rejects_other_map_sizes() {
        let s = parse("version 1\n0 m 4 3 0 0 1 0 1\n0 m 5 3 0 0 1 0 1\n").unwrap();
        let err = check(&s, &truth()).unwrap_err().to_string();
        assert_eq!(err, "line 3: scenario is for a 5 x 3 map, but the map is 4 x 3");
    }

    #[test]
    fn unreachable_goal_never_matches() {
        let truth = ascii::parse(".#.\n.#.\n").unwrap().truth;
        let checks = check(&parse("version 1\n0 m 3 2 0 0 2 0 2\n").unwrap(), &truth).unwrap();
        assert_eq!(checks[0].computed_cells, None);
        assert!(!checks[0].matches());
    }

    proptest! {
        #[test]
        fn parse_never_panics(text in "\\PC*") {
            let _ = parse(&text);
        }

        #[test]
        fn parse_never_panics_on_scen_like_text(
            body in "[0-9a-z. \t\n-]{0,120}",
        ) {
            let _ = parse(&format!("version 1\n{body}"));
        }
    }
}
