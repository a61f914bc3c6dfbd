//! The visible set of a cell: every cell within range whose centre is in line of sight, by
//! exact shadowcasting.
//!
//! The result equals `{ b : |a − b| ≤ range, los(a, b) }` for the definition of
//! [`crate::los`] (closed squares, corners block), including blocking cells at the edge of
//! sight, which are visible themselves. A property test checks this against a brute-force
//! loop over [`crate::los::los`]. Cells outside the grid count as blocking; they cannot
//! change what is visible inside it, because the segment between two cell centres of the
//! grid stays half a cell away from every square outside it.
//!
//! **Algorithm.** The plane around `origin` is split into eight octants; each is scanned row
//! by row (row `d` = distance along the octant's major axis), keeping the set of slopes `m`
//! (minor/major, in `[0, 1]`) that no blocking square in rows `1..d` touches. A blocking
//! square at `(d, c)` removes the closed slope interval `[(2c−1)/(2d+1), (2c+1)/(2d−1)]`: the
//! rays from the origin centre that meet it. A cell `(d, c)` is visible when `c/d` lies in the
//! surviving set (plus two corner rules for the diagonal; see `scan_octant`). Slopes are exact
//! rationals, so there is no epsilon anywhere.
//!
//! **Speed.** Each surviving interval is turned into two integer column ranges per row (the
//! columns to test for blocking, and the visible ones), so the per-cell work is one
//! predicate call and two integer compares. The interval ends carry `⌊slope · d⌋` and its
//! remainder from row to row, and the range rim of each row is stepped down from the
//! previous row's and shared by the eight octants, so a scan does no division and no square
//! root. Cells are addressed by flat index with per-octant strides (and, for the [`Cell`]
//! entry point, by coordinates stepped alongside); the part of a row beyond the grid is
//! clamped away (it is one blocking run, never visited), and rows beyond the grid end the
//! scan. A run of adjacent blocking cells in a row casts one merged shadow, and the shadows
//! are subtracted from the sorted open set in one merging sweep. [`for_each_visible_idx`]
//! (predicate and visitor on flat indices) is the entry point for callers holding the cell
//! slice; [`for_each_visible`] is the same scan for callers that think in [`Cell`]s. Both
//! visit cells in the same order: origin first, then octant by octant, row by row, column
//! by column.
//!
//! # Complexity
//! Each row visits only the columns inside surviving intervals plus one column at each
//! interval end, so one call costs `O(V + B)`, where `V` is the number of visible cells and
//! `B ≤ V` the number of interval ends (blocking cells bordering the visible set), plus
//! `O(range)` for the rim of the range disc. It does not grow with `range²` when walls close
//! in. It allocates nothing once the scratch buffers in [`FovScratch`] have grown.

use crate::grid::{Cell, GridGeometry};
use std::cmp::Ordering;

/// A rational slope `num / den` with `den > 0`, compared exactly.
#[derive(Clone, Copy, Debug)]
struct Slope {
    num: i64,
    den: i64,
}

impl Slope {
    #[inline]
    fn cmp(self, other: Slope) -> Ordering {
        (self.num * other.den).cmp(&(other.num * self.den))
    }
}

/// One end of an open interval: a slope `s` in `[0, 1]` and, for the current row `d`, the
/// quotient and remainder of `s.num · d` by `s.den`, so that `⌊s·d⌋ = q` and
/// `⌈s·d⌉ = q + (r ≠ 0)`. Stepping to the next row adds `s.num ≤ s.den` to the remainder, so
/// the scan does no division.
#[derive(Clone, Copy, Debug)]
struct End {
    s: Slope,
    q: i64,
    r: i64,
}

impl End {
    /// An end at row 0.
    const fn at_row_0(num: i64, den: i64) -> End {
        End { s: Slope { num, den }, q: 0, r: 0 }
    }

    /// Steps from row `d` to row `d + 1`.
    #[inline]
    fn advance(&mut self) {
        debug_assert!(0 <= self.s.num && self.s.num <= self.s.den);
        self.r += self.s.num;
        if self.r >= self.s.den {
            self.r -= self.s.den;
            self.q += 1;
        }
    }

