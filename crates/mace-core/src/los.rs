//! Line of sight between cell centres: the one definition used by the LiDAR sensor, the
//! communication models and the planning graphs.
//!
//! **Definition.** The straight segment between the centres of `a` and `b` is blocked when it
//! touches the *closed* square of a blocking cell other than `a` and `b` themselves. Touching
//! counts, so a segment through the shared corner of two diagonal walls is blocked: sight,
//! like movement, never cuts a corner. The definition is purely geometric, so it is symmetric:
//! `los(a, b) == los(b, a)`. The traversal below also canonicalises the endpoint order, so
//! symmetry holds by construction as well.
//!
//! The cells the segment touches are its *supercover*; [`for_each_crossed`] walks them with
//! exact integer arithmetic (no floating point, no epsilon).

use crate::grid::Cell;

/// Calls `visit` for every cell whose closed square the segment between the centres of `a`
/// and `b` touches, **excluding** `a` and `b`. Stops early and returns `false` as soon as
/// `visit` returns `false`; returns `true` otherwise.
///
/// The endpoints are put in a canonical order first, so the visited set and the result are
/// the same for `(a, b)` and `(b, a)`.
///
/// # Complexity
/// `O(|dx| + |dy|)` time, no allocation.
pub fn for_each_crossed(a: Cell, b: Cell, mut visit: impl FnMut(Cell) -> bool) -> bool {
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    let nx = i64::from((b.x - a.x).abs());
    let ny = i64::from((b.y - a.y).abs());
    let sx = (b.x - a.x).signum();
    let sy = (b.y - a.y).signum();
    let (mut x, mut y) = (a.x, a.y);
    let (mut ix, mut iy) = (0i64, 0i64);
    while ix < nx || iy < ny {
        // Compare where the segment leaves the current cell: through the vertical side
        // (next x boundary) or the horizontal side (next y boundary), in units where both
        // are integers. Equal means it passes exactly through the corner.
        let to_x = (1 + 2 * ix) * ny;
        let to_y = (1 + 2 * iy) * nx;
        if to_x == to_y {
            // Through a corner: the two side cells touch the segment at that point.
            if !visit_inner(Cell::new(x + sx, y), a, b, &mut visit)
                || !visit_inner(Cell::new(x, y + sy), a, b, &mut visit)
            {
                return false;
            }
            x += sx;
            y += sy;
            ix += 1;
            iy += 1;
        } else if to_x < to_y {
            x += sx;
            ix += 1;
        } else {
            y += sy;
            iy += 1;
        }
        if !visit_inner(Cell::new(x, y), a, b, &mut visit) {
            return false;
        }
    }
    true
}

#[inline]
fn visit_inner(c: Cell, a: Cell, b: Cell, visit: &mut impl FnMut(Cell) -> bool) -> bool {
    if c == a || c == b { true } else { visit(c) }
}

/// Whether the segment between the centres of `a` and `b` touches no blocking cell other
/// than the endpoints. `blocked` decides what blocks (a wall in truth, a non-free cell in a
/// belief, …); cells outside the map should report blocked.
///
/// Symmetric for every pair: `los(a, b, f) == los(b, a, f)`.
///
/// # Complexity
/// `O(|dx| + |dy|)` calls of `blocked` at most.
#[inline]
pub fn los(a: Cell, b: Cell, blocked: impl Fn(Cell) -> bool) -> bool {
    for_each_crossed(a, b, |c| !blocked(c))
}

