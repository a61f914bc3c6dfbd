//! Shortest paths on a grid: a Dijkstra distance field from one source and A* between two
//! cells.
//!
//! Moves are 8-connected with octile costs (1 straight, √2 diagonal) and **no corner
//! cutting**: a diagonal move needs both orthogonal neighbours passable. Which cells are
//! passable is the caller's choice (believed free for planning, truly free for analysis),
//! given as a predicate on flat indices. Lengths are in cells; multiply by the resolution
//! for metres. These are the conventions of the MovingAI benchmarks, whose optimal
//! scenario lengths the tests reproduce.
//!
//! Both searches keep their buffers in a reusable [`PathScratch`] and reset only what they
//! touched, so repeated searches on a large map allocate nothing and cost `O(k log k)` in
//! the `k` cells they settle, not `O(map)`.

use crate::grid::{Cell, GridGeometry, NEIGHBORS_8};
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::f64::consts::SQRT_2;

/// Distance value of a cell the search did not reach.
pub const UNREACHED: f64 = f64::INFINITY;

/// Reusable search state, sized to one grid. Create once per grid and thread.
#[derive(Debug, Clone)]
pub struct PathScratch {
    dist: Vec<f64>,
    parent: Vec<u32>,
    closed: Vec<bool>,
    touched: Vec<u32>,
    heap: BinaryHeap<Reverse<(u64, u32)>>,
}

const NO_PARENT: u32 = u32::MAX;

impl PathScratch {
    /// Buffers for grids of `geom`'s size.
    pub fn new(geom: &GridGeometry) -> Self {
        Self {
            dist: vec![UNREACHED; geom.len()],
            parent: vec![NO_PARENT; geom.len()],
            closed: vec![false; geom.len()],
            touched: Vec::new(),
            heap: BinaryHeap::new(),
        }
    }

    fn reset(&mut self) {
        for &i in &self.touched {
            self.dist[i as usize] = UNREACHED;
            self.parent[i as usize] = NO_PARENT;
            self.closed[i as usize] = false;
        }
        self.touched.clear();
        self.heap.clear();
    }

    /// Distance (cells) of the last search's source to `idx`, or [`UNREACHED`].
    ///
    /// After [`dijkstra`] this is exact for every settled cell; cells beyond a distance
    /// limit read as [`UNREACHED`] or as an upper bound, see [`dijkstra`].
    #[inline]
    pub fn dist(&self, idx: usize) -> f64 {
        self.dist[idx]
    }

    /// Cells the last search reached, in the order it first reached them.
    pub fn reached(&self) -> impl Iterator<Item = usize> + '_ {
        self.touched.iter().map(|&i| i as usize)
    }

    /// The path from the last search's source to `target`, source first, appended to `out`
    /// (which is cleared first). Empty if `target` was not reached.
    pub fn path_to(&self, geom: &GridGeometry, target: usize, out: &mut Vec<Cell>) {
        out.clear();
        if self.dist[target] == UNREACHED {
            return;
        }
        let mut i = target as u32;
        loop {
            out.push(geom.cell(i as usize));
            let p = self.parent[i as usize];
            if p == NO_PARENT {
                break;
            }
            i = p;
        }
        out.reverse();
    }

    #[inline]
    fn relax(&mut self, from: u32, to: usize, nd: f64, h: f64) {
        if nd < self.dist[to] {
            if self.dist[to] == UNREACHED {
                self.touched.push(to as u32);
            }
            self.dist[to] = nd;
            self.parent[to] = from;
            // Non-negative floats order like their bit patterns.
            self.heap.push(Reverse(((nd + h).to_bits(), to as u32)));
        }
    }
}

