//! Information gains on a coarser level of the belief: an approximation for fine maps, where
//! the gain ray cast of [`crate::sensing::information_gain`] covers a disc of tens of
//! thousands of cells and planning casts it at nearly every frontier nearly every step.
//!
//! The coarse level groups the belief's cells into blocks of `factor × factor` (the blocks
//! on the east and south edges may be smaller). A block blocks sight when any of its cells
//! is known occupied, so a wall one cell thick stays a wall; a gap narrower than a block
//! beside a wall closes. The gain at a cell is the number of unknown cells in the blocks
//! visible from its block, within the range divided by `factor`, under the same model as the
//! exact gain (unknown space transparent, known-occupied blocks opaque, an opaque block that
//! stops a ray itself seen). With `factor` 1 the blocks are the cells and the gain is the
//! exact one.
//!
//! [`CoarseBelief`] keeps the blocks in step with the belief one learned cell at a time;
//! [`coarse_information_gain`] computes the same number from the belief directly, the
//! reference the property test and debug builds check against.
//!
//! # Complexity
//! [`CoarseBelief::learn`] is `O(1)`. A gain costs `O(V + B + range / factor)` for the `V`
//! visible blocks: about `factor²` times fewer than the cells of the exact cast. Memory:
//! three bytes per block.

use crate::grid::{Belief, BeliefGrid, Cell, GridGeometry};
use crate::visibility::{FovScratch, for_each_visible_idx};

/// Per block of a belief: how many of its cells are unknown, and whether one is occupied.
#[derive(Debug, Clone, PartialEq)]
pub struct CoarseBelief {
    fine_width: u32,
    factor: u32,
    geom: GridGeometry,
    unknown: Vec<u16>,
    occupied: Vec<bool>,
}

/// The largest block side: a block's unknown count must fit in a `u16`.
pub const MAX_FACTOR: u32 = 255;

/// The geometry of the blocks of `fine` with side `factor`.
fn block_geometry(fine: &GridGeometry, factor: u32) -> GridGeometry {
    GridGeometry::new(
        fine.width().div_ceil(factor),
        fine.height().div_ceil(factor),
        fine.resolution_m() * f64::from(factor),
        fine.origin_m(),
    )
    .expect("blocks of a valid grid form a valid grid")
}

impl CoarseBelief {
    /// The blocks of side `factor` (1 to [`MAX_FACTOR`]) of a belief over `fine` in which
    /// every cell is unknown.
    ///
    /// # Panics
    /// When `factor` is outside 1 to [`MAX_FACTOR`].
    pub fn unknown(fine: &GridGeometry, factor: u32) -> Self {
        assert!((1..=MAX_FACTOR).contains(&factor), "block side {factor} outside 1..=255");
        let geom = block_geometry(fine, factor);
        let (w, h) = (fine.width(), fine.height());
        let side = |cells: u32, b: u32| (cells - b * factor).min(factor);
        let mut unknown = Vec::with_capacity(geom.len());
        for by in 0..geom.height() {
            for bx in 0..geom.width() {
                unknown.push((side(w, bx) * side(h, by)) as u16);
            }
        }
        Self { fine_width: w, factor, geom, occupied: vec![false; unknown.len()], unknown }
    }

    /// The block side, in cells.
    pub fn factor(&self) -> u32 {
        self.factor
    }

    /// The grid of blocks.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geom
    }

    /// The block holding `cell`.
    #[inline]
    pub fn block_of(&self, cell: Cell) -> Cell {
        let f = self.factor as i32;
        Cell::new(cell.x.div_euclid(f), cell.y.div_euclid(f))
    }

    /// The flat index of the block holding the cell with flat index `idx`.
    #[inline]
    pub fn block_idx(&self, idx: usize) -> usize {
        let (x, y) = (idx as u32 % self.fine_width, idx as u32 / self.fine_width);
        ((y / self.factor) * self.geom.width() + x / self.factor) as usize
    }

    /// Records that the cell with flat index `idx`, unknown until now, became `state`. Each
    /// cell must be recorded once, when it is learned (beliefs only grow).
    #[inline]
    pub fn learn(&mut self, idx: usize, state: Belief) {
        if state == Belief::Unknown {
            return;
        }
        let b = self.block_idx(idx);
        debug_assert!(self.unknown[b] > 0, "a cell learned twice");
        self.unknown[b] -= 1;
        if state == Belief::Occupied {
            self.occupied[b] = true;
        }
    }

    /// The coarse information gain at `pos` (a cell of the fine grid) with range
    /// `range_cells` (fine cells); see the module docs.
    ///
    /// # Complexity
    /// `O(V + B + range / factor)` for the `V` blocks visible.
    pub fn information_gain(&self, pos: Cell, range_cells: f64, scratch: &mut FovScratch) -> u32 {
        let mut gain = 0u32;
        for_each_visible_idx(
            self.block_of(pos),
            range_cells / f64::from(self.factor),
            &self.geom,
            |b| self.occupied[b],
            scratch,
            |b| gain += u32::from(self.unknown[b]),
        );
        gain
    }
}

