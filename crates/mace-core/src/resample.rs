//! A ground truth at a coarser resolution (`mace run --cell-size`): fine maps (ROS SLAM maps
//! at 0.025–0.1 m per cell) cost per step roughly with their cell count, and a coarser grid
//! of the same world is the user's way to trade detail for speed.
//!
//! A coarse cell covers the square of the world it spans; it is blocked when any fine cell
//! overlapping that square is blocked, or when the square reaches past the map's edge. So a
//! coarse free cell is free everywhere, robots never pass through a wall, but a passage
//! narrower than about two coarse cells can close. [`TruthGrid::free_components`] counts the
//! free areas, so a caller can warn when resampling split or removed some.
//!
//! The coarse grid keeps the world frame: the same origin (the lower-left corner), and as
//! many rows and columns as cover the fine map.

use crate::grid::{GridError, GridGeometry, Truth, TruthGrid};

/// `truth` resampled to cells of `cell_size_m` metres.
///
/// # Errors
/// [`GridError::BadResolution`] when `cell_size_m` is not finite or is finer than the map's
/// own resolution (resampling would invent detail); a size equal to it returns the map as
/// it is.
///
/// # Complexity
/// `O(fine cells + coarse cells)`.
pub fn coarsen(truth: &TruthGrid, cell_size_m: f64) -> Result<TruthGrid, GridError> {
    let g = truth.geometry();
    let r = g.resolution_m();
    if !(cell_size_m.is_finite() && cell_size_m >= r * (1.0 - 1e-9)) {
        return Err(GridError::BadResolution(cell_size_m));
    }
    if (cell_size_m - r).abs() <= r * 1e-9 {
        return Ok(truth.clone());
    }
    let ratio = cell_size_m / r;
    let (w, h) = (g.width() as usize, g.height() as usize);
    let cw = ((w as f64) / ratio - 1e-9).ceil().max(1.0) as u32;
    let ch = ((h as f64) / ratio - 1e-9).ceil().max(1.0) as u32;
    let geom = GridGeometry::new(cw, ch, cell_size_m, g.origin_m())?;
    // The fine columns (or rows counted from the bottom) a coarse index spans; `None` when
    // the span reaches past the map.
    let span = |k: usize, n: usize| -> Option<(usize, usize)> {
        let lo = ((k as f64) * ratio + 1e-9).floor() as usize;
        let hi = (((k + 1) as f64) * ratio - 1e-9).ceil() as usize;
        (hi <= n).then_some((lo, hi))
    };
    // Blocked columns of each fine row per coarse column, then rows: a row-pass marks, for
    // every fine row, which coarse columns hold a blocked fine cell.
    let mut row_blocked = vec![false; h * cw as usize];
    for y in 0..h {
        let row = &truth.cells()[y * w..(y + 1) * w];
        for cx in 0..cw as usize {
            row_blocked[y * cw as usize + cx] = match span(cx, w) {
                Some((lo, hi)) => row[lo..hi].contains(&Truth::Occupied),
                None => true,
            };
        }
    }
    let mut cells = vec![Truth::Free; geom.len()];
    for cy in 0..ch as usize {
        // Coarse row `cy` from the top is row `ch - 1 - cy` from the bottom.
        let from_bottom = ch as usize - 1 - cy;
        let rows = span(from_bottom, h).map(|(lo, hi)| (h - hi, h - lo));
        for cx in 0..cw as usize {
            let blocked = match rows {
                Some((top, bottom)) => (top..bottom).any(|y| row_blocked[y * cw as usize + cx]),
                None => true,
            };
            if blocked {
                cells[cy * cw as usize + cx] = Truth::Occupied;
            }
        }
    }
    TruthGrid::from_cells(geom, cells)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formats::ascii;

    fn grid(rows: &[&str], res: f64) -> TruthGrid {
        let h = rows.len() as u32;
        let w = rows[0].len() as u32;
        let cells = rows
            .iter()
            .flat_map(|r| r.chars().map(|c| if c == '#' { Truth::Occupied } else { Truth::Free }))
            .collect();
        TruthGrid::from_cells(GridGeometry::new(w, h, res, [1.0, 2.0]).unwrap(), cells).unwrap()
    }

    fn rows(t: &TruthGrid) -> Vec<String> {
        let w = t.width() as usize;
        t.cells()
            .chunks(w)
            .map(|r| r.iter().map(|&c| if c == Truth::Occupied { '#' } else { '.' }).collect())
            .collect()
    }

    #[test]
    fn a_coarse_cell_is_blocked_when_any_fine_cell_is() {
        let fine = grid(&["....", "...#", "....", "#..."], 0.5);
        let coarse = coarsen(&fine, 1.0).unwrap();
        assert_eq!(rows(&coarse), [".#", "#."]);
        let g = coarse.geometry();
        assert_eq!(
            (g.width(), g.height(), g.resolution_m(), g.origin_m()),
            (2, 2, 1.0, [1.0, 2.0])
        );
        assert_eq!(coarsen(&fine, 0.5).unwrap(), fine);
        assert!(coarsen(&fine, 0.25).is_err());
        assert!(coarsen(&fine, f64::NAN).is_err());
    }

    #[test]
    fn a_partial_coarse_cell_at_the_edge_is_blocked_and_the_bottom_stays_put() {
        // 3 x 3 cells of 1 m at 2 m: 2 x 2 cells; the right column and the top row reach past
        // the map (the origin is the lower-left corner, so the grid grows upwards).
        let fine = grid(&["...", "...", "..."], 1.0);
        let coarse = coarsen(&fine, 2.0).unwrap();
        assert_eq!(rows(&coarse), ["##", ".#"]);
    }

    #[test]
    fn a_narrow_passage_closes_and_the_components_show_it() {
        // Two rooms joined by a one-cell gap in a wall of 0.5 m cells: at 1 m the gap's coarse
        // cell also covers wall, so the rooms separate.
        let fine = grid(
            &[
                "........", //
                "........", //
                "####.###", //
                "........", //
                "........", //
                "........",
            ],
            0.5,
        );
        assert_eq!(fine.free_components().1, 1);
        let coarse = coarsen(&fine, 1.0).unwrap();
        assert_eq!(rows(&coarse), ["....", "####", "...."]);
        assert_eq!(coarse.free_components().1, 2);
    }

    #[test]
    fn components_follow_the_movement_rule() {
        // Diagonal neighbours with both corners blocked are not connected.
        let t = ascii::parse(".#\n#.\n").unwrap().truth;
        assert_eq!(t.free_components().1, 2);
        let t = ascii::parse("..\n#.\n").unwrap().truth;
        assert_eq!(t.free_components().1, 1);
    }
}
