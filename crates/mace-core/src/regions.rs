//! Exploration regions (`mergeFrontierRegions`): frontiers clustered by the distance between
//! their representatives, each region summarised by one point, a weight and a gain.
//!
//! Clustering is leader-based and deterministic: frontiers are taken largest first (ties:
//! lower index); each joins the region whose leader representative is nearest and within
//! `radius_cells`, or founds a new region. Unlike single-linkage this cannot chain a whole
//! map into one region, and a region's spread is bounded by `2 · radius`. A region's point
//! is the member representative nearest to the members' centroid (mean of the member
//! representatives; ties: lower frontier index). A region's gain is the **sum** of its
//! frontiers' gains (cheaper than the size of the union of their visible sets, which would
//! need a fresh ray cast per region; overlapping frontiers are counted twice).

use crate::frontier::Frontier;
use crate::grid::Cell;

/// One exploration region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Region {
    /// The region point: one member frontier's representative.
    pub point: Cell,
    /// Number of frontier cells over all members.
    pub weight: u32,
    /// Sum of the members' information gains.
    pub gain: f64,
    /// Number of member frontiers.
    pub members: u32,
}

/// Clusters `frontiers` (with one gain each) into regions, written to `out`; `region_of[f]`
/// receives the region index of frontier `f`. Region order is the order in which their
/// leaders were taken (largest frontier first), so it is deterministic.
///
/// # Complexity
/// `O(F log F + F · R)` for `F` frontiers and `R` regions.
pub fn merge_frontier_regions(
    frontiers: &[Frontier],
    gains: &[f64],
    radius_cells: f64,
    out: &mut Vec<Region>,
    region_of: &mut Vec<u32>,
) {
    debug_assert_eq!(frontiers.len(), gains.len());
    out.clear();
    region_of.clear();
    region_of.resize(frontiers.len(), 0);
    let mut order: Vec<u32> = (0..frontiers.len() as u32).collect();
    order.sort_by(|&a, &b| {
        frontiers[b as usize].size.cmp(&frontiers[a as usize].size).then(a.cmp(&b))
    });
    let r2 = radius_cells * radius_cells;
    let mut leaders: Vec<Cell> = Vec::new();
    for &f in &order {
        let rep = frontiers[f as usize].rep;
        let nearest = leaders
            .iter()
            .enumerate()
            .map(|(k, l)| (l.dist2_cells(rep), k))
            .filter(|&(d2, _)| d2 as f64 <= r2)
            .min();
        let k = match nearest {
            Some((_, k)) => k,
            None => {
                leaders.push(rep);
                leaders.len() - 1
            }
        };
        region_of[f as usize] = k as u32;
    }
    // Centroids of member representatives, then the member nearest to it.
    let mut sums = vec![[0.0f64; 2]; leaders.len()];
    let mut counts = vec![0u32; leaders.len()];
    for (f, &k) in region_of.iter().enumerate() {
        let rep = frontiers[f].rep;
        sums[k as usize][0] += f64::from(rep.x);
        sums[k as usize][1] += f64::from(rep.y);
        counts[k as usize] += 1;
    }
    out.extend(leaders.iter().map(|&l| Region { point: l, weight: 0, gain: 0.0, members: 0 }));
    let mut best = vec![f64::INFINITY; leaders.len()];
    for (f, &k) in region_of.iter().enumerate() {
        let k = k as usize;
        let n = f64::from(counts[k]);
        let (cx, cy) = (sums[k][0] / n, sums[k][1] / n);
        let rep = frontiers[f].rep;
        let d2 = (f64::from(rep.x) - cx).powi(2) + (f64::from(rep.y) - cy).powi(2);
        // Frontiers are visited in index order, so a strict `<` keeps the lower index on ties.
        if d2 < best[k] {
            best[k] = d2;
            out[k].point = rep;
        }
        out[k].weight += frontiers[f].size;
        out[k].gain += gains[f];
        out[k].members += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frontier(x: i32, y: i32, size: u32) -> Frontier {
        Frontier { rep: Cell::new(x, y), size, centroid: [f64::from(x), f64::from(y)] }
    }

    #[test]
    fn nearby_frontiers_share_a_region() {
        let f = [frontier(0, 0, 3), frontier(4, 0, 5), frontier(30, 0, 2), frontier(2, 1, 1)];
        let (mut out, mut of) = (Vec::new(), Vec::new());
        merge_frontier_regions(&f, &[1.0, 2.0, 3.0, 4.0], 5.0, &mut out, &mut of);
        assert_eq!(out.len(), 2);
        assert_eq!(of, vec![0, 0, 1, 0]);
        assert_eq!(out[0].weight, 9);
        assert_eq!(out[0].gain, 7.0);
        assert_eq!(out[0].members, 3);
        // Members' centroid (2, 1/3): the nearest member representative is (2, 1).
        assert_eq!(out[0].point, Cell::new(2, 1));
        assert_eq!(out[1].point, Cell::new(30, 0));
    }

    #[test]
    fn clustering_does_not_chain() {
        // A line of frontiers 4 apart with radius 5: single linkage would merge all of them.
        let f: Vec<Frontier> = (0..10).map(|k| frontier(4 * k, 0, 1)).collect();
        let (mut out, mut of) = (Vec::new(), Vec::new());
        merge_frontier_regions(&f, &[0.0; 10], 5.0, &mut out, &mut of);
        assert!(out.len() >= 4, "got {} regions", out.len());
    }
}
