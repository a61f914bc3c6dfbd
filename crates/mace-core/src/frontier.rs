//! Frontiers: believed-free cells with at least one unknown 4-neighbour, kept up to date
//! incrementally as the belief changes, and grouped into frontiers with representatives.
//!
//! [`FrontierTracker`] holds the set of frontier cells. The belief only ever changes from
//! unknown to known, and such a change can alter the frontier status of the changed cell and
//! its four neighbours only, so the tracker is updated in `O(1)` per changed cell and never
//! rescans the map. [`extract_frontiers`] then groups the current frontier cells (8-connected),
//! drops small groups, splits long ones and picks each group's representative, in
//! `O(F log F)` for `F` frontier cells.

use crate::grid::{Belief, BeliefGrid, Cell, GridGeometry, NEIGHBORS_4, NEIGHBORS_8};

const NOT_IN_SET: u32 = u32::MAX;

/// The set of frontier cells of one belief, maintained incrementally.
#[derive(Debug, Clone)]
pub struct FrontierTracker {
    /// Position of each cell in `cells`, or `NOT_IN_SET`.
    slot: Vec<u32>,
    /// Frontier cell indices, in no particular order (swap-remove).
    cells: Vec<u32>,
    /// One bit per cell, set for frontier cells, so that they can be listed in ascending
    /// order without a sort ([`Self::cells_ascending`]).
    bits: Vec<u64>,
}

impl FrontierTracker {
    /// An empty tracker for grids of `geom`'s size (an all-unknown belief has no frontier).
    pub fn new(geom: &GridGeometry) -> Self {
        Self {
            slot: vec![NOT_IN_SET; geom.len()],
            cells: Vec::new(),
            bits: vec![0; geom.len().div_ceil(64)],
        }
    }

    /// A tracker initialised from a whole belief. `O(map)`; use once, then [`Self::on_change`].
    pub fn from_belief(belief: &BeliefGrid) -> Self {
        let mut t = Self::new(belief.geometry());
        for i in 0..belief.len() {
            t.refresh(belief, i);
        }
        t
    }

    /// Whether a cell is a frontier cell.
    #[inline]
    pub fn is_frontier(&self, cell_idx: usize) -> bool {
        self.slot[cell_idx] != NOT_IN_SET
    }

    /// Number of frontier cells.
    #[inline]
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether there is no frontier cell at all.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// The frontier cells, in unspecified (but deterministic) order.
    pub fn cells(&self) -> &[u32] {
        &self.cells
    }

    /// The frontier cells in ascending index order, into `out` (cleared first).
    ///
    /// # Complexity
    /// `O(min(F log F, map / 64 + F))` for the `F` frontier cells: a scan of the bits when
    /// that is cheaper than sorting the cells, a sort otherwise.
    pub fn cells_ascending(&self, out: &mut Vec<u32>) {
        out.clear();
        if self.bits.len() <= 16 * self.cells.len() {
            for (k, &word) in self.bits.iter().enumerate() {
                let mut m = word;
                while m != 0 {
                    out.push((k * 64) as u32 + m.trailing_zeros());
                    m &= m - 1;
                }
            }
        } else {
            out.extend_from_slice(&self.cells);
            out.sort_unstable();
        }
    }

    /// Must be called after cell `cell_idx` of `belief` went from unknown to known.
    ///
    /// # Complexity
    /// `O(1)`: rechecks the cell and its four neighbours.
    pub fn on_change(&mut self, belief: &BeliefGrid, cell_idx: usize) {
        let geom = *belief.geometry();
        self.refresh(belief, cell_idx);
        let c = geom.cell(cell_idx);
        for (dx, dy) in NEIGHBORS_4 {
            if let Some(n) = geom.try_idx(Cell::new(c.x + dx, c.y + dy)) {
                self.refresh(belief, n);
            }
        }
    }

