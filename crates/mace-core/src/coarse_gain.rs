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
//! [`CoarseBelief`] keeps the blocks in step with the belief one learned cell at a time, as
//! counts and as bit planes along the rows and the columns of blocks (like
//! [`crate::belief_bits`]): blocks wholly unknown, blocks partly unknown, and occupied
//! blocks. The cast is [`crate::visibility`]'s scan reading a stretch of an octant row at a
//! time: wholly unknown blocks counted by popcounts (each `factor²` cells), the partly unknown
//! ones by their counts, the blocking ones found by bit scans.
//! [`coarse_information_gain`] computes the same number from the belief directly, the
//! reference the property test and debug builds check against.
//!
//! # Complexity
//! [`CoarseBelief::learn`] is `O(1)`. A gain costs `O(S · (1 + len / 64) + P + B + range /
//! factor)` for the `S` stretches the scan examines, the `P` partly unknown blocks it sees
//! and the `B` blocking ones bordering the visible set, on a grid `factor²` times smaller
//! than the map. Memory: three bytes and six bits per block.

use crate::belief_bits::{Planes, count_in, push_flagged, span, stretch_mask};
use crate::grid::{Belief, BeliefGrid, Cell, GridGeometry};
use crate::visibility::{FovScratch, Octant, RowReader, Runs, for_each_visible_idx, scan_with};

/// Per block of a belief: how many of its cells are unknown, and whether one is occupied.
#[derive(Debug, Clone, PartialEq)]
pub struct CoarseBelief {
    fine_width: u32,
    factor: u32,
    geom: GridGeometry,
    unknown: Vec<u16>,
    occupied: Vec<bool>,
    /// Planes `[wholly unknown, partly unknown, occupied]` of the blocks.
    planes: Planes<3>,
}

/// Plane of the blocks whose `factor²` cells are all unknown (never an edge block, which
/// has fewer cells).
const FULL: usize = 0;
/// Plane of the blocks with some unknown cells, not [`FULL`].
const PART: usize = 1;
/// Plane of the blocks with a known-occupied cell.
const OCCUPIED: usize = 2;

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
        let planes = Planes::new(geom.width() as usize, geom.height() as usize);
        let mut c = Self {
            fine_width: w,
            factor,
            geom,
            occupied: vec![false; unknown.len()],
            unknown,
            planes,
        };
        for b in 0..c.unknown.len() {
            c.refresh(b);
        }
        c
    }

    /// Sets block `b`'s bits from its count and flag.
    #[inline]
    fn refresh(&mut self, b: usize) {
        let all = (self.factor * self.factor) as u16;
        let u = self.unknown[b];
        self.planes.set(b, [u == all, u > 0 && u != all, self.occupied[b]]);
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
        self.refresh(b);
    }

    /// The coarse information gain at `pos` (a cell of the fine grid) with range
    /// `range_cells` (fine cells); see the module docs.
    ///
    /// # Complexity
    /// `O(V + B + range / factor)` for the `V` blocks visible.
    pub fn information_gain(&self, pos: Cell, range_cells: f64, scratch: &mut FovScratch) -> u32 {
        let mut reader = BlockReader { blocks: self, gain: 0 };
        let range = range_cells / f64::from(self.factor);
        scan_with(self.block_of(pos), range, &self.geom, &mut reader, scratch);
        reader.gain
    }
}

/// Counts the unknown cells of the blocks a scan sees, blocked by the occupied blocks.
struct BlockReader<'a> {
    blocks: &'a CoarseBelief,
    gain: u32,
}

impl RowReader for BlockReader<'_> {
    #[inline]
    fn origin(&mut self, idx: usize, _cell: Cell) {
        self.gain += u32::from(self.blocks.unknown[idx]);
    }

    #[inline]
    fn blocks(&self, oct: &Octant, d: i64, c: i64) -> bool {
        self.blocks.occupied[oct.idx(d, c)]
    }

    #[inline]
    fn row(&mut self, oct: &Octant, d: i64, e: (i64, i64), v: (i64, i64), runs: &mut Runs) {
        let blocks = self.blocks;
        let (words, base, line) = blocks.planes.line(oct, d);
        if v.0 <= v.1 {
            let (a, b) = span(oct, base, v.0, v.1);
            self.gain += count_in(words, FULL, a, b) * blocks.factor * blocks.factor;
            // The flat index of the block at position 0 of the line, and the step along it.
            let w = blocks.geom.width() as usize;
            let (first, step) = if oct.swap { (line * w, 1) } else { (line, w) };
            for (k, word) in words.iter().enumerate().take(b / 64 + 1).skip(a / 64) {
                let mut part = word[PART] & stretch_mask(k, a, b);
                while part != 0 {
                    let p = k * 64 + part.trailing_zeros() as usize;
                    self.gain += u32::from(blocks.unknown[first + p * step]);
                    part &= part - 1;
                }
            }
        }
        push_flagged(words, OCCUPIED, oct, base, e, runs);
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
        // Only the two interior-size blocks are wholly unknown; the edge ones are partly so.
        assert_eq!(c.planes.rows[0], [0b011, 0b100, 0]);
        assert_eq!(c.planes.rows[1], [0, 0b111, 0]);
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

    fn random_belief(
        w: u32,
        h: u32,
        seed: u64,
        density: u64,
    ) -> (BeliefGrid, Vec<(usize, Belief)>) {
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
                let state = if r < density { Belief::Occupied } else { Belief::Free };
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
            check_against_reference(seed, (w, h), factor, (x, y), range, 12)?;
        }

        /// The same on grids of blocks wider and taller than one 64-bit word.
        #[test]
        fn stretches_across_words_count_alike(
            seed in any::<u64>(), w in 60u32..300, h in 60u32..200, factor in 1u32..4,
            x in 0i32..300, y in 0i32..200, range in 0.0f64..90.0, density in 0u64..4,
        ) {
            check_against_reference(seed, (w, h), factor, (x, y), range, density)?;
        }
    }

    /// A random belief of `size` cells (60 % known, `density` % of all cells occupied),
    /// learned cell by cell into blocks of `factor`: the kept blocks' gain at `pos` (taken
    /// modulo the size) against the reference, and against the exact gain for one-cell blocks.
    fn check_against_reference(
        seed: u64,
        size: (u32, u32),
        factor: u32,
        pos: (i32, i32),
        range: f64,
        density: u64,
    ) -> Result<(), TestCaseError> {
        let (w, h) = size;
        let (belief, order) = random_belief(w, h, seed, density);
        let pos = Cell::new(pos.0 % w as i32, pos.1 % h as i32);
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
        Ok(())
    }
}