    #[inline]
    fn floor(self) -> i64 {
        self.q
    }

    #[inline]
    fn ceil(self) -> i64 {
        self.q + i64::from(self.r != 0)
    }

    /// The start `(2a−1)/(2d+1)` of the shadow of a run starting at column `1 ≤ a ≤ d+1`,
    /// at row `d`: `(2a−1)·d = (a−1)(2d+1) + (d+1−a)`.
    #[inline]
    fn shadow_start(a: i64, d: i64) -> End {
        debug_assert!(1 <= a && a <= d + 1);
        End { s: Slope { num: 2 * a - 1, den: 2 * d + 1 }, q: a - 1, r: d + 1 - a }
    }

    /// The end `(2b+1)/(2d−1)` of the shadow of a run ending at column `0 ≤ b ≤ d+1`, at
    /// row `d`: `(2b+1)·d = b(2d−1) + (b+d)`, and `b + d` is below three times `2d−1`.
    #[inline]
    fn shadow_end(b: i64, d: i64) -> End {
        let den = 2 * d - 1;
        let (mut q, mut r) = (b, b + d);
        while r >= den {
            r -= den;
            q += 1;
        }
        End { s: Slope { num: 2 * b + 1, den }, q, r }
    }
}

/// An interval of slopes that no blocking square has touched yet. Both ends lie in
/// `[0, 1]`: the initial interval is `[0, 1]` and every later one is a piece of it.
#[derive(Clone, Copy, Debug)]
struct Interval {
    lo: End,
    lo_incl: bool,
    hi: End,
    hi_incl: bool,
}

/// Reusable buffers for [`for_each_visible`] and [`for_each_visible_idx`]. Keep one per
/// thread (or per robot) to avoid allocating on every scan.
#[derive(Debug, Default, Clone)]
pub struct FovScratch {
    open: Vec<Interval>,
    next: Vec<Interval>,
    /// Runs `(first, last)` of adjacent blocking columns in the current row, ascending.
    runs: Vec<(i64, i64)>,
    /// Per row `d` of the current call: `(c_vis, c_blk)`, the last column within range and
    /// the last column whose square can still touch a segment that ends within range
    /// (`c_blk ≥ c_vis`). Filled lazily, since most octants end long before the range does.
    rows: Vec<(i64, i64)>,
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
/// stop sight; it is asked only about cells inside the grid (those outside block).
///
/// The same scan as [`for_each_visible_idx`], which is a little faster when the caller can
/// answer on flat indices.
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
    scan(origin, range_cells, geom, |_, c| blocked(c), scratch, |_, c| visit(c));
}

/// Where an octant's cells lie in the flat grid, and how far it reaches inside it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Octant {
    origin_idx: i64,
    /// The scan's origin.
    pub(crate) origin: Cell,
    /// Whether the octant's rows run along the grid's y axis (its columns along x), and the
    /// signs of the row and column steps: the cell at `(d, c)` is
    /// `origin + (minor·c, major·d)` when `swap`, else `origin + (major·d, minor·c)`.
    pub(crate) swap: bool,
    pub(crate) major: i32,
    pub(crate) minor: i32,
    /// Cell step of one row and of one column.
    major_step: (i32, i32),
    minor_step: (i32, i32),
    /// Flat-index step of one row (`d + 1`) and of one column (`c + 1`).
    major_stride: i64,
    minor_stride: i64,
    /// Largest `d` and `c` still inside the grid.
    major_room: i64,
    minor_room: i64,
    /// Smallest and (relative to `d`) largest emitted column: each axis and diagonal cell
    /// lies in two octants and is emitted from one only.
    first_emit: i64,
    diag_emit_gap: i64,
}