    fn refresh(&mut self, belief: &BeliefGrid, i: usize) {
        let want = is_frontier_cell(belief, i);
        let have = self.slot[i] != NOT_IN_SET;
        if want && !have {
            self.slot[i] = self.cells.len() as u32;
            self.cells.push(i as u32);
            self.bits[i / 64] |= 1 << (i % 64);
        } else if !want && have {
            self.bits[i / 64] &= !(1 << (i % 64));
            let s = self.slot[i] as usize;
            self.cells.swap_remove(s);
            if let Some(&moved) = self.cells.get(s) {
                self.slot[moved as usize] = s as u32;
            }
            self.slot[i] = NOT_IN_SET;
        }
    }
}

/// Whether cell `i` is believed free and has an unknown 4-neighbour (cells outside the map
/// are not unknown: the map edge is not a frontier).
pub fn is_frontier_cell(belief: &BeliefGrid, i: usize) -> bool {
    if belief.at(i) != Belief::Free {
        return false;
    }
    let geom = belief.geometry();
    let c = geom.cell(i);
    NEIGHBORS_4
        .iter()
        .any(|&(dx, dy)| belief.get(Cell::new(c.x + dx, c.y + dy)) == Some(Belief::Unknown))
}

/// How frontier cells are grouped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrontierParams {
    /// Groups with fewer cells are dropped (noise).
    pub min_cells: usize,
    /// Groups whose bounding box has a larger side (cells) are split into pieces no larger.
    pub max_extent_cells: f64,
}

/// One frontier: a group of 8-connected frontier cells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frontier {
    /// The group's free cell closest to the group's centroid (ties: lowest index).
    pub rep: Cell,
    /// Number of frontier cells in the group.
    pub size: u32,
    /// Mean of the group's cell coordinates (cells, not metres).
    pub centroid: [f64; 2],
}

/// Reusable buffers for [`extract_frontiers`].
#[derive(Debug, Clone, Default)]
pub struct FrontierScratch {
    sorted: Vec<u32>,
    seen: Vec<u32>,
    stamp: u32,
    queue: Vec<u32>,
    layer: Vec<u32>,
}

