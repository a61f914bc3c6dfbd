//! A belief's unknown and occupied cells as bit planes, one along the rows and one along the
//! columns, kept in step with the belief one changed cell at a time, so that the
//! information-gain ray cast ([`BeliefBits::information_gain`]) reads whole stretches of an
//! octant row at once instead of cell by cell.
//!
//! The gain ray cast ([`crate::sensing::information_gain`]) is the shadowcasting scan of
//! [`crate::visibility`] with known-occupied cells blocking, counting the unknown cells it
//! sees. Per row of an octant it examines a few stretches of adjacent columns; here each
//! stretch is one line of a bit plane (a grid row for the octants whose columns run along
//! x, a grid column for the others), so the unknown cells it sees are counted by popcounts
//! of at most `⌈len / 64⌉ + 1` words and the blocking cells are found by bit scans. The scan
//! — which columns are examined and visible — is the same code as the cell-by-cell one, so
//! the gain is the same number exactly; a property test checks it.
//!
//! Sensing reads the same way ([`sense_bits`]): the truth's occupied cells ([`TruthBits`])
//! block by bit scans, and the cells a robot may not know yet ([`UnknownBits`]) are the only
//! visible ones it looks at, in the cell-by-cell scan's order; another property test checks
//! that it learns what [`crate::sensing::sense`] learns.
//!
//! # Complexity
//! [`BeliefBits::set`] is `O(1)`. A gain costs `O(S · (1 + len / 64) + B + range)` for the
//! `S` stretches the scan examines (about one per octant row and interval), their length
//! `len`, and the `B` blocking cells bordering the visible set; the cell-by-cell scan costs
//! `O(V + B + range)` for the `V` visible cells. Memory: four bits per cell.

use crate::grid::{Belief, BeliefGrid, Cell, GridGeometry, Truth, TruthGrid};
use crate::visibility::{FovScratch, Octant, RowReader, Runs, push_run, scan_with};

/// `N` flags per cell of a `width` x `height` grid as bit planes along the rows and along
/// the columns, so that a stretch of an octant row is a few words of one line: the storage
/// of [`BeliefBits`] (per cell) and of `coarse_gain::CoarseBelief` (per block).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Planes<const N: usize> {
    width: usize,
    /// Words per row (`⌈width / 64⌉`) and per column (`⌈height / 64⌉`).
    row_words: usize,
    col_words: usize,
    /// Row `y`, bit `x`: the `N` planes' words, row after row.
    pub(crate) rows: Vec<[u64; N]>,
    /// Column `x`, bit `y`: the same planes, column after column.
    cols: Vec<[u64; N]>,
}

impl<const N: usize> Planes<N> {
    /// Planes with every flag clear.
    pub(crate) fn new(width: usize, height: usize) -> Self {
        let (row_words, col_words) = (width.div_ceil(64), height.div_ceil(64));
        Self {
            width,
            row_words,
            col_words,
            rows: vec![[0; N]; height * row_words],
            cols: vec![[0; N]; width * col_words],
        }
    }

    /// Planes with every flag set (bits past the grid's edge too; no stretch reads them).
    pub(crate) fn all_set(width: usize, height: usize) -> Self {
        let mut planes = Self::new(width, height);
        planes.rows.fill([!0; N]);
        planes.cols.fill([!0; N]);
        planes
    }

    /// Sets the flags of the cell with flat index `idx`, one per plane.
    #[inline]
    pub(crate) fn set(&mut self, idx: usize, flags: [bool; N]) {
        let (x, y) = (idx % self.width, idx / self.width);
        let row = &mut self.rows[y * self.row_words + x / 64];
        let col = &mut self.cols[x * self.col_words + y / 64];
        let (rb, cb) = (1u64 << (x % 64), 1u64 << (y % 64));
        for (k, &on) in flags.iter().enumerate() {
            if on {
                row[k] |= rb;
                col[k] |= cb;
            } else {
                row[k] &= !rb;
                col[k] &= !cb;
            }
        }
    }

    /// Whether the cell `(x, y)`, inside the grid, has plane `k`'s flag.
    #[inline]
    pub(crate) fn has(&self, k: usize, x: usize, y: usize) -> bool {
        self.rows[y * self.row_words + x / 64][k] >> (x % 64) & 1 == 1
    }