impl Octant {
    /// The cell at octant coordinates `(d, c)`, inside the grid. When a caller does not use
    /// it, the compiler drops the arithmetic.
    #[inline]
    pub(crate) fn cell(&self, d: i64, c: i64) -> Cell {
        let (d, c) = (d as i32, c as i32);
        Cell::new(
            self.origin.x + self.major_step.0 * d + self.minor_step.0 * c,
            self.origin.y + self.major_step.1 * d + self.minor_step.1 * c,
        )
    }

    #[inline]
    pub(crate) fn idx(&self, d: i64, c: i64) -> usize {
        debug_assert!(d <= self.major_room && c <= self.minor_room);
        (self.origin_idx + d * self.major_stride + c * self.minor_stride) as usize
    }
}

/// [`for_each_visible`] on flat indices: calls `visit(cell_idx)` once for every visible cell
/// of `geom`, `origin` included. `blocked(cell_idx)` is asked only about cells inside the
/// grid; cells outside block.
///
/// # Complexity
/// `O(V + B + range)`; see the module docs.
pub fn for_each_visible_idx(
    origin: Cell,
    range_cells: f64,
    geom: &GridGeometry,
    blocked: impl Fn(usize) -> bool,
    scratch: &mut FovScratch,
    mut visit: impl FnMut(usize),
) {
    scan(origin, range_cells, geom, |i, _| blocked(i), scratch, |i, _| visit(i));
}

/// The scan behind both entry points: the predicate and the visitor get each cell as a flat
/// index and as a [`Cell`], and use whichever they need.
fn scan(
    origin: Cell,
    range_cells: f64,
    geom: &GridGeometry,
    blocked: impl Fn(usize, Cell) -> bool,
    scratch: &mut FovScratch,
    visit: impl FnMut(usize, Cell),
) {
    scan_with(origin, range_cells, geom, &mut PerCell { blocked, visit }, scratch);
}

/// How a scan reads the grid: which cells block, and what it does with the visible ones.
/// [`PerCell`] asks a predicate and calls a visitor cell by cell (the public entry points);
/// [`crate::belief_bits`] reads whole stretches of a row from bit planes. The scan itself —
/// which columns of which row are examined and which are visible — is the same for all.
pub(crate) trait RowReader {
    /// The origin, which is always visible.
    fn origin(&mut self, idx: usize, cell: Cell);
    /// Whether the cell at octant coordinates `(d, c)`, inside the grid, blocks.
    fn blocks(&self, oct: &Octant, d: i64, c: i64) -> bool;
    /// Row `d`: visits the visible columns `v_lo..=v_hi` and appends the blocking columns
    /// among the examined ones `e_lo..=e_hi` to `runs` with [`push_run`], in ascending
    /// order. All these columns lie inside the grid, and `e_lo ≤ v_lo`, `v_hi ≤ e_hi` when
    /// the visible stretch is not empty.
    fn row(&mut self, oct: &Octant, d: i64, e: (i64, i64), v: (i64, i64), runs: &mut Runs);
}

/// Blocking runs of a row, `(first, last)` columns, ascending.
pub(crate) type Runs = Vec<(i64, i64)>;

/// The cell-by-cell [`RowReader`]: a predicate and a visitor on `(flat index, cell)`.
struct PerCell<B, V> {
    blocked: B,
    visit: V,
}

impl<B: Fn(usize, Cell) -> bool, V: FnMut(usize, Cell)> RowReader for PerCell<B, V> {
    #[inline]
    fn origin(&mut self, idx: usize, cell: Cell) {
        (self.visit)(idx, cell);
    }

    #[inline]
    fn blocks(&self, oct: &Octant, d: i64, c: i64) -> bool {
        (self.blocked)(oct.idx(d, c), oct.cell(d, c))
    }

    #[inline]
    fn row(&mut self, oct: &Octant, d: i64, e: (i64, i64), v: (i64, i64), runs: &mut Runs) {
        let (e_lo, e_hi) = e;
        let (v_lo, v_hi) = v;
        let mut i = oct.origin_idx + d * oct.major_stride + e_lo * oct.minor_stride;
        for c in e_lo..e_hi + 1 {
            let cell = oct.cell(d, c);
            if c >= v_lo && c <= v_hi {
                (self.visit)(i as usize, cell);
            }
            if (self.blocked)(i as usize, cell) {
                push_run(runs, c, c);
            }
            i += oct.minor_stride;
        }
    }
}

