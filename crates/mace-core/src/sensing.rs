//! The 360° LiDAR: which cells a robot observes from where it stands, and the belief update,
//! plus the information-gain estimate planners use to score frontiers.
//!
//! A cell is observed when it lies within range and the segment between the two cell centres
//! touches no occupied cell before it (an occupied cell that stops a ray is itself observed),
//! exactly [`crate::visibility`]'s visible set on the ground truth.

use crate::grid::{Belief, BeliefGrid, Cell, Truth, TruthGrid};
use crate::visibility::{FovScratch, for_each_visible_idx};

/// Updates `belief` with everything visible from `pos` within `range_cells`, copying the true
/// state of each newly observed cell. Calls `on_new(cell_idx, state)` for every cell that was
/// unknown before, and returns how many there were.
///
/// Cells already known are left alone: they already equal the truth, since beliefs never
/// contradict it.
///
/// # Complexity
/// `O(V + B + range)` for the `V` visible cells (see [`crate::visibility`]); the belief update
/// is `O(1)` per visible cell. No allocation once `scratch` has grown.
pub fn sense(
    truth: &TruthGrid,
    belief: &mut BeliefGrid,
    pos: Cell,
    range_cells: f64,
    scratch: &mut FovScratch,
    mut on_new: impl FnMut(usize, Belief),
) -> usize {
    debug_assert_eq!(truth.geometry(), belief.geometry());
    let geom = *truth.geometry();
    let truth_cells = truth.cells();
    // Work on the slices, so that the compiler need not reload the belief's buffer pointer
    // after every store into it.
    let belief_cells = belief.cells_mut();
    let mut n_new = 0;
    for_each_visible_idx(
        pos,
        range_cells,
        &geom,
        |i| truth_cells[i] == Truth::Occupied,
        scratch,
        |i| {
            if belief_cells[i] == Belief::Unknown {
                let state = Belief::from(truth_cells[i]);
                belief_cells[i] = state;
                n_new += 1;
                on_new(i, state);
            }
        },
    );
    n_new
}

/// Information gain of standing at `pos`: the number of unknown belief cells the LiDAR would
/// observe from there if unknown cells were transparent and known-occupied cells opaque
/// (cells outside the map are opaque).
///
/// # Complexity
/// `O(V + B + range)` for the `V` cells visible under that optimistic model.
pub fn information_gain(
    belief: &BeliefGrid,
    pos: Cell,
    range_cells: f64,
    scratch: &mut FovScratch,
) -> u32 {
    let cells = belief.cells();
    let mut gain = 0u32;
    for_each_visible_idx(
        pos,
        range_cells,
        belief.geometry(),
        |i| cells[i] == Belief::Occupied,
        scratch,
        |i| gain += u32::from(cells[i] == Belief::Unknown),
    );
    gain
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Grid, GridGeometry};
    use proptest::prelude::*;

    fn truth_from_bits(w: u32, h: u32, seed: u64, density: u64) -> TruthGrid {
        let geom = GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap();
        let mut s = seed | 1;
        let cells = (0..geom.len())
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                if s % 100 < density { Truth::Occupied } else { Truth::Free }
            })
            .collect();
        Grid::from_cells(geom, cells).unwrap()
    }

    #[test]
    fn sensing_reports_each_new_cell_once() {
        let truth = truth_from_bits(20, 20, 7, 20);
        let mut belief = BeliefGrid::unknown(*truth.geometry());
        let mut scratch = FovScratch::new();
        let pos = (0..400).map(|i| truth.geometry().cell(i)).find(|&c| truth.is_free(c)).unwrap();
        let mut seen = Vec::new();
        let n = sense(&truth, &mut belief, pos, 8.0, &mut scratch, |i, _| seen.push(i));
        assert_eq!(n, seen.len());
        assert!(n > 0);
        // A second scan from the same place learns nothing new.
        assert_eq!(sense(&truth, &mut belief, pos, 8.0, &mut scratch, |_, _| ()), 0);
    }

    #[test]
    fn gain_counts_unknown_cells_through_unknown_space() {
        let geom = GridGeometry::new(9, 1, 1.0, [0.0, 0.0]).unwrap();
        let mut belief = BeliefGrid::unknown(geom);
        belief.set(4, Belief::Free);
        belief.set(6, Belief::Occupied);
        let mut scratch = FovScratch::new();
        // From cell 4: unknown 0..=3 and 5 are seen; 6 is known occupied and hides 7, 8.
        assert_eq!(information_gain(&belief, Cell::new(4, 0), 10.0, &mut scratch), 5);
        assert_eq!(information_gain(&belief, Cell::new(4, 0), 1.0, &mut scratch), 2);
    }

    proptest! {
        #[test]
        fn sensing_never_contradicts_truth(
            seed in any::<u64>(), density in 0u64..50, range in 0.0f64..15.0,
            moves in proptest::collection::vec((0i32..24, 0i32..24), 1..6),
        ) {
            let truth = truth_from_bits(24, 24, seed, density);
            let mut belief = BeliefGrid::unknown(*truth.geometry());
            let mut scratch = FovScratch::new();
            for (x, y) in moves {
                let pos = Cell::new(x, y);
                if !truth.is_free(pos) {
                    continue;
                }
                sense(&truth, &mut belief, pos, range, &mut scratch, |_, _| ());
                prop_assert_eq!(belief.get(pos), Some(Belief::Free));
            }
            for i in 0..truth.len() {
                match (belief.at(i), truth.at(i)) {
                    (Belief::Free, Truth::Occupied) | (Belief::Occupied, Truth::Free) => {
                        prop_assert!(false, "cell {i} contradicts truth");
                    }
                    _ => {}
                }
            }
        }
    }
}
