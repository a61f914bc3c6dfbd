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
//! # Complexity
//! [`BeliefBits::set`] is `O(1)`. A gain costs `O(S · (1 + len / 64) + B + range)` for the
//! `S` stretches the scan examines (about one per octant row and interval), their length
//! `len`, and the `B` blocking cells bordering the visible set; the cell-by-cell scan costs
//! `O(V + B + range)` for the `V` visible cells. Memory: four bits per cell.

use crate::grid::{Belief, BeliefGrid, Cell, GridGeometry};
use crate::visibility::{FovScratch, Octant, RowReader, Runs, push_run, scan_with};

/// Unknown and occupied cells of a belief, as bits along rows and along columns.
#[derive(Debug, Clone, PartialEq)]
pub struct BeliefBits {
    geom: GridGeometry,
    /// Words per row (`⌈width / 64⌉`) and per column (`⌈height / 64⌉`).
    row_words: usize,
    col_words: usize,
    /// Row `y`, bit `x`: `[unknown, occupied]` words, row after row.
    rows: Vec<[u64; 2]>,
    /// Column `x`, bit `y`: `[unknown, occupied]` words, column after column.
    cols: Vec<[u64; 2]>,
}

const UNKNOWN: usize = 0;
const OCCUPIED: usize = 1;

impl BeliefBits {
    /// The bits of a belief in which every cell is unknown.
    pub fn unknown(geom: &GridGeometry) -> Self {
        let (w, h) = (geom.width() as usize, geom.height() as usize);
        let (row_words, col_words) = (w.div_ceil(64), h.div_ceil(64));
        let mut bits = Self {
            geom: *geom,
            row_words,
            col_words,
            rows: vec![[0, 0]; h * row_words],
            cols: vec![[0, 0]; w * col_words],
        };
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
        let w = self.geom.width() as usize;
        let (x, y) = (idx % w, idx / w);
        let flags = [state == Belief::Unknown, state == Belief::Occupied];
        let row = &mut self.rows[y * self.row_words + x / 64];
        let col = &mut self.cols[x * self.col_words + y / 64];
        for (k, &on) in flags.iter().enumerate() {
            let (rb, cb) = (1u64 << (x % 64), 1u64 << (y % 64));
            if on {
                row[k] |= rb;
                col[k] |= cb;
            } else {
                row[k] &= !rb;
                col[k] &= !cb;
            }
        }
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

    /// Whether the cell `(x, y)`, inside the grid, has plane `k`'s bit.
    #[inline]
    fn has(&self, k: usize, x: usize, y: usize) -> bool {
        self.rows[y * self.row_words + x / 64][k] >> (x % 64) & 1 == 1
    }
}

/// Counts the unknown cells a scan sees, blocked by the occupied ones.
struct GainReader<'a> {
    bits: &'a BeliefBits,
    gain: u32,
}

/// The words of one line (a grid row or column) and the position of octant column 0 on it.
#[inline]
fn line<'a>(bits: &'a BeliefBits, oct: &Octant, d: i64) -> (&'a [[u64; 2]], i64) {
    let (ox, oy) = (i64::from(oct.origin.x), i64::from(oct.origin.y));
    let (plane, words, line, base) = if oct.swap {
        (&bits.rows, bits.row_words, oy + i64::from(oct.major) * d, ox)
    } else {
        (&bits.cols, bits.col_words, ox + i64::from(oct.major) * d, oy)
    };
    let start = line as usize * words;
    (&plane[start..start + words], base)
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

/// The bits of plane `plane` in word `k` of a line at positions `a..=b`.
#[inline]
fn masked(words: &[[u64; 2]], plane: usize, k: usize, a: usize, b: usize) -> u64 {
    words[k][plane] & stretch_mask(k, a, b)
}

impl RowReader for GainReader<'_> {
    #[inline]
    fn origin(&mut self, idx: usize, _cell: Cell) {
        let w = self.bits.geom.width() as usize;
        self.gain += u32::from(self.bits.has(UNKNOWN, idx % w, idx / w));
    }

    #[inline]
    fn blocks(&self, oct: &Octant, d: i64, c: i64) -> bool {
        let cell = oct.cell(d, c);
        self.bits.has(OCCUPIED, cell.x as usize, cell.y as usize)
    }

    #[inline]
    fn row(&mut self, oct: &Octant, d: i64, e: (i64, i64), v: (i64, i64), runs: &mut Runs) {
        let (words, base) = line(self.bits, oct, d);
        if v.0 <= v.1 {
            let (a, b) = span(oct, base, v.0, v.1);
            for (k, word) in words.iter().enumerate().take(b / 64 + 1).skip(a / 64) {
                // Words wholly unknown or wholly known within the stretch are common (open
                // unexplored space, the known interior) and need no popcount, which the
                // baseline x86-64 target has no instruction for.
                let mask = stretch_mask(k, a, b);
                let m = word[UNKNOWN] & mask;
                self.gain += if m == 0 {
                    0
                } else if m == mask {
                    (b.min(k * 64 + 63) + 1 - a.max(k * 64)) as u32
                } else {
                    m.count_ones()
                };
            }
        }
        // Blocking columns in ascending order: ascending positions when the octant's
        // columns run forward along the line, descending ones when they run backward.
        let (a, b) = span(oct, base, e.0, e.1);
        if oct.minor > 0 {
            for k in a / 64..=b / 64 {
                let mut m = masked(words, OCCUPIED, k, a, b);
                while m != 0 {
                    let p = (k * 64 + m.trailing_zeros() as usize) as i64;
                    push_run(runs, p - base, p - base);
                    m &= m - 1;
                }
            }
        } else {
            for k in (a / 64..=b / 64).rev() {
                let mut m = masked(words, OCCUPIED, k, a, b);
                while m != 0 {
                    let top = 63 - m.leading_zeros() as usize;
                    let p = (k * 64 + top) as i64;
                    push_run(runs, base - p, base - p);
                    m &= !(1u64 << top);
                }
            }
        }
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
        assert!(bits.has(OCCUPIED, 69, 0) && bits.has(OCCUPIED, 0, 2));
        assert!(!bits.has(UNKNOWN, 5, 0) && bits.has(UNKNOWN, 6, 0));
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
    }
}