/// Groups the tracker's frontier cells into frontiers, appended to `out` (cleared first) in a
/// deterministic order (by the lowest cell index of each group).
///
/// Groups are 8-connected components of frontier cells, where a diagonal step counts only
/// when both orthogonal cells are believed free — the movement rule. Without it a group can
/// straddle a diagonal wall joint, and its representative may lie on the side the robot
/// cannot reach while the rest of the group is next to it. A group with fewer than
/// `params.min_cells` cells is dropped. A group whose bounding box is wider or taller than
/// `params.max_extent_cells` is split into `k = ⌈extent / max⌉` pieces of consecutive
/// breadth-first layers from its lowest-index cell (which follows the frontier's curve), each
/// piece again subject to `min_cells`.
///
/// # Complexity
/// `O(F log F)` for `F` frontier cells (the sort that fixes the order); no map-sized work.
pub fn extract_frontiers(
    belief: &BeliefGrid,
    tracker: &FrontierTracker,
    params: &FrontierParams,
    scratch: &mut FrontierScratch,
    out: &mut Vec<Frontier>,
) {
    out.clear();
    let geom = belief.geometry();
    if scratch.seen.len() != geom.len() {
        scratch.seen = vec![0; geom.len()];
        scratch.stamp = 0;
    }
    scratch.stamp = scratch.stamp.wrapping_add(1);
    if scratch.stamp == 0 {
        scratch.seen.fill(0);
        scratch.stamp = 1;
    }
    let stamp = scratch.stamp;
    let FrontierScratch { sorted, seen, queue, layer, .. } = scratch;
    tracker.cells_ascending(sorted);
    let cells = belief.cells();
    let (w, h) = (i64::from(geom.width()), i64::from(geom.height()));
    let free = |x: i64, y: i64| cells[(y * w + x) as usize] == Belief::Free;
    for &seed in sorted.iter() {
        if seen[seed as usize] == stamp {
            continue;
        }
        // Breadth-first over 8-connected frontier cells; `layer[k]` is the BFS depth of
        // `queue[k]`.
        queue.clear();
        layer.clear();
        queue.push(seed);
        layer.push(0);
        seen[seed as usize] = stamp;
        let mut head = 0;
        let (mut min_x, mut max_x, mut min_y, mut max_y) = (i32::MAX, i32::MIN, i32::MAX, i32::MIN);
        while head < queue.len() {
            let i = queue[head] as usize;
            let depth = layer[head];
            head += 1;
            let c = geom.cell(i);
            min_x = min_x.min(c.x);
            max_x = max_x.max(c.x);
            min_y = min_y.min(c.y);
            max_y = max_y.max(c.y);
            let (x, y) = (i64::from(c.x), i64::from(c.y));
            for (k, (dx, dy)) in NEIGHBORS_8.into_iter().enumerate() {
                let (nx, ny) = (x + i64::from(dx), y + i64::from(dy));
                if nx < 0 || ny < 0 || nx >= w || ny >= h {
                    continue;
                }
                // A diagonal step needs both cells it passes free (no corner cutting); both
                // lie inside the grid when its end does.
                if k >= 4 && !(free(nx, y) && free(x, ny)) {
                    continue;
                }
                let n = (ny * w + nx) as usize;
                if seen[n] != stamp && tracker.is_frontier(n) {
                    seen[n] = stamp;
                    queue.push(n as u32);
                    layer.push(depth + 1);
                }
            }
        }
        let extent = f64::from((max_x - min_x).max(max_y - min_y) + 1);
        let pieces = if extent > params.max_extent_cells && params.max_extent_cells > 0.0 {
            ((extent / params.max_extent_cells).ceil() as usize).min(queue.len())
        } else {
            1
        };
        // Split the BFS order into `pieces` runs of about equal cell count, cutting only at
        // layer boundaries so each piece stays contiguous along the frontier.
        let n = queue.len();
        let mut start = 0;
        for p in 0..pieces {
            let mut end = if p + 1 == pieces { n } else { (n * (p + 1)) / pieces };
            while end < n && end > start && layer[end] == layer[end - 1] {
                end += 1;
            }
            if end <= start {
                continue;
            }
            push_group(geom, &queue[start..end], params.min_cells, out);
            start = end;
        }
    }
}