/// [`scan`] with any [`RowReader`].
pub(crate) fn scan_with(
    origin: Cell,
    range_cells: f64,
    geom: &GridGeometry,
    reader: &mut impl RowReader,
    scratch: &mut FovScratch,
) {
    if !geom.contains(origin) || range_cells.is_nan() || range_cells < 0.0 {
        return;
    }
    let origin_idx = geom.idx(origin);
    reader.origin(origin_idx, origin);
    // Range on integer offsets: d² + c² ≤ r2, evaluated in f64 exactly as the definition
    // `(|a − b|² as f64) ≤ range²` does. Clamp so the arithmetic stays in i64; the clamped
    // range still covers the whole grid.
    let r = range_cells.min(f64::from(geom.width().max(geom.height())) * 2.0);
    let r2 = r * r;
    let mut max_row = r as i64;
    while max_row > 0 && ((max_row * max_row) as f64) > r2 {
        max_row -= 1;
    }
    while (((max_row + 1) * (max_row + 1)) as f64) <= r2 {
        max_row += 1;
    }
    if max_row == 0 {
        return;
    }
    // Row 0 of the rim: the range itself, and the range + 1 (stepped down to the integer).
    let rb2 = (r + 1.0) * (r + 1.0);
    let mut c_blk0 = r as i64 + 2;
    while ((c_blk0 * c_blk0) as f64) > rb2 {
        c_blk0 -= 1;
    }
    scratch.rows.clear();
    scratch.rows.push((max_row, c_blk0));
    let (w, h) = (i64::from(geom.width()), i64::from(geom.height()));
    let (ox, oy) = (i64::from(origin.x), i64::from(origin.y));
    let room = |pos: i64, sign: i32, len: i64| if sign > 0 { len - 1 - pos } else { pos };
    for &(swap, major, minor) in &OCTANTS {
        let (major_room, minor_room, major_stride, minor_stride) = if swap {
            (room(oy, major, h), room(ox, minor, w), i64::from(major) * w, i64::from(minor))
        } else {
            (room(ox, major, w), room(oy, minor, h), i64::from(major), i64::from(minor) * w)
        };
        let (major_step, minor_step) =
            if swap { ((0, major), (minor, 0)) } else { ((major, 0), (0, minor)) };
        let oct = Octant {
            origin_idx: origin_idx as i64,
            origin,
            swap,
            major,
            minor,
            major_step,
            minor_step,
            major_stride,
            minor_stride,
            major_room,
            minor_room,
            first_emit: i64::from(minor < 0),
            diag_emit_gap: i64::from(swap),
        };
        scan_octant(&oct, max_row.min(major_room), (r2, rb2), reader, scratch);
    }
}

/// Extends `rows` (see [`FovScratch::rows`]) by row `d = rows.len()`, for `r2 = range²` and
/// `rb2 = (range + 1)²`. Both limits shrink as `d` grows, so they are found by stepping
/// down from the previous row's: `O(range)` steps for all rows together and no square root.
/// The tests are on exact integers converted to f64, like the definition's.
#[inline]
fn push_row_limits(rows: &mut Vec<(i64, i64)>, r2: f64, rb2: f64) {
    let d = rows.len() as i64;
    let (mut c_vis, mut c_blk) = rows.last().copied().unwrap_or((-1, -1));
    let d2 = d * d;
    while c_vis >= 0 && ((d2 + c_vis * c_vis) as f64) > r2 {
        c_vis -= 1;
    }
    // Squares whose centre lies beyond range + 1 cannot touch a segment that ends in range.
    while c_blk >= 0 && ((d2 + c_blk * c_blk) as f64) > rb2 {
        c_blk -= 1;
    }
    rows.push((c_vis, c_blk));
}

