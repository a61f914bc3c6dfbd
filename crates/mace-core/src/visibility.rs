//! The visible set of a cell: every cell within range whose centre is in line of sight, by
//! exact shadowcasting.
//!
//! The result equals `{ b : |a − b| ≤ range, los(a, b) }` for the definition of
//! [`crate::los`] (closed squares, corners block), including blocking cells at the edge of
//! sight, which are visible themselves. A property test checks this against a brute-force
//! loop over [`crate::los::los`].
//!
//! **Algorithm.** The plane around `origin` is split into eight octants; each is scanned row
//! by row (row `d` = distance along the octant's major axis), keeping the set of slopes `m`
//! (minor/major, in `[0, 1]`) that no blocking square in rows `1..d` touches. A blocking
//! square at `(d, c)` removes the closed slope interval `[(2c−1)/(2d+1), (2c+1)/(2d−1)]`: the
//! rays from the origin centre that meet it. A cell `(d, c)` is visible when `c/d` lies in the
//! surviving set (plus two corner rules for the diagonal; see `scan_octant`). Slopes are exact
//! rationals, so there is no epsilon anywhere.
//!
//! # Complexity
//! Each row visits only the columns inside surviving intervals plus one column at each
//! interval end, so one call costs `O(V + B)`, where `V` is the number of visible cells and
//! `B ≤ V` the number of interval ends (blocking cells bordering the visible set), plus
//! `O(range)` for the rim of the range disc. It does not grow with `range²` when walls close
//! in. It allocates nothing once the scratch buffers in [`FovScratch`] have grown.

use crate::grid::{Cell, GridGeometry};
use std::cmp::Ordering;

/// A non-negative rational slope `num / den` with `den > 0`, compared exactly.
#[derive(Clone, Copy, Debug)]
struct Slope {
    num: i64,
    den: i64,
}

impl Slope {
    const ZERO: Slope = Slope { num: 0, den: 1 };
    const ONE: Slope = Slope { num: 1, den: 1 };

    #[inline]
    fn cmp(self, other: Slope) -> Ordering {
        (self.num * other.den).cmp(&(other.num * self.den))
    }

    /// Largest integer `c` with `c ≤ self · d`.
    #[inline]
    fn floor_mul(self, d: i64) -> i64 {
        (self.num * d).div_euclid(self.den)
    }

    /// Smallest integer `c` with `c ≥ self · d`.
    #[inline]
    fn ceil_mul(self, d: i64) -> i64 {
        -((-self.num * d).div_euclid(self.den))
    }
}

/// An interval of slopes that no blocking square has touched yet.
#[derive(Clone, Copy, Debug)]
struct Interval {
    lo: Slope,
    lo_incl: bool,
    hi: Slope,
    hi_incl: bool,
}

impl Interval {
    /// Whether slope `c / d` lies in the interval.
    #[inline]
    fn contains(&self, c: i64, d: i64) -> bool {
        let s = Slope { num: c, den: d };
        let above = match s.cmp(self.lo) {
            Ordering::Greater => true,
            Ordering::Equal => self.lo_incl,
            Ordering::Less => false,
        };
        above
            && match s.cmp(self.hi) {
                Ordering::Less => true,
                Ordering::Equal => self.hi_incl,
                Ordering::Greater => false,
            }
    }
}

/// Reusable buffers for [`for_each_visible`]. Keep one per thread (or per robot) to avoid
/// allocating on every scan.
#[derive(Debug, Default, Clone)]
pub struct FovScratch {
    open: Vec<Interval>,
    next: Vec<Interval>,
    /// Closed slope intervals removed by the blocking squares of the current row.
    shadows: Vec<(Slope, Slope)>,
}

impl FovScratch {
    /// Empty buffers.
    pub fn new() -> Self {
        Self::default()
    }
}

/// The eight octant transforms: `(swap, major sign, minor sign)`. Octant coordinates
/// `(d, c)` map to the offset `(major·d, minor·c)`, with the axes swapped when `swap`.
const OCTANTS: [(bool, i32, i32); 8] = [
    (false, 1, 1),
    (false, 1, -1),
    (false, -1, 1),
    (false, -1, -1),
    (true, 1, 1),
    (true, 1, -1),
    (true, -1, 1),
    (true, -1, -1),
];