    /// The words of the line (a grid row or column) that octant row `d` lies on, the
    /// position of octant column 0 on it, and the line's index (its `y` for a row, `x` for a
    /// column).
    #[inline]
    pub(crate) fn line(&self, oct: &Octant, d: i64) -> (&[[u64; N]], i64, usize) {
        let (ox, oy) = (i64::from(oct.origin.x), i64::from(oct.origin.y));
        let (plane, words, line, base) = if oct.swap {
            (&self.rows, self.row_words, oy + i64::from(oct.major) * d, ox)
        } else {
            (&self.cols, self.col_words, ox + i64::from(oct.major) * d, oy)
        };
        let start = line as usize * words;
        (&plane[start..start + words], base, line as usize)
    }
}

/// How many positions `a..=b` of a line have plane `plane`'s flag. Words wholly set or
/// wholly clear within the stretch are common (open unexplored space, the known interior)
/// and need no popcount, which the baseline x86-64 target has no instruction for.
#[inline]
pub(crate) fn count_in<const N: usize>(
    words: &[[u64; N]],
    plane: usize,
    a: usize,
    b: usize,
) -> u32 {
    let mut n = 0;
    for (k, word) in words.iter().enumerate().take(b / 64 + 1).skip(a / 64) {
        let mask = stretch_mask(k, a, b);
        let m = word[plane] & mask;
        n += if m == 0 {
            0
        } else if m == mask {
            (b.min(k * 64 + 63) + 1 - a.max(k * 64)) as u32
        } else {
            m.count_ones()
        };
    }
    n
}

/// The bits of plane `plane` in word `k` of a line at positions `a..=b`.
#[inline]
fn masked<const N: usize>(words: &[[u64; N]], plane: usize, k: usize, a: usize, b: usize) -> u64 {
    words[k][plane] & stretch_mask(k, a, b)
}

/// Pushes the octant columns `e.0..=e.1` of a line whose positions have plane `plane`'s flag
/// (the blocking ones) onto `runs`, in ascending column order.
#[inline]
pub(crate) fn push_flagged<const N: usize>(
    words: &[[u64; N]],
    plane: usize,
    oct: &Octant,
    base: i64,
    e: (i64, i64),
    runs: &mut Runs,
) {
    for_each_flagged(words, plane, oct, base, e, |p| {
        let c = if oct.minor > 0 { p as i64 - base } else { base - p as i64 };
        push_run(runs, c, c);
    });
}

/// Calls `f` with each position of the octant columns `cols.0..=cols.1` of a line that has
/// plane `plane`'s flag, in ascending column order: ascending positions when the octant's
/// columns run forward along the line, descending ones when they run backward.
#[inline]
fn for_each_flagged<const N: usize>(
    words: &[[u64; N]],
    plane: usize,
    oct: &Octant,
    base: i64,
    cols: (i64, i64),
    mut f: impl FnMut(usize),
) {
    let (a, b) = span(oct, base, cols.0, cols.1);
    if oct.minor > 0 {
        for k in a / 64..=b / 64 {
            let mut m = masked(words, plane, k, a, b);
            while m != 0 {
                f(k * 64 + m.trailing_zeros() as usize);
                m &= m - 1;
            }
        }
    } else {
        for k in (a / 64..=b / 64).rev() {
            let mut m = masked(words, plane, k, a, b);
            while m != 0 {
                let top = 63 - m.leading_zeros() as usize;
                f(k * 64 + top);
                m &= !(1u64 << top);
            }
        }
    }
}

/// Unknown and occupied cells of a belief, as bits along rows and along columns.
#[derive(Debug, Clone, PartialEq)]
pub struct BeliefBits {
    geom: GridGeometry,
    /// Planes `[unknown, occupied]`.
    planes: Planes<2>,
}

const UNKNOWN: usize = 0;
const OCCUPIED: usize = 1;

impl BeliefBits {
    /// The bits of a belief in which every cell is unknown.
    pub fn unknown(geom: &GridGeometry) -> Self {
        let (w, h) = (geom.width() as usize, geom.height() as usize);
        let mut bits = Self { geom: *geom, planes: Planes::new(w, h) };
        for i in 0..geom.len() {
            bits.set(i, Belief::Unknown);
        }
        bits
    }