/// Calls `f(neighbour_idx, step_cost)` for each legal 8-connected move out of `idx`.
#[inline]
fn for_each_move(
    geom: &GridGeometry,
    idx: usize,
    passable: &impl Fn(usize) -> bool,
    mut f: impl FnMut(usize, f64),
) {
    let c = geom.cell(idx);
    let w = geom.width() as i32;
    let mut open = [false; 4];
    for (k, &(dx, dy)) in NEIGHBORS_8.iter().enumerate() {
        let n = Cell::new(c.x + dx, c.y + dy);
        if !geom.contains(n) {
            continue;
        }
        let ni = (idx as i64 + i64::from(dy * w + dx)) as usize;
        if k < 4 {
            if passable(ni) {
                open[k] = true;
                f(ni, 1.0);
            }
        } else {
            // Diagonal k joins orthogonals: (1,1)→E,S; (-1,1)→W,S; (-1,-1)→W,N; (1,-1)→E,N.
            let (a, b) = match k {
                4 => (0, 1),
                5 => (2, 1),
                6 => (2, 3),
                _ => (0, 3),
            };
            if open[a] && open[b] && passable(ni) {
                f(ni, SQRT_2);
            }
        }
    }
}

/// Dijkstra distance field from `source` over cells where `passable` holds, 8-connected,
/// octile costs, no corner cutting. Results are read from `scratch` ([`PathScratch::dist`],
/// [`PathScratch::path_to`]). `source` itself is always reached, passable or not.
///
/// With `max_dist_cells`, cells farther than the limit are not settled (their `dist` is
/// [`UNREACHED`] or an upper bound); every cell within the limit is exact.
///
/// # Complexity
/// `O(k log k)` for the `k` cells settled; reset cost is `O(k)` too.
pub fn dijkstra(
    geom: &GridGeometry,
    passable: impl Fn(usize) -> bool,
    source: Cell,
    max_dist_cells: Option<f64>,
    scratch: &mut PathScratch,
) {
    scratch.reset();
    let Some(s) = geom.try_idx(source) else { return };
    let limit = max_dist_cells.unwrap_or(f64::INFINITY);
    scratch.dist[s] = 0.0;
    scratch.touched.push(s as u32);
    scratch.heap.push(Reverse((0f64.to_bits(), s as u32)));
    while let Some(Reverse((key, u))) = scratch.heap.pop() {
        let u_idx = u as usize;
        let du = f64::from_bits(key);
        if scratch.closed[u_idx] || du > scratch.dist[u_idx] {
            continue;
        }
        if du > limit {
            break;
        }
        scratch.closed[u_idx] = true;
        for_each_move(geom, u_idx, &passable, |v, cost| {
            if !scratch.closed[v] {
                scratch.relax(u, v, du + cost, 0.0);
            }
        });
    }
}

/// A* from `start` to `goal` with the octile heuristic (consistent, so the first time the
/// goal is popped its distance is optimal). Returns the path length in cells and writes the
/// path, `start` first and `goal` last, into `path`; `None` (and an empty path) when `goal`
/// is unreachable or either end is outside the grid.
///
/// # Complexity
/// `O(k log k)` for the `k` cells expanded, at worst the whole passable component.
pub fn astar(
    geom: &GridGeometry,
    passable: impl Fn(usize) -> bool,
    start: Cell,
    goal: Cell,
    scratch: &mut PathScratch,
    path: &mut Vec<Cell>,
) -> Option<f64> {
    scratch.reset();
    path.clear();
    let (s, g) = (geom.try_idx(start)?, geom.try_idx(goal)?);
    if s != g && !passable(g) {
        return None;
    }
    scratch.dist[s] = 0.0;
    scratch.touched.push(s as u32);
    scratch.heap.push(Reverse((start.octile_cells(goal).to_bits(), s as u32)));
    while let Some(Reverse((_, u))) = scratch.heap.pop() {
        let u_idx = u as usize;
        if scratch.closed[u_idx] {
            continue;
        }
        if u_idx == g {
            scratch.path_to(geom, g, path);
            return Some(scratch.dist[g]);
        }
        scratch.closed[u_idx] = true;
        let du = scratch.dist[u_idx];
        for_each_move(geom, u_idx, &passable, |v, cost| {
            if !scratch.closed[v] {
                let h = geom.cell(v).octile_cells(goal);
                scratch.relax(u, v, du + cost, h);
            }
        });
    }
    None
}