/// Calls `visit` once for every cell of `geom` within `range_cells` of `origin` (centre to
/// centre) that is in line of sight from it, `origin` included. `blocked` says which cells
/// stop sight; it is asked about cells outside the grid too and should answer `true` there.
///
/// # Complexity
/// `O(V + B + range)`; see the module docs.
pub fn for_each_visible(
    origin: Cell,
    range_cells: f64,
    geom: &GridGeometry,
    blocked: impl Fn(Cell) -> bool,
    scratch: &mut FovScratch,
    mut visit: impl FnMut(Cell),
) {
    if !geom.contains(origin) || range_cells.is_nan() || range_cells < 0.0 {
        return;
    }
    visit(origin);
    // Range on integer offsets: d² + c² ≤ r2. Clamp so the arithmetic stays in i64.
    let r = range_cells.min(f64::from(geom.width().max(geom.height())) * 2.0);
    let r2 = r * r;
    let max_row = r.floor() as i64;
    if max_row == 0 {
        return;
    }
    for &(swap, major, minor) in &OCTANTS {
        let to_cell = |d: i64, c: i64| -> Cell {
            let (d, c) = (d as i32, c as i32);
            if swap {
                Cell::new(origin.x + minor * c, origin.y + major * d)
            } else {
                Cell::new(origin.x + major * d, origin.y + minor * c)
            }
        };
        scan_octant(max_row, r2, &to_cell, &blocked, scratch, |d, c| {
            // Each axis and diagonal cell lies in two octants; emit it from one only.
            if (c == 0 && minor < 0) || (c == d && swap) {
                return;
            }
            let cell = to_cell(d, c);
            if geom.contains(cell) {
                visit(cell);
            }
        });
    }
}

/// Scans one octant; `emit(d, c)` receives each visible octant cell (`1 ≤ d`, `0 ≤ c ≤ d`).
fn scan_octant(
    max_row: i64,
    r2: f64,
    to_cell: &impl Fn(i64, i64) -> Cell,
    blocked: &impl Fn(Cell) -> bool,
    scratch: &mut FovScratch,
    mut emit: impl FnMut(i64, i64),
) {
    let FovScratch { open, next, shadows } = scratch;
    open.clear();
    // The origin's minor-axis neighbour (0, 1) touches only the diagonal ray, at the corner
    // it shares with the origin; a wall there hides the whole diagonal.
    let diagonal_open = !blocked(to_cell(0, 1));
    open.push(Interval { lo: Slope::ZERO, lo_incl: true, hi: Slope::ONE, hi_incl: diagonal_open });
    // Squares whose centre lies beyond range + 1 cannot touch a segment that ends in range.
    let rb = r2.sqrt() + 1.0;
    let rb2 = rb * rb;
    for d in 1..=max_row {
        if open.is_empty() {
            break;
        }
        let d2 = (d * d) as f64;
        let c_vis = if d2 <= r2 { (r2 - d2).sqrt().floor() as i64 } else { -1 };
        let c_blk = if d2 <= rb2 { (rb2 - d2).sqrt().floor() as i64 } else { -1 };
        shadows.clear();
        let mut last_examined = -1i64;
        for iv in open.iter() {
            let mut c_end = iv.hi.ceil_mul(d);
            // The square just past the diagonal, (d, d+1), touches the diagonal ray.
            if iv.hi_incl && iv.hi.cmp(Slope::ONE) == Ordering::Equal {
                c_end = c_end.max(d + 1);
            }
            let c_start = iv.lo.floor_mul(d).max(last_examined + 1).max(0);
            let c_end = c_end.min(c_blk.max(c_vis));
            for c in c_start..=c_end {
                let cell_blocks = blocked(to_cell(d, c));
                if c <= d && c <= c_vis && iv.contains(c, d) {
                    // The diagonal ray also grazes the corner of (d, d−1) in its own row.
                    let grazed = c == d && blocked(to_cell(d, d - 1));
                    if !grazed {
                        emit(d, c);
                    }
                }
                if cell_blocks {
                    shadows.push((
                        Slope { num: 2 * c - 1, den: 2 * d + 1 },
                        Slope { num: 2 * c + 1, den: 2 * d - 1 },
                    ));
                }
            }
            last_examined = last_examined.max(c_end);
        }
        if shadows.is_empty() {
            continue;
        }
        // Remove this row's shadows from the open set. Both lists are sorted by slope, so a
        // merge-like sweep would do; the lists are short, so a plain loop is clearer.
        for &(bl, bh) in shadows.iter() {
            next.clear();
            for iv in open.iter() {
                subtract(*iv, bl, bh, next);
            }
            std::mem::swap(open, next);
        }
    }
}

