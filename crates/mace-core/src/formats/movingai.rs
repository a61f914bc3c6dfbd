//! MovingAI `.map` grids: `type octile`, `height H`, `width W`, `map`, then `H` rows of `W`
//! characters, row 0 on top. `.` `G` `S` are passable; `@` `O` `T` `W` are blocked (water
//! blocks ground robots). CRLF line endings are accepted. Resolution is 1 m per cell with the
//! origin at the lower-left corner, as the format has no geometry of its own.

use super::{FormatError, snippet};
use crate::grid::{Grid, GridGeometry, Truth, TruthGrid};

/// Parses a MovingAI `.map` file.
///
/// # Errors
/// A [`FormatError`] naming the line: a missing or malformed header, a row of the wrong
/// length, an unknown character, too few rows or text after the last row.
pub fn parse(text: &str) -> Result<TruthGrid, FormatError> {
    // A final line break ends the last line; it does not start an empty one, so a file cut
    // off after a header line reads as "unexpected end of input".
    let body = text.strip_suffix('\n').unwrap_or(text);
    let mut lines = body.split('\n').map(|l| l.strip_suffix('\r').unwrap_or(l)).enumerate();
    let mut next = |expected: &str| -> Result<(usize, &str), FormatError> {
        match lines.next() {
            Some((i, l)) => Ok((i + 1, l)),
            None => Err(FormatError::Truncated { line: 0, expected: expected.to_string() }),
        }
    };
    let header = |(line, text): (usize, &str), key: &str, expected: &str| {
        let mut parts = text.split_whitespace();
        match (parts.next(), parts.next(), parts.next()) {
            (Some(k), Some(v), None) if k == key => Ok(v.to_string()),
            _ => Err(FormatError::BadHeader {
                line,
                expected: expected.to_string(),
                found: snippet(text),
            }),
        }
    };
    let fix_line = |e: FormatError, line: usize| match e {
        FormatError::Truncated { expected, .. } => FormatError::Truncated { line, expected },
        e => e,
    };

    let l1 = next("`type octile`").map_err(|e| fix_line(e, 1))?;
    let kind = header(l1, "type", "`type octile`")?;
    if kind != "octile" {
        return Err(FormatError::BadHeader {
            line: l1.0,
            expected: "`type octile`".into(),
            found: snippet(l1.1),
        });
    }
    let dims = |l: (usize, &str), key: &str| -> Result<u32, FormatError> {
        let expected = format!("`{key} <positive integer>`");
        let v = header(l, key, &expected)?;
        match v.parse::<u32>() {
            Ok(n) if n > 0 => Ok(n),
            _ => Err(FormatError::BadHeader { line: l.0, expected, found: snippet(l.1) }),
        }
    };
    let height = dims(next("`height H`").map_err(|e| fix_line(e, 2))?, "height")?;
    let width = dims(next("`width W`").map_err(|e| fix_line(e, 3))?, "width")?;
    let l4 = next("`map`").map_err(|e| fix_line(e, 4))?;
    if l4.1.trim() != "map" {
        return Err(FormatError::BadHeader {
            line: 4,
            expected: "`map`".into(),
            found: snippet(l4.1),
        });
    }
    let geom = GridGeometry::new(width, height, 1.0, [0.0, 0.0])?;
    let mut cells = Vec::with_capacity(geom.len());
    for row in 0..height as usize {
        let line_no = 5 + row;
        let (_, text) = next("a map row").map_err(|e| fix_line(e, line_no))?;
        let got = text.chars().count();
        if got != width as usize {
            // A final empty line means the file ended early rather than a short row.
            if got == 0 && text.is_empty() {
                return Err(FormatError::Truncated {
                    line: line_no,
                    expected: format!("{} more map rows", height as usize - row),
                });
            }
            return Err(FormatError::RowLength { line: line_no, got, expected: width as usize });
        }
        for (col, ch) in text.chars().enumerate() {
            cells.push(match ch {
                '.' | 'G' | 'S' => Truth::Free,
                '@' | 'O' | 'T' | 'W' => Truth::Occupied,
                _ => return Err(FormatError::UnknownChar { line: line_no, column: col + 1, ch }),
            });
        }
    }
    for (i, l) in lines {
        if !l.trim().is_empty() {
            return Err(FormatError::TrailingData { line: i + 1 });
        }
    }
    Ok(Grid::from_cells(geom, cells)?)
}

/// Writes a grid as a MovingAI `.map` file (`.` free, `@` occupied, `\n` line endings).
/// [`parse`] reads it back unchanged.
pub fn write(truth: &TruthGrid) -> String {
    let (w, h) = (truth.width() as usize, truth.height() as usize);
    let mut s = String::with_capacity(40 + (w + 1) * h);
    s.push_str(&format!("type octile\nheight {h}\nwidth {w}\nmap\n"));
    for row in truth.cells().chunks(w) {
        s.extend(row.iter().map(|c| match c {
            Truth::Free => '.',
            Truth::Occupied => '@',
        }));
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Cell;

    const SMALL: &str = "type octile\nheight 2\nwidth 3\nmap\n.@T\nGSW\n";

    #[test]
    fn parses_every_character() {
        let g = parse(SMALL).unwrap();
        assert_eq!((g.width(), g.height()), (3, 2));
        let free: Vec<bool> = g.cells().iter().map(|&c| c == Truth::Free).collect();
        assert_eq!(free, [true, false, false, true, true, false]);
        assert!(g.is_free(Cell::new(1, 1)));
    }

    #[test]
    fn crlf_and_round_trip() {
        let g = parse(&SMALL.replace('\n', "\r\n")).unwrap();
        assert_eq!(parse(&write(&g)).unwrap(), g);
    }

    #[test]
    fn errors_name_the_line() {
        let cases = [
            ("", "line 1"),
            ("type octile\n", "line 2: unexpected end of input"),
            ("type octile\nheight 3\n", "line 3: unexpected end of input"),
            ("type hex\nheight 2\nwidth 3\nmap\n", "line 1"),
            ("type octile\nheight x\nwidth 3\nmap\n", "line 2"),
            ("type octile\nheight 2\nwidth 3\nmap\n...\n", "line 6"),
            ("type octile\nheight 2\nwidth 3\nmap\n...\n..\n", "line 6: row has 2 cells"),
            ("type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n", "line 6, column 2"),
            ("type octile\nheight 1\nwidth 3\nmap\n...\nextra\n", "line 6"),
        ];
        for (text, want) in cases {
            let err = parse(text).unwrap_err().to_string();
            assert!(err.contains(want), "{text:?}: got {err:?}, want {want:?}");
        }
    }
}