fn push_group(geom: &GridGeometry, cells: &[u32], min_cells: usize, out: &mut Vec<Frontier>) {
    if cells.len() < min_cells.max(1) {
        return;
    }
    let (mut sx, mut sy) = (0.0, 0.0);
    for &i in cells {
        let c = geom.cell(i as usize);
        sx += f64::from(c.x);
        sy += f64::from(c.y);
    }
    let n = cells.len() as f64;
    let centroid = [sx / n, sy / n];
    let rep = cells
        .iter()
        .map(|&i| {
            let c = geom.cell(i as usize);
            let d = (f64::from(c.x) - centroid[0]).powi(2) + (f64::from(c.y) - centroid[1]).powi(2);
            (d, i)
        })
        .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
        .map(|(_, i)| geom.cell(i as usize))
        .unwrap_or_else(|| geom.cell(cells[0] as usize));
    out.push(Frontier { rep, size: cells.len() as u32, centroid });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use proptest::prelude::*;

    /// `?` unknown, `.` free, `#` occupied.
    fn belief(rows: &[&str]) -> BeliefGrid {
        let geom =
            GridGeometry::new(rows[0].len() as u32, rows.len() as u32, 1.0, [0.0, 0.0]).unwrap();
        let cells = rows
            .iter()
            .flat_map(|r| {
                r.bytes().map(|b| match b {
                    b'.' => Belief::Free,
                    b'#' => Belief::Occupied,
                    _ => Belief::Unknown,
                })
            })
            .collect();
        Grid::from_cells(geom, cells).unwrap()
    }

    fn extract(b: &BeliefGrid, min_cells: usize, max_extent: f64) -> Vec<Frontier> {
        let t = FrontierTracker::from_belief(b);
        let mut out = Vec::new();
        let params = FrontierParams { min_cells, max_extent_cells: max_extent };
        extract_frontiers(b, &t, &params, &mut FrontierScratch::default(), &mut out);
        out
    }

    #[test]
    fn two_groups_and_representatives() {
        let b = belief(&["?????#?????", ".....#.....", ".....#.....", "###########"]);
        let f = extract(&b, 1, 100.0);
        assert_eq!(f.len(), 2);
        assert_eq!(f[0].size, 5);
        assert_eq!(f[0].rep, Cell::new(2, 1));
        assert_eq!(f[1].rep, Cell::new(8, 1));
    }

    #[test]
    fn small_groups_dropped_and_long_ones_split() {
        let b = belief(&["????????????", "............", "#..........#"]);
        assert_eq!(extract(&b, 13, 100.0).len(), 0);
        let f = extract(&b, 1, 4.0);
        assert_eq!(f.len(), 3, "12 cells in pieces of at most 4");
        assert!(f.iter().all(|g| g.size == 4));
    }

    #[test]
    fn groups_do_not_cut_corners() {
        // Two frontier cells touch only diagonally across a wall joint: two groups.
        let b = belief(&["?#??", "?.#?", "#.?#", "?#.?"]);
        let f = extract(&b, 1, 10.0);
        assert_eq!(f.len(), 2, "{f:?}");
    }

    #[test]
    fn map_edge_is_not_a_frontier() {
        let b = belief(&["...", "..."]);
        assert!(extract(&b, 1, 10.0).is_empty());
    }

    proptest! {
        #[test]
        fn incremental_tracker_equals_rescan(
            reveals in proptest::collection::vec((0usize..144, 0u8..2), 1..80),
        ) {
            let geom = GridGeometry::new(12, 12, 1.0, [0.0, 0.0]).unwrap();
            let mut b = BeliefGrid::unknown(geom);
            let mut t = FrontierTracker::new(&geom);
            for (i, k) in reveals {
                if b.at(i) != Belief::Unknown {
                    continue;
                }
                b.set(i, if k == 0 { Belief::Free } else { Belief::Occupied });
                t.on_change(&b, i);
            }
            for i in 0..geom.len() {
                prop_assert_eq!(t.is_frontier(i), is_frontier_cell(&b, i), "cell {}", i);
            }
            let mut a = t.cells().to_vec();
            a.sort_unstable();
            let want: Vec<u32> = (0..geom.len() as u32).filter(|&i| is_frontier_cell(&b, i as usize)).collect();
            prop_assert_eq!(&a, &want);
            // 3 words for at least one cell: the listing scans the bits.
            let mut listed = Vec::new();
            t.cells_ascending(&mut listed);
            prop_assert_eq!(listed, want);
        }

        #[test]
        fn ascending_listing_sorts_when_the_map_is_wide(
            reveals in proptest::collection::vec((0usize..40, 0usize..40, 0u8..2), 1..6),
        ) {
            // 100 x 100 cells are 157 words, more than 16 per frontier cell for the few
            // cells a handful of reveals makes: the listing sorts.
            let geom = GridGeometry::new(100, 100, 1.0, [0.0, 0.0]).unwrap();
            let mut b = BeliefGrid::unknown(geom);
            let mut t = FrontierTracker::new(&geom);
            for (x, y, k) in reveals {
                let i = y * 100 + x;
                if b.at(i) == Belief::Unknown {
                    b.set(i, if k == 0 { Belief::Free } else { Belief::Occupied });
                    t.on_change(&b, i);
                }
            }
            prop_assert!(t.bits.len() > 16 * t.len());
            let want: Vec<u32> = (0..geom.len() as u32).filter(|&i| is_frontier_cell(&b, i as usize)).collect();
            let mut listed = Vec::new();
            t.cells_ascending(&mut listed);
            prop_assert_eq!(listed, want);
        }
    }
}