/// Number of blocking cells the segment between `a` and `b` touches, endpoints excluded.
/// Used by the attenuation communication model.
///
/// # Complexity
/// `O(|dx| + |dy|)`.
pub fn count_blocked(a: Cell, b: Cell, blocked: impl Fn(Cell) -> bool) -> u32 {
    let mut n = 0;
    for_each_crossed(a, b, |c| {
        n += u32::from(blocked(c));
        true
    });
    n
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::collections::BTreeSet;

    fn crossed(a: Cell, b: Cell) -> BTreeSet<Cell> {
        let mut s = BTreeSet::new();
        for_each_crossed(a, b, |c| {
            s.insert(c);
            true
        });
        s
    }

    /// Independent reference: a cell's closed square touches the segment iff the segment
    /// meets it, tested exactly in doubled integer coordinates with a separating-axis test.
    fn touches(a: Cell, b: Cell, c: Cell) -> bool {
        // Doubled coordinates: centres at 2x+1, square of c spans [2cx, 2cx+2].
        let (ax, ay) = (2 * i64::from(a.x) + 1, 2 * i64::from(a.y) + 1);
        let (bx, by) = (2 * i64::from(b.x) + 1, 2 * i64::from(b.y) + 1);
        let (x0, x1) = (2 * i64::from(c.x), 2 * i64::from(c.x) + 2);
        let (y0, y1) = (2 * i64::from(c.y), 2 * i64::from(c.y) + 2);
        if ax.max(bx) < x0 || ax.min(bx) > x1 || ay.max(by) < y0 || ay.min(by) > y1 {
            return false;
        }
        // The line must not leave all four corners strictly on one side.
        let side = |px: i64, py: i64| (bx - ax) * (py - ay) - (by - ay) * (px - ax);
        let s = [side(x0, y0), side(x1, y0), side(x0, y1), side(x1, y1)];
        !(s.iter().all(|&v| v > 0) || s.iter().all(|&v| v < 0))
    }

    #[test]
    fn straight_and_diagonal() {
        let a = Cell::new(0, 0);
        assert_eq!(crossed(a, Cell::new(3, 0)), [Cell::new(1, 0), Cell::new(2, 0)].into());
        // A diagonal passes through corners, touching both side cells there.
        let d = crossed(a, Cell::new(2, 2));
        assert_eq!(
            d,
            [Cell::new(1, 0), Cell::new(0, 1), Cell::new(1, 1), Cell::new(2, 1), Cell::new(1, 2)]
                .into()
        );
        assert!(crossed(a, Cell::new(1, 0)).is_empty());
        assert!(crossed(a, a).is_empty());
    }

    #[test]
    fn diagonal_pinch_blocks_sight() {
        // #.
        // .#   looking from bottom-left to top-right through the shared corner.
        let walls = [Cell::new(0, 0), Cell::new(1, 1)];
        let blocked = |c: Cell| walls.contains(&c);
        assert!(!los(Cell::new(0, 1), Cell::new(1, 0), blocked));
        assert!(!los(Cell::new(1, 0), Cell::new(0, 1), blocked));
    }

    proptest! {
        #[test]
        fn supercover_matches_geometry(ax in -6i32..6, ay in -6i32..6, bx in -6i32..6, by in -6i32..6) {
            let (a, b) = (Cell::new(ax, ay), Cell::new(bx, by));
            let got = crossed(a, b);
            let mut want = BTreeSet::new();
            for x in ax.min(bx) - 1..=ax.max(bx) + 1 {
                for y in ay.min(by) - 1..=ay.max(by) + 1 {
                    let c = Cell::new(x, y);
                    if c != a && c != b && touches(a, b, c) {
                        want.insert(c);
                    }
                }
            }
            prop_assert_eq!(got, want);
        }

        #[test]
        fn los_is_symmetric(
            seed in any::<u64>(),
            ax in 0i32..16, ay in 0i32..16, bx in 0i32..16, by in 0i32..16,
        ) {
            // A pseudo-random wall pattern from the seed.
            let blocked = |c: Cell| {
                let h = (c.x as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
                    ^ (c.y as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F) ^ seed;
                h.wrapping_mul(0x1656_67B1_9E37_79F9) >> 61 == 0
            };
            let (a, b) = (Cell::new(ax, ay), Cell::new(bx, by));
            prop_assert_eq!(los(a, b, blocked), los(b, a, blocked));
            prop_assert_eq!(count_blocked(a, b, blocked), count_blocked(b, a, blocked));
        }
    }
}