    /// The bits of `belief`.
    pub fn from_belief(belief: &BeliefGrid) -> Self {
        let mut bits = Self::unknown(belief.geometry());
        for (i, &b) in belief.cells().iter().enumerate() {
            if b != Belief::Unknown {
                bits.set(i, b);
            }
        }
        bits
    }

    /// Records that cell `idx` now holds `state`.
    #[inline]
    pub fn set(&mut self, idx: usize, state: Belief) {
        self.planes.set(idx, [state == Belief::Unknown, state == Belief::Occupied]);
    }

    /// Information gain of standing at `pos`, exactly
    /// [`crate::sensing::information_gain`] on the belief these bits describe: the number of
    /// unknown cells within `range_cells` that the LiDAR would observe from there if unknown
    /// cells were transparent and known-occupied cells opaque.
    ///
    /// # Complexity
    /// See the module docs; no allocation once `scratch` has grown.
    pub fn information_gain(&self, pos: Cell, range_cells: f64, scratch: &mut FovScratch) -> u32 {
        let mut reader = GainReader { bits: self, gain: 0 };
        scan_with(pos, range_cells, &self.geom, &mut reader, scratch);
        reader.gain
    }
}

/// Counts the unknown cells a scan sees, blocked by the occupied ones.
struct GainReader<'a> {
    bits: &'a BeliefBits,
    gain: u32,
}

/// Positions `a..=b` on a line of octant columns `lo..=hi`, `base` being column 0's.
#[inline]
pub(crate) fn span(oct: &Octant, base: i64, lo: i64, hi: i64) -> (usize, usize) {
    if oct.minor > 0 {
        ((base + lo) as usize, (base + hi) as usize)
    } else {
        ((base - hi) as usize, (base - lo) as usize)
    }
}

/// The bits of word `k` of a line at positions `a..=b`.
#[inline]
pub(crate) fn stretch_mask(k: usize, a: usize, b: usize) -> u64 {
    let lo = if k == a / 64 { !0u64 << (a % 64) } else { !0 };
    let hi = if k == b / 64 { !0u64 >> (63 - b % 64) } else { !0 };
    lo & hi
}

impl RowReader for GainReader<'_> {
    #[inline]
    fn origin(&mut self, idx: usize, _cell: Cell) {
        let w = self.bits.geom.width() as usize;
        self.gain += u32::from(self.bits.planes.has(UNKNOWN, idx % w, idx / w));
    }

    #[inline]
    fn blocks(&self, oct: &Octant, d: i64, c: i64) -> bool {
        let cell = oct.cell(d, c);
        self.bits.planes.has(OCCUPIED, cell.x as usize, cell.y as usize)
    }

    #[inline]
    fn row(&mut self, oct: &Octant, d: i64, e: (i64, i64), v: (i64, i64), runs: &mut Runs) {
        let (words, base, _) = self.bits.planes.line(oct, d);
        if v.0 <= v.1 {
            let (a, b) = span(oct, base, v.0, v.1);
            self.gain += count_in(words, UNKNOWN, a, b);
        }
        push_flagged(words, OCCUPIED, oct, base, e, runs);
    }
}

/// A map's occupied cells as bit planes: what blocks the LiDAR in [`sense_bits`].
#[derive(Debug, Clone)]
pub struct TruthBits {
    geom: GridGeometry,
    occupied: Planes<1>,
}

impl TruthBits {
    /// The occupied cells of `truth`.
    pub fn new(truth: &TruthGrid) -> Self {
        let geom = *truth.geometry();
        let mut occupied = Planes::new(geom.width() as usize, geom.height() as usize);
        for (i, &t) in truth.cells().iter().enumerate() {
            if t == Truth::Occupied {
                occupied.set(i, [true]);
            }
        }
        Self { geom, occupied }
    }
}

/// The cells of a belief that may still be unknown, as bit planes: at first every cell,
/// then each cell is cleared once it is known ([`Self::known`]). Cells only ever become
/// known, so a cell cleared late costs [`sense_bits`] one look at the belief, never a cell.
#[derive(Debug, Clone)]
pub struct UnknownBits {
    maybe_unknown: Planes<1>,
}

