//! Fast distance fields for planning: Dijkstra with integer octile costs, from one or several
//! source cells, plus an exact incremental update for cells that became passable.
//!
//! [`crate::paths`] is the exact reference (f64 costs, 1 and √2, matching the MovingAI
//! optimal lengths to 1e-4); this module trades a relative error of at most 5·10⁻⁵ for an
//! order of magnitude in speed, which the simulation needs because every robot computes
//! several fields whenever it picks a target. Moves are the same: 8-connected, no corner
//! cutting. Straight moves cost [`STRAIGHT`] units and diagonal ones [`DIAGONAL`]
//! (99/70 = 1.414286 ≈ √2), so every queue key is an integer.
//!
//! **Queue.** With only two move costs, Dijkstra needs neither a heap nor Dial's ring of
//! buckets: cells are settled in nondecreasing distance, so the keys pushed with a straight
//! move (settled distance + 70) arrive in nondecreasing order, and so do those pushed with a
//! diagonal move. Two FIFO queues, one per move cost, plus a sorted list of seeds (the
//! sources, or the cells an update improved) are therefore each sorted, and the next cell to
//! settle is the smallest of their three fronts. The FIFOs are ring buffers holding only the
//! wavefront, so they stay in cache. Stale entries (a cell pushed again with a smaller key)
//! are skipped when popped; on grids they are rare, since a cell's first key is nearly always
//! its final one. Column tests use a multiply-based remainder instead of a division.
//!
//! **Update.** When cells become passable (beliefs only grow: unknown → free), distances can
//! only shrink. [`DistanceField::add_passable`] seeds the queue with the moves the new cells
//! make possible — moves into and out of them, and the diagonal moves they legalise as a
//! corner — and runs the same search, which only follows improvements. The result is the
//! full computation's exactly (the distances are integers), at a cost proportional to the
//! cells whose distance changes.
//!
//! Paths are read back by descending the field from the target (no parent array), so a field
//! costs 4 bytes per cell, plus the queues.

use crate::grid::{Cell, GridGeometry};

/// Cost of a straight move, in field units.
pub const STRAIGHT: u32 = 70;
/// Cost of a diagonal move, in field units (99/70 ≈ √2).
pub const DIAGONAL: u32 = 99;
/// Field value of a cell not reached.
pub const UNREACHED: u32 = u32::MAX;

/// A queue entry: the key (distance in units) in the high half, the cell index in the low
/// half, so entries order by key first.
type Entry = u64;

#[inline]
fn entry(key: u32, idx: usize) -> Entry {
    (u64::from(key) << 32) | idx as u64
}

/// `n % d` for `n, d < 2³²` without a division, by Lemire, Kaser and Kurz's direct
/// remainder computation ("Faster remainder by direct computation", 2019): with
/// `m = ⌊(2⁶⁴ − 1) / d⌋ + 1` (mod 2⁶⁴), `n % d = ⌊((m · n) mod 2⁶⁴) · d / 2⁶⁴⌋`.
#[derive(Debug, Clone, Copy)]
struct FastMod {
    m: u64,
    d: u64,
}

impl FastMod {
    fn new(d: u32) -> Self {
        Self { m: (u64::MAX / u64::from(d)).wrapping_add(1), d: u64::from(d) }
    }

    #[inline]
    fn rem(self, n: u32) -> u32 {
        let low = self.m.wrapping_mul(u64::from(n));
        ((u128::from(low) * u128::from(self.d)) >> 64) as u32
    }
}

/// A FIFO of entries in a ring buffer of power-of-two size. It holds only the current
/// wavefront, so it stays in cache, where a growing vector would stream through memory.
#[derive(Debug, Clone, Default)]
struct Ring {
    buf: Vec<Entry>,
    head: usize,
    tail: usize,
}

impl Ring {
    fn clear(&mut self) {
        self.head = 0;
        self.tail = 0;
    }

    /// The first entry, or `Entry::MAX` when empty.
    #[inline]
    fn front(&self) -> Entry {
        if self.head == self.tail { Entry::MAX } else { self.buf[self.head & (self.buf.len() - 1)] }
    }

    #[inline]
    fn pop(&mut self) {
        self.head += 1;
    }

    #[inline]
    fn push(&mut self, e: Entry) {
        if self.tail - self.head == self.buf.len() {
            self.grow();
        }
        let mask = self.buf.len() - 1;
        self.buf[self.tail & mask] = e;
        self.tail += 1;
    }

