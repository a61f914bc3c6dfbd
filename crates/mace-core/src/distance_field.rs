//! Fast distance fields for planning: Dijkstra with integer octile costs on a bucket queue
//! (Dial's algorithm), from one or several source cells.
//!
//! [`crate::paths`] is the exact reference (f64 costs, 1 and √2, matching the MovingAI
//! optimal lengths to 1e-4); this module trades a relative error of at most 5·10⁻⁵ for an
//! order of magnitude in speed, which the simulation needs because every robot computes
//! several fields whenever it picks a target. Moves are the same: 8-connected, no corner
//! cutting. Straight moves cost [`STRAIGHT`] units and diagonal ones [`DIAGONAL`]
//! (99/70 = 1.414286 ≈ √2), so every queue key is an integer and the queue is a ring of
//! `DIAGONAL + 1` buckets.
//!
//! Paths are read back by descending the field from the target (no parent array), so a field
//! costs 4 bytes per cell.

use crate::grid::{Cell, GridGeometry};

/// Cost of a straight move, in field units.
pub const STRAIGHT: u32 = 70;
/// Cost of a diagonal move, in field units (99/70 ≈ √2).
pub const DIAGONAL: u32 = 99;
/// Field value of a cell not reached.
pub const UNREACHED: u32 = u32::MAX;
const N_BUCKETS: usize = DIAGONAL as usize + 1;

/// A reusable distance field over one grid.
#[derive(Debug, Clone)]
pub struct DistanceField {
    geom: GridGeometry,
    dist: Vec<u32>,
    touched: Vec<u32>,
    buckets: Vec<Vec<u32>>,
}

impl DistanceField {
    /// An empty field for grids of `geom`'s size.
    pub fn new(geom: &GridGeometry) -> Self {
        Self {
            geom: *geom,
            dist: vec![UNREACHED; geom.len()],
            touched: Vec::new(),
            buckets: vec![Vec::new(); N_BUCKETS],
        }
    }

    /// Computes the field from `sources` (each at distance 0, passable or not) over cells where
    /// `passable` holds. With `max_cells`, the search stops beyond that distance: cells
    /// farther away read as unreached, every cell within it is exact.
    ///
    /// # Complexity
    /// `O(k + D)` for the `k` cells reached and the largest distance `D` in units
    /// (the bucket ring is scanned once); only touched cells are reset next time.
    pub fn compute(
        &mut self,
        passable: impl Fn(usize) -> bool,
        sources: &[Cell],
        max_cells: Option<f64>,
    ) {
        for &i in &self.touched {
            self.dist[i as usize] = UNREACHED;
        }
        self.touched.clear();
        for b in &mut self.buckets {
            b.clear();
        }
        let limit =
            max_cells.map_or(u64::MAX, |m| (m.max(0.0) * f64::from(STRAIGHT)).floor() as u64);
        let mut pending = 0usize;
        for &s in sources {
            if let Some(i) = self.geom.try_idx(s)
                && self.dist[i] != 0
            {
                self.dist[i] = 0;
                self.touched.push(i as u32);
                self.buckets[0].push(i as u32);
                pending += 1;
            }
        }
        let w = self.geom.width() as usize;
        let h = self.geom.height() as usize;
        let mut d: u32 = 0;
        while pending > 0 {
            if u64::from(d) > limit {
                break;
            }
            let b = d as usize % N_BUCKETS;
            while let Some(u) = self.buckets[b].pop() {
                pending -= 1;
                let u = u as usize;
                if self.dist[u] != d {
                    continue;
                }
                let (x, y) = (u % w, u / w);
                let (has_w, has_e, has_n, has_s) = (x > 0, x + 1 < w, y > 0, y + 1 < h);
                // Orthogonal moves first; diagonals need both adjacent orthogonals passable.
                let e = has_e && passable(u + 1);
                let wst = has_w && passable(u - 1);
                let s = has_s && passable(u + w);
                let n = has_n && passable(u - w);
                let nd = d + STRAIGHT;
                let nd_diag = d + DIAGONAL;
                let mut relax = |v: usize, nd: u32, pending: &mut usize| {
                    if nd < self.dist[v] {
                        if self.dist[v] == UNREACHED {
                            self.touched.push(v as u32);
                        }
                        self.dist[v] = nd;
                        self.buckets[nd as usize % N_BUCKETS].push(v as u32);
                        *pending += 1;
                    }
                };
                if e {
                    relax(u + 1, nd, &mut pending);
                }
                if wst {
                    relax(u - 1, nd, &mut pending);
                }
                if s {
                    relax(u + w, nd, &mut pending);
                }
                if n {
                    relax(u - w, nd, &mut pending);
                }
                if e && s && passable(u + w + 1) {
                    relax(u + w + 1, nd_diag, &mut pending);
                }
                if wst && s && passable(u + w - 1) {
                    relax(u + w - 1, nd_diag, &mut pending);
                }
                if e && n && passable(u - w + 1) {
                    relax(u - w + 1, nd_diag, &mut pending);
                }
                if wst && n && passable(u - w - 1) {
                    relax(u - w - 1, nd_diag, &mut pending);
                }
            }
            d += 1;
        }
    }

    /// Distance in field units, or [`UNREACHED`].
    #[inline]
    pub fn units(&self, idx: usize) -> u32 {
        self.dist[idx]
    }