impl UnknownBits {
    /// Every cell of a `geom` grid may be unknown.
    pub fn all(geom: &GridGeometry) -> Self {
        Self { maybe_unknown: Planes::all_set(geom.width() as usize, geom.height() as usize) }
    }

    /// Cell `idx` is known now.
    #[inline]
    pub fn known(&mut self, idx: usize) {
        self.maybe_unknown.set(idx, [false]);
    }
}

/// [`crate::sensing::sense`] on bit planes: the same cells learned, in the same order, with
/// the same calls of `on_new`, but the scan finds the blocking cells of `truth` by bit scans
/// of `truth_bits` and looks at the belief only where `unknown` has a bit, so that a stretch
/// of known cells costs a few words instead of a look at each cell. `truth_bits` must be
/// `truth`'s, and `unknown` must have the bit of every unknown cell of `belief`.
///
/// # Complexity
/// `O(S · (1 + len / 64) + B + U + range)` for the `S` stretches the scan examines, the `B`
/// blocking cells bordering the visible set and the `U` visible cells `unknown` flags.
#[allow(clippy::too_many_arguments)]
pub fn sense_bits(
    truth: &TruthGrid,
    truth_bits: &TruthBits,
    belief: &mut BeliefGrid,
    unknown: &UnknownBits,
    pos: Cell,
    range_cells: f64,
    scratch: &mut FovScratch,
    on_new: impl FnMut(usize, Belief),
) -> usize {
    debug_assert_eq!(truth.geometry(), belief.geometry());
    debug_assert_eq!(truth_bits.geom, *truth.geometry());
    let geom = *truth.geometry();
    let mut reader = SenseReader {
        truth: truth.cells(),
        truth_bits,
        belief: belief.cells_mut(),
        unknown,
        width: geom.width() as usize,
        n_new: 0,
        on_new,
    };
    scan_with(pos, range_cells, &geom, &mut reader, scratch);
    reader.n_new
}

/// Learns the visible cells that `unknown` flags and the belief confirms, blocked by the
/// truth's occupied cells.
struct SenseReader<'a, F> {
    truth: &'a [Truth],
    truth_bits: &'a TruthBits,
    belief: &'a mut [Belief],
    unknown: &'a UnknownBits,
    width: usize,
    n_new: usize,
    on_new: F,
}

impl<F: FnMut(usize, Belief)> SenseReader<'_, F> {
    /// The visit of [`crate::sensing::sense`]: an unknown cell becomes what the truth holds.
    #[inline]
    fn learn(&mut self, i: usize) {
        if self.belief[i] == Belief::Unknown {
            let state = Belief::from(self.truth[i]);
            self.belief[i] = state;
            self.n_new += 1;
            (self.on_new)(i, state);
        }
    }
}

impl<'a, F: FnMut(usize, Belief)> RowReader for SenseReader<'a, F> {
    #[inline]
    fn origin(&mut self, idx: usize, _cell: Cell) {
        self.learn(idx);
    }

    #[inline]
    fn blocks(&self, oct: &Octant, d: i64, c: i64) -> bool {
        let cell = oct.cell(d, c);
        self.truth_bits.occupied.has(0, cell.x as usize, cell.y as usize)
    }