    #[cold]
    fn grow(&mut self) {
        let cap = (2 * self.buf.len()).max(64);
        let mut buf = Vec::with_capacity(cap);
        if !self.buf.is_empty() {
            let mask = self.buf.len() - 1;
            buf.extend((self.head..self.tail).map(|k| self.buf[k & mask]));
        }
        self.tail -= self.head;
        self.head = 0;
        buf.resize(cap, 0);
        self.buf = buf;
    }
}

/// A reusable distance field over one grid.
#[derive(Debug, Clone)]
pub struct DistanceField {
    geom: GridGeometry,
    width_mod: FastMod,
    dist: Vec<u32>,
    touched: Vec<u32>,
    /// Sources of the last [`Self::compute`] and its limit in units (`u32::MAX`: none), so
    /// that an update of a limited field can recompute it.
    sources: Vec<u32>,
    limit_units: u32,
    /// Seeds, sorted by key, and the two FIFO queues (straight, diagonal); see the module
    /// docs.
    seeds: Vec<Entry>,
    straight: Ring,
    diagonal: Ring,
}

impl DistanceField {
    /// An empty field for grids of `geom`'s size.
    pub fn new(geom: &GridGeometry) -> Self {
        Self {
            geom: *geom,
            width_mod: FastMod::new(geom.width()),
            dist: vec![UNREACHED; geom.len()],
            touched: Vec::new(),
            sources: Vec::new(),
            limit_units: u32::MAX,
            seeds: Vec::new(),
            straight: Ring::default(),
            diagonal: Ring::default(),
        }
    }

    /// Computes the field from `sources` (each at distance 0, passable or not) over cells where
    /// `passable` holds. With `max_cells`, the search stops beyond that distance: every cell
    /// within it is exact; cells farther away read as unreached, or as an upper bound (the
    /// cells next to the searched region).
    ///
    /// # Complexity
    /// `O(k)` for the `k` cells reached; only touched cells are reset next time.
    pub fn compute(
        &mut self,
        passable: impl Fn(usize) -> bool,
        sources: &[Cell],
        max_cells: Option<f64>,
    ) {
        // Reset what the last computation touched; when that is a large part of the grid,
        // one sequential fill is cheaper than as many scattered stores.
        if self.touched.len() > self.dist.len() / 8 {
            self.dist.fill(UNREACHED);
        } else {
            for &i in &self.touched {
                self.dist[i as usize] = UNREACHED;
            }
        }
        self.touched.clear();
        self.sources.clear();
        self.seeds.clear();
        // Limits at or beyond `u32::MAX` units cannot cut anything: keys are `u32`.
        self.limit_units = max_cells.map_or(u32::MAX, |m| {
            (m.max(0.0) * f64::from(STRAIGHT)).floor().min(f64::from(u32::MAX)) as u32
        });
        for &s in sources {
            if let Some(i) = self.geom.try_idx(s) {
                self.sources.push(i as u32);
                if self.dist[i] != 0 {
                    self.dist[i] = 0;
                    self.touched.push(i as u32);
                    self.seeds.push(entry(0, i));
                }
            }
        }
        self.search(&passable);
    }

    /// Updates the field after the cells `new_cells` (flat indices) became passable: the
    /// result equals a fresh [`Self::compute`] from the same sources with the new
    /// `passable`, which must differ from the old predicate only on `new_cells` (cells can
    /// only be added; duplicates and cells already passable are harmless). A field computed
    /// with a distance limit is recomputed in full.
    ///
    /// # Complexity
    /// `O(|new_cells| + c + s log s)` for the `c` cells whose distance decreases (each is
    /// settled once and looks at its eight neighbours) and the `s ≤ 9 |new_cells|` seeds
    /// the new cells give, which are sorted.
    pub fn add_passable(&mut self, passable: impl Fn(usize) -> bool, new_cells: &[u32]) {
        if self.limit_units != u32::MAX {
            let sources: Vec<Cell> =
                self.sources.iter().map(|&i| self.geom.cell(i as usize)).collect();
            let limit = f64::from(self.limit_units) / f64::from(STRAIGHT);
            self.compute(passable, &sources, Some(limit));
            return;
        }
        self.seeds.clear();
        for &n in new_cells {
            let n = n as usize;
            if n >= self.dist.len() || !passable(n) {
                continue;
            }
            let nb = self.neighbours(n);
            // Moves into `n` from each reached neighbour: orthogonal ones are legal now that
            // `n` is passable; diagonal ones need both corner cells passable. Moves out of
            // `n` follow when `n` is settled.
            let mut best = self.dist[n];
            for k in 0..8 {
                let Some(u) = nb[k] else { continue };
                let du = self.dist[u];
                if du == UNREACHED {
                    continue;
                }
                let cost = if k < 4 {
                    STRAIGHT
                } else {
                    let (a, b) = DIAGONAL_CORNERS[k - 4];
                    // Corners of the move u → n are n's orthogonal neighbours a and b.
                    match (nb[a], nb[b]) {
                        (Some(ca), Some(cb)) if passable(ca) && passable(cb) => DIAGONAL,
                        _ => continue,
                    }
                };
                best = best.min(du + cost);
            }
            self.improve(n, best);
            // Diagonal moves between a horizontal and a vertical neighbour of `n`, for which
            // `n` is one corner; the other corner is the diagonal neighbour between them.
            for (k, &(a, b)) in DIAGONAL_CORNERS.iter().enumerate() {
                let (Some(h), Some(v), Some(c)) = (nb[a], nb[b], nb[4 + k]) else { continue };
                if !passable(c) {
                    continue;
                }
                // Either end may start the move; the other must be passable to enter it.
                let (dh, dv) = (self.dist[h], self.dist[v]);
                if dh != UNREACHED && passable(v) {
                    self.improve(v, dh + DIAGONAL);
                }
                if dv != UNREACHED && passable(h) {
                    self.improve(h, dv + DIAGONAL);
                }
            }
        }
        self.seeds.sort_unstable();
        self.search(&passable);
    }