/// Scans rows `1..=last_row` of one octant, calling `visit` on each visible cell it owns.
fn scan_octant(
    oct: &Octant,
    last_row: i64,
    (r2, rb2): (f64, f64),
    reader: &mut impl RowReader,
    scratch: &mut FovScratch,
) {
    let FovScratch { open, next, runs, rows } = scratch;
    open.clear();
    // The origin's minor-axis neighbour (0, 1) touches only the diagonal ray, at the corner
    // it shares with the origin; a wall there (or the grid edge) hides the whole diagonal.
    let diagonal_open = oct.minor_room >= 1 && !reader.blocks(oct, 0, 1);
    open.push(Interval {
        lo: End::at_row_0(0, 1),
        lo_incl: true,
        hi: End::at_row_0(1, 1),
        hi_incl: diagonal_open,
    });
    for d in 1..last_row + 1 {
        if open.is_empty() {
            break;
        }
        if rows.len() <= d as usize {
            // Rows are filled in order, and every octant starts at row 1.
            push_row_limits(rows, r2, rb2);
        }
        let (c_vis, c_exam_max) = rows[d as usize];
        let c_emit_max = c_vis.min(d - oct.diag_emit_gap).min(oct.minor_room);
        runs.clear();
        let mut last_examined = -1i64;
        for iv in open.iter_mut() {
            iv.lo.advance();
            iv.hi.advance();
            let (lo_floor, lo_ceil) = (iv.lo.floor(), iv.lo.ceil());
            let (hi_floor, hi_ceil) = (iv.hi.floor(), iv.hi.ceil());
            // Columns whose squares can touch the interval's rays, not yet examined. The
            // square just past the diagonal, (d, d+1), touches the diagonal ray.
            let mut e_hi = hi_ceil;
            if iv.hi_incl && iv.hi.s.num == iv.hi.s.den {
                e_hi = e_hi.max(d + 1);
            }
            let e_hi = e_hi.min(c_exam_max);
            let e_lo = lo_floor.max(last_examined + 1);
            // Columns whose centre slope `c / d` lies in the interval.
            let v_lo = if iv.lo_incl { lo_ceil } else { lo_floor + 1 }.max(oct.first_emit);
            let v_hi = if iv.hi_incl { hi_floor } else { hi_ceil - 1 }.min(c_emit_max);
            let in_hi = e_hi.min(oct.minor_room);
            // Three stretches: examined only, examined and visible, examined only. The
            // visible stretch lies inside the examined columns (see the module docs), but a
            // previous interval may have examined its first columns already.
            let v_lo = v_lo.max(e_lo);
            let v_hi = v_hi.min(in_hi);
            // The diagonal ray also grazes the corner of (d, d−1) in its own row.
            let v_hi = if v_hi == d && v_lo <= v_hi && reader.blocks(oct, d, d - 1) {
                v_hi - 1
            } else {
                v_hi
            };
            if e_lo <= in_hi {
                reader.row(oct, d, (e_lo, in_hi), (v_lo, v_hi), runs);
            }
            // Columns beyond the grid edge block, as one run.
            if e_hi > oct.minor_room {
                push_run(runs, e_lo.max(oct.minor_room + 1), e_hi);
            }
            last_examined = last_examined.max(e_hi);
        }
        if !runs.is_empty() {
            subtract_runs(open, next, runs, d);
        }
    }
}

/// Appends the blocking columns `first..=last`, merging with the previous run when adjacent.
#[inline]
pub(crate) fn push_run(runs: &mut Vec<(i64, i64)>, first: i64, last: i64) {
    match runs.last_mut() {
        Some(prev) if prev.1 + 1 >= first => prev.1 = prev.1.max(last),
        _ => runs.push((first, last)),
    }
}