    #[inline]
    fn row(&mut self, oct: &Octant, d: i64, e: (i64, i64), v: (i64, i64), runs: &mut Runs) {
        let unknown: &'a UnknownBits = self.unknown;
        let width = self.width;
        let (words, base, line) = unknown.maybe_unknown.line(oct, d);
        if v.0 <= v.1 {
            // In ascending octant columns, as the cell-by-cell scan visits them.
            for_each_flagged(words, 0, oct, base, v, |p| {
                self.learn(if oct.swap { line * width + p } else { p * width + line });
            });
        }
        let truth_bits: &'a TruthBits = self.truth_bits;
        let (words, base, _) = truth_bits.occupied.line(oct, d);
        push_flagged(words, 0, oct, base, e, runs);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::sensing::information_gain;
    use proptest::prelude::*;

    #[test]
    fn bits_follow_the_belief() {
        let geom = GridGeometry::new(70, 3, 1.0, [0.0, 0.0]).unwrap();
        let mut belief = BeliefGrid::unknown(geom);
        let mut bits = BeliefBits::unknown(&geom);
        for (i, b) in [(5, Belief::Free), (69, Belief::Occupied), (140, Belief::Occupied)] {
            belief.set(i, b);
            bits.set(i, b);
        }
        assert_eq!(bits, BeliefBits::from_belief(&belief));
        assert!(bits.planes.has(OCCUPIED, 69, 0) && bits.planes.has(OCCUPIED, 0, 2));
        assert!(!bits.planes.has(UNKNOWN, 5, 0) && bits.planes.has(UNKNOWN, 6, 0));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]
        /// On random beliefs up to 150 x 150 cells (lines of several words), from any cell,
        /// with any range, the gain from the bits equals the cell-by-cell ray cast.
        #[test]
        fn gain_from_bits_equals_the_cell_by_cell_gain(
            w in 1u32..150, h in 1u32..150,
            known in 0u64..100, occupied in 0u64..60,
            seed in any::<u64>(),
            ox in 0u32..150, oy in 0u32..150,
            range in 0.0f64..90.0,
        ) {
            let geom = GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap();
            let mut s = seed | 1;
            let cells = (0..geom.len())
                .map(|_| {
                    s ^= s << 13;
                    s ^= s >> 7;
                    s ^= s << 17;
                    if s % 100 >= known {
                        Belief::Unknown
                    } else if (s >> 8) % 100 < occupied {
                        Belief::Occupied
                    } else {
                        Belief::Free
                    }
                })
                .collect();
            let belief: BeliefGrid = Grid::from_cells(geom, cells).unwrap();
            let bits = BeliefBits::from_belief(&belief);
            let pos = Cell::new((ox % w) as i32, (oy % h) as i32);
            let mut fov = FovScratch::new();
            prop_assert_eq!(
                bits.information_gain(pos, range, &mut fov),
                information_gain(&belief, pos, range, &mut fov)
            );
        }

        /// On random maps up to 150 x 150 cells with a random part already known, from any
        /// cell, with any range, sensing on bit planes learns the same cells in the same order
        /// as the cell-by-cell scan, also when some known cells still have their bit (the
        /// planes may lag the belief) and when it senses twice.
        #[test]
        fn sensing_on_bits_equals_the_cell_by_cell_sensing(
            w in 1u32..150, h in 1u32..150,
            occupied in 0u64..60, known in 0u64..100, stale in 0u64..100,
            seed in any::<u64>(),
            ox in 0u32..150, oy in 0u32..150, ox2 in 0u32..150, oy2 in 0u32..150,
            range in 0.0f64..90.0,
        ) {
            let geom = GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap();
            let mut s = seed | 1;
            let mut next = move || {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                s
            };
            let truth_cells = (0..geom.len())
                .map(|_| if next() % 100 < occupied { Truth::Occupied } else { Truth::Free })
                .collect();
            let truth: TruthGrid = Grid::from_cells(geom, truth_cells).unwrap();
            let truth_bits = TruthBits::new(&truth);
            let mut belief = BeliefGrid::unknown(geom);
            let mut unknown = UnknownBits::all(&geom);
            for i in 0..geom.len() {
                if next() % 100 < known {
                    belief.set(i, Belief::from(truth.at(i)));
                    if next() % 100 >= stale {
                        unknown.known(i);
                    }
                }
            }
            let mut reference = belief.clone();
            let mut fov = FovScratch::new();
            for (x, y) in [(ox, oy), (ox2, oy2)] {
                let pos = Cell::new((x % w) as i32, (y % h) as i32);
                let (mut seen, mut expected) = (Vec::new(), Vec::new());
                let n = sense_bits(
                    &truth, &truth_bits, &mut belief, &unknown, pos, range, &mut fov,
                    |i, b| seen.push((i, b)),
                );
                let n_ref = crate::sensing::sense(
                    &truth, &mut reference, pos, range, &mut fov, |i, b| expected.push((i, b)),
                );
                prop_assert_eq!(n, n_ref);
                prop_assert_eq!(&seen, &expected);
                prop_assert!(belief == reference);
                for &(i, _) in &seen {
                    unknown.known(i);
                }
            }
        }
    }
}