    /// Distance in cells, or `f64::INFINITY` when unreached.
    #[inline]
    pub fn cells(&self, idx: usize) -> f64 {
        match self.dist[idx] {
            UNREACHED => f64::INFINITY,
            u => f64::from(u) / f64::from(STRAIGHT),
        }
    }

    /// Distance in cells to `cell`, or `f64::INFINITY` when unreached or outside the grid.
    #[inline]
    pub fn cells_at(&self, cell: Cell) -> f64 {
        self.geom.try_idx(cell).map_or(f64::INFINITY, |i| self.cells(i))
    }

    /// Cells reached by the last computation.
    pub fn reached(&self) -> impl Iterator<Item = usize> + '_ {
        self.touched.iter().map(|&i| i as usize)
    }

    /// A shortest path from the nearest source to `target`, **source first**, into `out`
    /// (cleared first); empty when `target` is unreached. `passable` must be the predicate
    /// the field was computed with.
    ///
    /// # Complexity
    /// `O(path length)`: each step looks at eight neighbours for one whose distance plus the
    /// move cost equals the current distance (ties: the first in E, S, W, N, diagonal order).
    pub fn path_to(&self, passable: impl Fn(usize) -> bool, target: Cell, out: &mut Vec<Cell>) {
        out.clear();
        let Some(mut u) = self.geom.try_idx(target) else { return };
        if self.dist[u] == UNREACHED {
            return;
        }
        out.push(target);
        while self.dist[u] != 0 {
            let c = self.geom.cell(u);
            let mut next = None;
            for (k, &(dx, dy)) in crate::grid::NEIGHBORS_8.iter().enumerate() {
                let nc = Cell::new(c.x + dx, c.y + dy);
                let Some(v) = self.geom.try_idx(nc) else { continue };
                let cost = if k < 4 { STRAIGHT } else { DIAGONAL };
                if self.dist[v] == UNREACHED || self.dist[v] + cost != self.dist[u] {
                    continue;
                }
                if k >= 4 {
                    // The move v → u is diagonal: both orthogonal cells must be passable.
                    let a = self.geom.idx(Cell::new(c.x + dx, c.y));
                    let b = self.geom.idx(Cell::new(c.x, c.y + dy));
                    if !(passable(a) && passable(b)) {
                        continue;
                    }
                }
                next = Some(v);
                break;
            }
            match next {
                Some(v) => {
                    u = v;
                    out.push(self.geom.cell(u));
                }
                None => {
                    // Only possible if `passable` differs from the one used to compute.
                    out.clear();
                    return;
                }
            }
        }
        out.reverse();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paths::{PathScratch, dijkstra, path_length_cells};
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn close_to_the_exact_field(
            w in 2u32..24, h in 2u32..24, seed in any::<u64>(), density in 0u64..40,
            sx in 0u32..24, sy in 0u32..24, tx in 0u32..24, ty in 0u32..24,
        ) {
            let geom = GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap();
            let mut st = seed | 1;
            let free: Vec<bool> = (0..geom.len()).map(|_| {
                st ^= st << 13; st ^= st >> 7; st ^= st << 17;
                st % 100 >= density
            }).collect();
            let src = Cell::new((sx % w) as i32, (sy % h) as i32);
            let pass = |i: usize| free[i];
            let mut exact = PathScratch::new(&geom);
            dijkstra(&geom, pass, src, None, &mut exact);
            let mut f = DistanceField::new(&geom);
            // Compute twice to exercise the reset.
            f.compute(pass, &[Cell::new(0, 0)], None);
            f.compute(pass, &[src], None);
            for i in 0..geom.len() {
                let e = exact.dist(i);
                let a = f.cells(i);
                if e.is_infinite() {
                    prop_assert!(a.is_infinite());
                } else {
                    prop_assert!((a - e).abs() <= 6e-5 * e + 1e-12, "cell {i}: {a} vs {e}");
                }
            }
            let target = Cell::new((tx % w) as i32, (ty % h) as i32);
            let mut path = Vec::new();
            f.path_to(pass, target, &mut path);
            if f.cells_at(target).is_finite() {
                prop_assert_eq!(path.first(), Some(&src));
                prop_assert_eq!(path.last(), Some(&target));
                prop_assert!((path_length_cells(&path) - exact.dist(geom.idx(target))).abs() < 6e-5 * path.len() as f64 + 1e-9);
                for win in path.windows(2) {
                    let (a, b) = (win[0], win[1]);
                    prop_assert!((a.x - b.x).abs() <= 1 && (a.y - b.y).abs() <= 1);
                    if a.x != b.x && a.y != b.y {
                        prop_assert!(free[geom.idx(Cell::new(a.x, b.y))] && free[geom.idx(Cell::new(b.x, a.y))]);
                    }
                }
            } else {
                prop_assert!(path.is_empty());
            }
        }
    }

    #[test]
    fn multi_source_and_limit() {
        let geom = GridGeometry::new(10, 1, 1.0, [0.0, 0.0]).unwrap();
        let mut f = DistanceField::new(&geom);
        f.compute(|_| true, &[Cell::new(0, 0), Cell::new(9, 0)], None);
        assert_eq!(f.cells(4), 4.0);
        assert_eq!(f.cells(6), 3.0);
        f.compute(|_| true, &[Cell::new(0, 0)], Some(3.0));
        assert_eq!(f.cells(3), 3.0);
        assert!(f.cells(5).is_infinite());
    }
}