    /// Lowers `v`'s distance to `key` when that is an improvement, and seeds it.
    #[inline]
    fn improve(&mut self, v: usize, key: u32) {
        if key < self.dist[v] {
            if self.dist[v] == UNREACHED {
                self.touched.push(v as u32);
            }
            self.dist[v] = key;
            self.seeds.push(entry(key, v));
        }
    }

    /// The eight neighbours of `u` inside the grid, in [`crate::grid::NEIGHBORS_8`] order
    /// (E, S, W, N, SE, SW, NW, NE).
    #[inline]
    fn neighbours(&self, u: usize) -> [Option<usize>; 8] {
        let w = self.geom.width() as usize;
        let x = self.width_mod.rem(u as u32) as usize;
        let (has_w, has_e, has_n, has_s) = (x > 0, x + 1 < w, u >= w, u + w < self.dist.len());
        [
            has_e.then(|| u + 1),
            has_s.then(|| u + w),
            has_w.then(|| u - 1),
            has_n.then(|| u - w),
            (has_e && has_s).then(|| u + w + 1),
            (has_w && has_s).then(|| u + w - 1),
            (has_w && has_n).then(|| u - w - 1),
            (has_e && has_n).then(|| u - w + 1),
        ]
    }

    /// Settles cells in nondecreasing distance from the seeds and the two FIFO queues until
    /// all are empty or the next key exceeds the limit.
    fn search(&mut self, passable: &impl Fn(usize) -> bool) {
        self.straight.clear();
        self.diagonal.clear();
        let w = self.geom.width() as usize;
        let len = self.dist.len();
        let limit = self.limit_units;
        let mut next_seed = 0;
        loop {
            // The smallest front; ties in the order seeds, straight, diagonal.
            let s = self.seeds.get(next_seed).copied().unwrap_or(Entry::MAX);
            let a = self.straight.front();
            let b = self.diagonal.front();
            let e = if s <= a && s <= b {
                if s == Entry::MAX {
                    break;
                }
                next_seed += 1;
                s
            } else if a <= b {
                self.straight.pop();
                a
            } else {
                self.diagonal.pop();
                b
            };
            let d = (e >> 32) as u32;
            let u = (e & 0xFFFF_FFFF) as usize;
            if d > limit {
                break;
            }
            if self.dist[u] != d {
                continue;
            }
            let x = self.width_mod.rem(u as u32) as usize;
            let (has_w, has_e, has_n, has_s) = (x > 0, x + 1 < w, u >= w, u + w < len);
            // Orthogonal moves first; diagonals need both adjacent orthogonals passable.
            let e_ok = has_e && passable(u + 1);
            let w_ok = has_w && passable(u - 1);
            let s_ok = has_s && passable(u + w);
            let n_ok = has_n && passable(u - w);
            let nd = d + STRAIGHT;
            let nd_diag = d + DIAGONAL;
            let dist = &mut self.dist;
            let touched = &mut self.touched;
            let mut relax = |v: usize, nd: u32, queue: &mut Ring| {
                let dv = dist[v];
                if nd < dv {
                    dist[v] = nd;
                    queue.push(entry(nd, v));
                    if dv == UNREACHED {
                        touched.push(v as u32);
                    }
                }
            };
            if e_ok {
                relax(u + 1, nd, &mut self.straight);
            }
            if w_ok {
                relax(u - 1, nd, &mut self.straight);
            }
            if s_ok {
                relax(u + w, nd, &mut self.straight);
            }
            if n_ok {
                relax(u - w, nd, &mut self.straight);
            }
            if e_ok && s_ok && passable(u + w + 1) {
                relax(u + w + 1, nd_diag, &mut self.diagonal);
            }
            if w_ok && s_ok && passable(u + w - 1) {
                relax(u + w - 1, nd_diag, &mut self.diagonal);
            }
            if e_ok && n_ok && passable(u - w + 1) {
                relax(u - w + 1, nd_diag, &mut self.diagonal);
            }
            if w_ok && n_ok && passable(u - w - 1) {
                relax(u - w - 1, nd_diag, &mut self.diagonal);
            }
        }
        self.seeds.clear();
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

/// For the diagonal neighbours in [`crate::grid::NEIGHBORS_8`] order (SE, SW, NW, NE), the
/// positions (in the same order) of the two orthogonal neighbours a move there passes:
/// SE → E, S; SW → W, S; NW → W, N; NE → E, N.
const DIAGONAL_CORNERS: [(usize, usize); 4] = [(0, 1), (2, 1), (2, 3), (0, 3)];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paths::{PathScratch, dijkstra, path_length_cells};
    use proptest::prelude::*;

    /// A random grid: each cell blocked with probability `density` / 100 (xorshift from
    /// `seed`).
    fn random_free(geom: &GridGeometry, seed: u64, density: u64) -> Vec<bool> {
        let mut st = seed | 1;
        (0..geom.len())
            .map(|_| {
                st ^= st << 13;
                st ^= st >> 7;
                st ^= st << 17;
                st % 100 >= density
            })
            .collect()
    }

    proptest! {
        #[test]
        fn close_to_the_exact_field(
            w in 2u32..24, h in 2u32..24, seed in any::<u64>(), density in 0u64..40,
            sx in 0u32..24, sy in 0u32..24, tx in 0u32..24, ty in 0u32..24,
        ) {
            let geom = GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap();
            let free = random_free(&geom, seed, density);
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

    /// Dijkstra over every legal move in integer units, with a binary heap: what the field
    /// must equal unit for unit.
    fn reference_units(
        geom: &GridGeometry,
        free: &[bool],
        sources: &[Cell],
        limit: Option<u32>,
    ) -> Vec<u32> {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        let mut dist = vec![UNREACHED; geom.len()];
        let mut heap = BinaryHeap::new();
        for &s in sources {
            let i = geom.idx(s);
            dist[i] = 0;
            heap.push(Reverse((0u32, i)));
        }
        while let Some(Reverse((d, u))) = heap.pop() {
            if d != dist[u] || limit.is_some_and(|l| d > l) {
                continue;
            }
            let c = geom.cell(u);
            for (k, &(dx, dy)) in crate::grid::NEIGHBORS_8.iter().enumerate() {
                let Some(v) = geom.try_idx(Cell::new(c.x + dx, c.y + dy)) else { continue };
                if !free[v] {
                    continue;
                }
                if k >= 4 {
                    let a = geom.try_idx(Cell::new(c.x + dx, c.y));
                    let b = geom.try_idx(Cell::new(c.x, c.y + dy));
                    if !(a.is_some_and(|a| free[a]) && b.is_some_and(|b| free[b])) {
                        continue;
                    }
                }
                let nd = d + if k < 4 { STRAIGHT } else { DIAGONAL };
                if nd < dist[v] {
                    dist[v] = nd;
                    heap.push(Reverse((nd, v)));
                }
            }
        }
        dist
    }

    proptest! {
        /// The two-queue search gives every cell the distance of a binary-heap Dijkstra, unit
        /// for unit, from passable and impassable sources, with and without a limit.
        #[test]
        fn units_equal_a_binary_heap_dijkstra(
            w in 1u32..40, h in 1u32..40, seed in any::<u64>(), density in 0u64..60,
            sources in proptest::collection::vec((0u32..40, 0u32..40), 1..4),
            limit in proptest::option::of(0u32..3000),
        ) {
            let geom = GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap();
            let free = random_free(&geom, seed, density);
            let sources: Vec<Cell> =
                sources.iter().map(|&(x, y)| Cell::new((x % w) as i32, (y % h) as i32)).collect();
            let want = reference_units(&geom, &free, &sources, limit);
            let mut f = DistanceField::new(&geom);
            f.compute(|i| free[i], &sources, limit.map(|l| f64::from(l) / f64::from(STRAIGHT)));
            for (i, &units) in want.iter().enumerate() {
                // Beyond the limit the field may hold upper bounds; within it, exact values.
                if limit.is_none_or(|l| units <= l) {
                    prop_assert_eq!(f.units(i), units, "cell {}", i);
                }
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

    #[test]
    fn fast_remainder_matches_the_division() {
        for d in [1u32, 2, 3, 7, 600, 601, 65_535, 65_536, 1 << 31, u32::MAX - 1, u32::MAX] {
            let m = FastMod::new(d);
            for n in [0u32, 1, d - 1, d, d.wrapping_add(1), 12_345_678, u32::MAX - 1, u32::MAX] {
                assert_eq!(m.rem(n), n % d, "{n} % {d}");
            }
        }
    }

    /// A grid from ASCII rows: `#` blocked, anything else passable.
    fn ascii(rows: &[&str]) -> (GridGeometry, Vec<bool>) {
        let geom =
            GridGeometry::new(rows[0].len() as u32, rows.len() as u32, 1.0, [0.0, 0.0]).unwrap();
        (geom, rows.iter().flat_map(|r| r.bytes().map(|b| b != b'#')).collect())
    }

    #[test]
    fn a_new_cell_can_open_a_diagonal_between_old_cells() {
        // From S, the cell T is 2 straight moves away (through the free cell below S); the
        // diagonal S → T is barred by the wall right of S. Opening that wall makes the
        // diagonal legal: T drops from 140 to 99, a move that touches neither end of it.
        let (geom, mut free) = ascii(&["S#", ".T"]);
        let mut f = DistanceField::new(&geom);
        f.compute(|i| free[i], &[Cell::new(0, 0)], None);
        assert_eq!(f.units(3), 2 * STRAIGHT);
        free[1] = true;
        f.add_passable(|i| free[i], &[1]);
        assert_eq!(f.units(3), DIAGONAL);
        assert_eq!(f.units(1), STRAIGHT);
    }

    #[test]
    fn updating_a_limited_field_recomputes_it() {
        let (geom, mut free) = ascii(&["..#...."]);
        let mut f = DistanceField::new(&geom);
        f.compute(|i| free[i], &[Cell::new(0, 0)], Some(4.0));
        assert!(f.cells(3).is_infinite());
        free[2] = true;
        f.add_passable(|i| free[i], &[2]);
        assert_eq!(f.cells(4), 4.0);
        assert!(f.cells(6).is_infinite(), "the limit still holds");
    }

    proptest! {
        /// Random grids that grow by random cells and patches: after every step the updated
        /// field equals a fresh computation, unit for unit, and reaches the same cells.
        #[test]
        fn add_passable_equals_recomputation(
            w in 1u32..20, h in 1u32..20, seed in any::<u64>(), density in 20u64..80,
            sources in proptest::collection::vec((0u32..20, 0u32..20), 1..4),
            steps in proptest::collection::vec(
                (proptest::collection::vec((0u32..20, 0u32..20), 0..6), 0u32..4), 1..6),
        ) {
            let geom = GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap();
            let mut free = random_free(&geom, seed, density);
            let sources: Vec<Cell> =
                sources.iter().map(|&(x, y)| Cell::new((x % w) as i32, (y % h) as i32)).collect();
            let mut f = DistanceField::new(&geom);
            f.compute(|i| free[i], &sources, None);
            let mut fresh = DistanceField::new(&geom);
            for (cells, patch) in steps {
                // Each listed cell opens with a square patch of side `patch` around it;
                // cells already free are listed too, and some twice.
                let mut new_cells = Vec::new();
                for (x, y) in cells {
                    let (x, y) = ((x % w) as i32, (y % h) as i32);
                    for dy in 0..=patch as i32 {
                        for dx in 0..=patch as i32 {
                            if let Some(i) = geom.try_idx(Cell::new(x + dx, y + dy)) {
                                free[i] = true;
                                new_cells.push(i as u32);
                            }
                        }
                    }
                }
                f.add_passable(|i| free[i], &new_cells);
                fresh.compute(|i| free[i], &sources, None);
                for i in 0..geom.len() {
                    prop_assert_eq!(f.units(i), fresh.units(i), "cell {}", i);
                }
                let mut a: Vec<usize> = f.reached().collect();
                let mut b: Vec<usize> = fresh.reached().collect();
                a.sort_unstable();
                b.sort_unstable();
                prop_assert_eq!(a, b);
            }
        }
    }
}