/// Pushes what is left of `iv` after removing the closed interval `[bl, bh]`.
#[inline]
fn subtract(iv: Interval, bl: Slope, bh: Slope, out: &mut Vec<Interval>) {
    // Disjoint when the shadow ends before the interval starts or starts after it ends.
    let ends_before = match bh.cmp(iv.lo) {
        Ordering::Less => true,
        Ordering::Equal => !iv.lo_incl,
        Ordering::Greater => false,
    };
    let starts_after = match bl.cmp(iv.hi) {
        Ordering::Greater => true,
        Ordering::Equal => !iv.hi_incl,
        Ordering::Less => false,
    };
    if ends_before || starts_after {
        out.push(iv);
        return;
    }
    if iv.lo.cmp(bl) == Ordering::Less {
        out.push(Interval { lo: iv.lo, lo_incl: iv.lo_incl, hi: bl, hi_incl: false });
    }
    if bh.cmp(iv.hi) == Ordering::Less {
        out.push(Interval { lo: bh, lo_incl: false, hi: iv.hi, hi_incl: iv.hi_incl });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::los::los;
    use proptest::prelude::*;
    use std::collections::BTreeSet;

    fn visible(w: u32, h: u32, walls: &[bool], origin: Cell, range: f64) -> BTreeSet<Cell> {
        let geom = GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap();
        let blocked = |c: Cell| geom.try_idx(c).is_none_or(|i| walls[i]);
        let mut out = BTreeSet::new();
        let mut n = 0;
        for_each_visible(origin, range, &geom, blocked, &mut FovScratch::new(), |c| {
            n += 1;
            out.insert(c);
        });
        assert_eq!(n, out.len(), "a cell was visited twice");
        out
    }

    fn brute(w: u32, h: u32, walls: &[bool], origin: Cell, range: f64) -> BTreeSet<Cell> {
        let geom = GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap();
        let blocked = |c: Cell| geom.try_idx(c).is_none_or(|i| walls[i]);
        (0..geom.len())
            .map(|i| geom.cell(i))
            .filter(|&b| (origin.dist2_cells(b) as f64) <= range * range && los(origin, b, blocked))
            .collect()
    }

    #[test]
    fn open_field_is_the_disc() {
        let walls = vec![false; 21 * 21];
        let got = visible(21, 21, &walls, Cell::new(10, 10), 5.0);
        assert_eq!(got, brute(21, 21, &walls, Cell::new(10, 10), 5.0));
        assert_eq!(got.len(), 81, "lattice points in a disc of radius 5");
    }

    #[test]
    fn wall_ahead_casts_a_shadow() {
        // A wall at (5, 5) seen from (2, 5) hides (8, 5) but is itself visible.
        let (w, h) = (11, 11);
        let mut walls = vec![false; 121];
        walls[5 * 11 + 5] = true;
        let got = visible(w, h, &walls, Cell::new(2, 5), 20.0);
        assert!(got.contains(&Cell::new(5, 5)));
        assert!(!got.contains(&Cell::new(8, 5)));
        assert_eq!(got, brute(w, h, &walls, Cell::new(2, 5), 20.0));
    }

    #[test]
    fn corner_neighbour_hides_the_diagonal() {
        let mut walls = vec![false; 25];
        walls[2 * 5 + 3] = true; // (3, 2), east of the origin (2, 2)
        let got = visible(5, 5, &walls, Cell::new(2, 2), 10.0);
        assert!(!got.contains(&Cell::new(3, 3)));
        assert!(!got.contains(&Cell::new(3, 1)));
        assert!(!got.contains(&Cell::new(4, 2)));
        assert_eq!(got, brute(5, 5, &walls, Cell::new(2, 2), 10.0));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]
        #[test]
        fn shadowcasting_equals_brute_force_los(
            w in 1u32..24, h in 1u32..24,
            density in 0u32..60,
            seed in any::<u64>(),
            ox in 0u32..24, oy in 0u32..24,
            range in 0.0f64..30.0,
        ) {
            let n = (w * h) as usize;
            let mut s = seed | 1;
            let walls: Vec<bool> = (0..n).map(|_| {
                s ^= s << 13; s ^= s >> 7; s ^= s << 17;
                (s % 100) < u64::from(density)
            }).collect();
            let origin = Cell::new((ox % w) as i32, (oy % h) as i32);
            prop_assert_eq!(visible(w, h, &walls, origin, range), brute(w, h, &walls, origin, range));
        }
    }
}
