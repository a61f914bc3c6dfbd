//! The utilities of default exploration (paper Sec. IV-A, SPEC.md §4): `U_region` for
//! exploration regions and `U_front` for frontiers, every term normalised by its maximum
//! over the current candidate set.
//!
//! - `d`: path distance from the robot (one Dijkstra pass for all candidates);
//! - `g`: information gain;
//! - `s`: spread, the Euclidean distance to the nearest point claimed by another robot
//!   (0 for every candidate when nothing is claimed);
//! - `r`: region alignment `d(f, q_i) − d_i(q_i)`, positive when `f` leads away from the
//!   robot's region, normalised by its largest magnitude so it lies in `[−1, 1]`.
//!
//! Candidates with a non-finite distance are unreachable: their utility is `−∞` and they are
//! left out of the normalisation.

use crate::grid::Cell;
use serde::{Deserialize, Serialize};

/// Weights of `U_region = −α_d·d + α_g·g + α_s·s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RegionWeights {
    /// `α_d`, weight of the normalised travel distance (≥ 0).
    pub distance: f64,
    /// `α_g`, weight of the normalised information gain (≥ 0).
    pub gain: f64,
    /// `α_s`, weight of the normalised spread from other robots' regions (≥ 0).
    pub spread: f64,
}

impl Default for RegionWeights {
    fn default() -> Self {
        Self { distance: 1.0, gain: 0.5, spread: 1.0 }
    }
}

/// Weights of `U_front = −β_d·d + β_g·g − β_r·r + β_s·s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FrontierWeights {
    /// `β_d`, weight of the normalised travel distance (≥ 0).
    pub distance: f64,
    /// `β_g`, weight of the normalised information gain (≥ 0).
    pub gain: f64,
    /// `β_r`, weight of the normalised region alignment (≥ 0).
    pub alignment: f64,
    /// `β_s`, weight of the normalised spread from other robots' frontiers (≥ 0).
    pub spread: f64,
}

impl Default for FrontierWeights {
    fn default() -> Self {
        Self { distance: 1.0, gain: 0.3, alignment: 0.5, spread: 0.3 }
    }
}

/// Euclidean distance (cells) from `p` to the nearest of `claimed`, or 0 if none is claimed.
pub fn spread(p: Cell, claimed: &[Cell]) -> f64 {
    claimed.iter().map(|&c| c.dist2_cells(p)).min().map_or(0.0, |d2| (d2 as f64).sqrt())
}

fn max_finite(values: impl Iterator<Item = f64>) -> f64 {
    values.filter(|v| v.is_finite()).fold(0.0, |m, v| m.max(v))
}

#[inline]
fn norm(v: f64, max: f64) -> f64 {
    if max > 0.0 { v / max } else { 0.0 }
}

/// `U_region` for each candidate, written to `out`. Slices are per candidate: path distance
/// `d` (non-finite = unreachable), gain `g`, spread `s`.
///
/// # Complexity
/// `O(n)`.
pub fn region_utilities(d: &[f64], g: &[f64], s: &[f64], w: &RegionWeights, out: &mut Vec<f64>) {
    let reachable = |k: usize| d[k].is_finite();
    let n = d.len();
    let dmax = max_finite(d.iter().copied());
    let gmax = max_finite((0..n).filter(|&k| reachable(k)).map(|k| g[k]));
    let smax = max_finite((0..n).filter(|&k| reachable(k)).map(|k| s[k]));
    out.clear();
    out.extend((0..n).map(|k| {
        if !reachable(k) {
            return f64::NEG_INFINITY;
        }
        -w.distance * norm(d[k], dmax) + w.gain * norm(g[k], gmax) + w.spread * norm(s[k], smax)
    }));
}

/// The distance-free part of `U_front` for each candidate (what the orienteering prize is
/// built from), and the full `U_front`, written to `without_d` and `full`. `r` is the region
/// alignment (use 0 for every candidate when the robot has no region).
///
/// # Complexity
/// `O(n)`.
pub fn frontier_utilities(
    d: &[f64],
    g: &[f64],
    r: &[f64],
    s: &[f64],
    w: &FrontierWeights,
    without_d: &mut Vec<f64>,
    full: &mut Vec<f64>,
) {
    let n = d.len();
    let reachable = |k: usize| d[k].is_finite();
    let dmax = max_finite(d.iter().copied());
    let gmax = max_finite((0..n).filter(|&k| reachable(k)).map(|k| g[k]));
    let rmax = max_finite((0..n).filter(|&k| reachable(k)).map(|k| r[k].abs()));
    let smax = max_finite((0..n).filter(|&k| reachable(k)).map(|k| s[k]));
    without_d.clear();
    full.clear();
    for k in 0..n {
        if !reachable(k) {
            without_d.push(f64::NEG_INFINITY);
            full.push(f64::NEG_INFINITY);
            continue;
        }
        let r_k = if r[k].is_finite() { norm(r[k], rmax) } else { 1.0 };
        let u = w.gain * norm(g[k], gmax) - w.alignment * r_k + w.spread * norm(s[k], smax);
        without_d.push(u);
        full.push(u - w.distance * norm(d[k], dmax));
    }
}

/// Index of the largest finite value (ties: lowest index), or `None`.
pub fn argmax(values: &[f64]) -> Option<usize> {
    values
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .fold(None, |best: Option<(usize, f64)>, (k, &v)| match best {
            Some((_, bv)) if v.total_cmp(&bv).is_le() => best,
            _ => Some((k, v)),
        })
        .map(|(k, _)| k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn terms_are_normalised_and_unreachable_excluded() {
        let w = RegionWeights { distance: 1.0, gain: 1.0, spread: 0.0 };
        let mut out = Vec::new();
        region_utilities(&[10.0, 5.0, f64::INFINITY], &[2.0, 4.0, 100.0], &[0.0; 3], &w, &mut out);
        assert_eq!(out[0], -1.0 + 0.5);
        assert_eq!(out[1], -0.5 + 1.0);
        assert_eq!(out[2], f64::NEG_INFINITY);
        assert_eq!(argmax(&out), Some(1));
    }

    #[test]
    fn alignment_penalises_leading_away() {
        let w = FrontierWeights { distance: 0.0, gain: 0.0, alignment: 1.0, spread: 0.0 };
        let (mut a, mut b) = (Vec::new(), Vec::new());
        frontier_utilities(&[1.0, 1.0], &[0.0, 0.0], &[-4.0, 2.0], &[0.0, 0.0], &w, &mut a, &mut b);
        assert_eq!(a, vec![1.0, -0.5]);
        assert_eq!(argmax(&b), Some(0));
    }

    #[test]
    fn spread_is_zero_without_claims() {
        assert_eq!(spread(Cell::new(3, 4), &[]), 0.0);
        assert_eq!(spread(Cell::new(3, 4), &[Cell::new(0, 0), Cell::new(3, 5)]), 1.0);
    }

    #[test]
    fn argmax_ties_take_the_lowest_index() {
        assert_eq!(argmax(&[1.0, 3.0, 3.0]), Some(1));
        assert_eq!(argmax(&[f64::NEG_INFINITY]), None);
    }
}
