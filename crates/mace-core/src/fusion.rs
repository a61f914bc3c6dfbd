//! Map fusion: merging one robot's belief into another's, cell by cell, with
//! occupied > free > unknown, and a count of the cells that changed.
//!
//! Two entry points share one per-cell rule ([`Belief::fuse`]): [`fuse`] over whole grids
//! (`O(map)`), and [`fuse_cells`] over a list of cells, which the simulation uses with each
//! robot's append-only log of learned cells so an exchange costs only what is new.

use crate::grid::{Belief, BeliefGrid};

/// Fuses all of `src` into `dst`. Calls `on_change(cell_idx, new_state)` for every cell of
/// `dst` that changed and returns their number.
///
/// # Complexity
/// `O(map)`.
pub fn fuse(
    dst: &mut BeliefGrid,
    src: &BeliefGrid,
    mut on_change: impl FnMut(usize, Belief),
) -> usize {
    debug_assert_eq!(dst.geometry(), src.geometry());
    let mut changed = 0;
    for (i, (d, &s)) in dst.cells_mut().iter_mut().zip(src.cells()).enumerate() {
        let f = d.fuse(s);
        if f != *d {
            *d = f;
            changed += 1;
            on_change(i, f);
        }
    }
    changed
}

/// Fuses only the listed cells of `src` into `dst` (the same rule as [`fuse`]). Calls
/// `on_change` for each cell that changed and returns their number.
///
/// # Complexity
/// `O(cells.len())`.
pub fn fuse_cells(
    dst: &mut BeliefGrid,
    src: &BeliefGrid,
    cells: &[u32],
    mut on_change: impl FnMut(usize, Belief),
) -> usize {
    let mut changed = 0;
    for &i in cells {
        let i = i as usize;
        let (d, s) = (dst.at(i), src.at(i));
        let f = d.fuse(s);
        if f != d {
            dst.set(i, f);
            changed += 1;
            on_change(i, f);
        }
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Grid, GridGeometry};
    use proptest::prelude::*;

    fn arb_belief(n: usize) -> impl Strategy<Value = Vec<u8>> {
        proptest::collection::vec(0u8..3, n)
    }

    fn grid(v: &[u8]) -> BeliefGrid {
        let geom = GridGeometry::new(v.len() as u32, 1, 1.0, [0.0, 0.0]).unwrap();
        let cells = v
            .iter()
            .map(|&b| match b {
                0 => Belief::Unknown,
                1 => Belief::Free,
                _ => Belief::Occupied,
            })
            .collect();
        Grid::from_cells(geom, cells).unwrap()
    }

    proptest! {
        #[test]
        fn fusion_never_loses_a_known_cell(a in arb_belief(40), b in arb_belief(40)) {
            let (mut d, s) = (grid(&a), grid(&b));
            let before = d.clone();
            let mut log = Vec::new();
            let n = fuse(&mut d, &s, |i, _| log.push(i));
            prop_assert_eq!(n, log.len());
            for i in 0..d.len() {
                prop_assert!(d.at(i) >= before.at(i), "cell {} lost knowledge", i);
                prop_assert!(d.at(i) >= s.at(i));
                prop_assert_eq!(d.at(i), before.at(i).max(s.at(i)));
            }
            // Fusing again changes nothing; fusing the listed cells agrees with full fusion.
            prop_assert_eq!(fuse(&mut d.clone(), &s, |_, _| ()), 0);
            let mut e = before.clone();
            let all: Vec<u32> = (0..40).collect();
            prop_assert_eq!(fuse_cells(&mut e, &s, &all, |_, _| ()), n);
            prop_assert_eq!(e, d);
        }
    }
}