/// Length in cells of a path given as consecutive 8-connected cells.
pub fn path_length_cells(path: &[Cell]) -> f64 {
    path.windows(2).map(|w| if w[0].x != w[1].x && w[0].y != w[1].y { SQRT_2 } else { 1.0 }).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn grid(rows: &[&str]) -> (GridGeometry, Vec<bool>) {
        let h = rows.len() as u32;
        let w = rows[0].len() as u32;
        let geom = GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap();
        let free = rows.iter().flat_map(|r| r.bytes().map(|b| b == b'.')).collect();
        (geom, free)
    }

    #[test]
    fn no_corner_cutting() {
        let (geom, free) = grid(&["..", "#."]);
        let mut s = PathScratch::new(&geom);
        let mut path = Vec::new();
        // (0,0) -> (1,1) may not cut past the wall at (0,1): 2 straight moves.
        let len = astar(&geom, |i| free[i], Cell::new(0, 0), Cell::new(1, 1), &mut s, &mut path);
        assert_eq!(len, Some(2.0));
        assert_eq!(path, vec![Cell::new(0, 0), Cell::new(1, 0), Cell::new(1, 1)]);
        let (geom, free) = grid(&["..", ".."]);
        let len = astar(&geom, |i| free[i], Cell::new(0, 0), Cell::new(1, 1), &mut s, &mut path);
        assert_eq!(len, Some(SQRT_2));
    }

    #[test]
    fn unreachable_goal() {
        let (geom, free) = grid(&[".#.", ".#.", ".#."]);
        let mut s = PathScratch::new(&geom);
        let mut path = Vec::new();
        assert_eq!(
            astar(&geom, |i| free[i], Cell::new(0, 0), Cell::new(2, 2), &mut s, &mut path),
            None
        );
        assert!(path.is_empty());
        dijkstra(&geom, |i| free[i], Cell::new(0, 0), None, &mut s);
        assert_eq!(s.dist(geom.idx(Cell::new(2, 2))), UNREACHED);
        assert_eq!(s.dist(geom.idx(Cell::new(0, 2))), 2.0);
    }

    #[test]
    fn distance_limit_keeps_near_cells_exact() {
        let (geom, free) = grid(&["........", "........"]);
        let mut s = PathScratch::new(&geom);
        dijkstra(&geom, |i| free[i], Cell::new(0, 0), Some(3.0), &mut s);
        assert_eq!(s.dist(geom.idx(Cell::new(3, 0))), 3.0);
        assert!(s.dist(geom.idx(Cell::new(7, 0))) >= 7.0);
    }

    proptest! {
        #[test]
        fn dijkstra_equals_astar(
            w in 2u32..20, h in 2u32..20, seed in any::<u64>(), density in 0u64..45,
            sx in 0u32..20, sy in 0u32..20, gx in 0u32..20, gy in 0u32..20,
        ) {
            let geom = GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap();
            let mut st = seed | 1;
            let free: Vec<bool> = (0..geom.len()).map(|_| {
                st ^= st << 13; st ^= st >> 7; st ^= st << 17;
                st % 100 >= density
            }).collect();
            let start = Cell::new((sx % w) as i32, (sy % h) as i32);
            let goal = Cell::new((gx % w) as i32, (gy % h) as i32);
            let pass = |i: usize| free[i];
            let mut s = PathScratch::new(&geom);
            dijkstra(&geom, pass, start, None, &mut s);
            let want = s.dist(geom.idx(goal));
            let mut path = Vec::new();
            let got = astar(&geom, pass, start, goal, &mut s, &mut path);
            if start == goal {
                prop_assert_eq!(got, Some(0.0));
            } else if want == UNREACHED {
                prop_assert_eq!(got, None);
            } else {
                let got = got.unwrap();
                prop_assert!((got - want).abs() < 1e-9, "astar {got} dijkstra {want}");
                prop_assert!((path_length_cells(&path) - got).abs() < 1e-9);
                prop_assert_eq!(path.first(), Some(&start));
                prop_assert_eq!(path.last(), Some(&goal));
            }
        }
    }
}