/// Removes the shadows of row `d`'s blocking runs from `open`. A run of columns `a..=b`
/// shadows the closed slope interval `[(2a−1)/(2d+1), (2b+1)/(2d−1)]`, the union of its
/// squares' shadows (adjacent squares' shadows overlap). Both lists are sorted and the
/// shadows' ends increase with their starts, so one merging sweep does it.
fn subtract_runs(open: &mut Vec<Interval>, next: &mut Vec<Interval>, runs: &[(i64, i64)], d: i64) {
    next.clear();
    let mut j = 0;
    for iv in open.iter() {
        // Skip shadows that end before this interval starts; they end before every later
        // interval too.
        while j < runs.len() {
            let bh = Slope { num: 2 * runs[j].1 + 1, den: 2 * d - 1 };
            let ends_before = match bh.cmp(iv.lo.s) {
                Ordering::Less => true,
                Ordering::Equal => !iv.lo_incl,
                Ordering::Greater => false,
            };
            if !ends_before {
                break;
            }
            j += 1;
        }
        let mut piece = Some(*iv);
        for &(a, b) in &runs[j..] {
            let Some(p) = piece else { break };
            let bl = Slope { num: 2 * a - 1, den: 2 * d + 1 };
            let starts_after = match bl.cmp(p.hi.s) {
                Ordering::Greater => true,
                Ordering::Equal => !p.hi_incl,
                Ordering::Less => false,
            };
            if starts_after {
                break;
            }
            // A piece below the shadow needs `bl > p.lo ≥ 0`, so `a ≥ 1`.
            if p.lo.s.cmp(bl) == Ordering::Less {
                next.push(Interval {
                    lo: p.lo,
                    lo_incl: p.lo_incl,
                    hi: End::shadow_start(a, d),
                    hi_incl: false,
                });
            }
            let bh = Slope { num: 2 * b + 1, den: 2 * d - 1 };
            piece = (bh.cmp(p.hi.s) == Ordering::Less).then(|| Interval {
                lo: End::shadow_end(b, d),
                lo_incl: false,
                hi: p.hi,
                hi_incl: p.hi_incl,
            });
        }
        if let Some(p) = piece {
            next.push(p);
        }
    }
    std::mem::swap(open, next);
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

        /// Street-like maps: a few random wall rectangles (long sight lines, straight wall
        /// faces, many runs of blocking cells in a row) on grids up to 64 x 64, with ranges
        /// that are square roots of integers, so lattice points sit exactly on the rim.
        #[test]
        fn shadowcasting_equals_brute_force_on_blocky_maps(
            w in 1u32..64, h in 1u32..64,
            rects in proptest::collection::vec((0u32..64, 0u32..64, 1u32..12, 1u32..12), 0..14),
            ox in 0u32..64, oy in 0u32..64,
            range2 in 0u32..5000, fractional in any::<bool>(),
        ) {
            let mut walls = vec![false; (w * h) as usize];
            for &(x0, y0, rw, rh) in &rects {
                for y in y0..(y0 + rh).min(h) {
                    for x in x0..(x0 + rw).min(w) {
                        walls[(y * w + x) as usize] = true;
                    }
                }
            }
            let origin = Cell::new((ox % w) as i32, (oy % h) as i32);
            let range = f64::from(range2).sqrt() + if fractional { 0.37 } else { 0.0 };
            prop_assert_eq!(visible(w, h, &walls, origin, range), brute(w, h, &walls, origin, range));
        }
    }

    #[test]
    fn index_entry_point_matches_the_cell_one() {
        let (w, h) = (13u32, 9u32);
        let walls: Vec<bool> = (0..w * h).map(|i| i % 7 == 3 || i % 11 == 5).collect();
        let geom = GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap();
        let origin = Cell::new(6, 4);
        let mut by_idx = BTreeSet::new();
        for_each_visible_idx(
            origin,
            9.5,
            &geom,
            |i| walls[i],
            &mut FovScratch::new(),
            |i| {
                assert!(by_idx.insert(geom.cell(i)), "cell {i} visited twice");
            },
        );
        assert!(!walls[geom.idx(origin)]);
        assert_eq!(by_idx, visible(w, h, &walls, origin, 9.5));
        assert_eq!(by_idx, brute(w, h, &walls, origin, 9.5));
    }
}