/// [`CoarseBelief::information_gain`] computed from `belief` itself (each block's cells read
/// when the scan asks about it): the reference for tests and debug checks.
///
/// # Complexity
/// `O((V + B) · factor² + range / factor)`.
pub fn coarse_information_gain(
    belief: &BeliefGrid,
    factor: u32,
    pos: Cell,
    range_cells: f64,
    scratch: &mut FovScratch,
) -> u32 {
    let fine = *belief.geometry();
    let geom = block_geometry(&fine, factor);
    let f = factor as i32;
    let cells_of = |b: usize| {
        let block = geom.cell(b);
        (0..f)
            .flat_map(move |dy| (0..f).map(move |dx| (dx, dy)))
            .filter_map(move |(dx, dy)| belief.get(Cell::new(block.x * f + dx, block.y * f + dy)))
    };
    let mut gain = 0u32;
    for_each_visible_idx(
        Cell::new(pos.x.div_euclid(f), pos.y.div_euclid(f)),
        range_cells / f64::from(factor),
        &geom,
        |b| cells_of(b).any(|s| s == Belief::Occupied),
        scratch,
        |b| gain += cells_of(b).filter(|&s| s == Belief::Unknown).count() as u32,
    );
    gain
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensing::information_gain;
    use proptest::prelude::*;

    #[test]
    fn edge_blocks_count_only_their_cells() {
        let fine = GridGeometry::new(10, 7, 0.05, [0.0, 0.0]).unwrap();
        let c = CoarseBelief::unknown(&fine, 4);
        assert_eq!((c.geometry().width(), c.geometry().height()), (3, 2));
        assert_eq!(c.unknown, [16, 16, 8, 12, 12, 6]);
        assert_eq!(c.unknown.iter().map(|&u| u32::from(u)).sum::<u32>(), 70);
        assert!((c.geometry().resolution_m() - 0.2).abs() < 1e-12);
    }

    /// A corridor of blocks: a wall cell in a block stops sight there; the unknown cells of
    /// the visible blocks, the wall's own block included, are the gain.
    #[test]
    fn a_wall_cell_blocks_its_whole_block() {
        let fine = GridGeometry::new(12, 2, 1.0, [0.0, 0.0]).unwrap();
        let mut belief = BeliefGrid::unknown(fine);
        let mut c = CoarseBelief::unknown(&fine, 2);
        let learn = |b: &mut BeliefGrid, c: &mut CoarseBelief, x, y, s| {
            let i = fine.idx(Cell::new(x, y));
            b.set(i, s);
            c.learn(i, s);
        };
        learn(&mut belief, &mut c, 0, 0, Belief::Free);
        learn(&mut belief, &mut c, 1, 0, Belief::Free);
        learn(&mut belief, &mut c, 6, 1, Belief::Occupied);
        let mut fov = FovScratch::new();
        // From block 0 (two unknown cells left): blocks 1, 2 (four each), then block 3
        // holds the wall (three unknown) and hides blocks 4 and 5.
        assert_eq!(c.information_gain(Cell::new(0, 0), 100.0, &mut fov), 2 + 4 + 4 + 3);
        assert_eq!(coarse_information_gain(&belief, 2, Cell::new(1, 1), 100.0, &mut fov), 13);
    }

    fn random_belief(w: u32, h: u32, seed: u64) -> (BeliefGrid, Vec<(usize, Belief)>) {
        let geom = GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap();
        let mut s = seed | 1;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        let mut belief = BeliefGrid::unknown(geom);
        let mut order = Vec::new();
        for i in 0..geom.len() {
            let r = next() % 100;
            if r < 60 {
                let state = if r < 12 { Belief::Occupied } else { Belief::Free };
                belief.set(i, state);
                order.push((i, state));
            }
        }
        (belief, order)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// The blocks kept in step cell by cell give the reference's gain, and with blocks of
        /// one cell the exact gain.
        #[test]
        fn kept_blocks_equal_the_reference_and_factor_one_is_exact(
            seed in any::<u64>(), w in 1u32..40, h in 1u32..40, factor in 1u32..6,
            x in 0i32..40, y in 0i32..40, range in 0.0f64..30.0,
        ) {
            let (belief, order) = random_belief(w, h, seed);
            let pos = Cell::new(x % w as i32, y % h as i32);
            let mut c = CoarseBelief::unknown(belief.geometry(), factor);
            for &(i, s) in &order {
                c.learn(i, s);
            }
            let mut fov = FovScratch::new();
            let want = coarse_information_gain(&belief, factor, pos, range, &mut fov);
            prop_assert_eq!(c.information_gain(pos, range, &mut fov), want);
            if factor == 1 {
                prop_assert_eq!(want, information_gain(&belief, pos, range, &mut fov));
            }
        }
    }
}
