//! The greedy region auction of Algorithm 2 (`UpdateRegions`) for a subteam in
//! communication, and its single-robot form (a subteam of one).
//!
//! The subteam's previous regions are released first (the caller simply does not pass them
//! as claims). Each round, every robot still without a region bids its best `U_region` over
//! the regions still free; the highest bid wins (ties: lower robot index, then lower region
//! index), and the won region becomes a claim that repels later bidders through the spread
//! term. Regions are exclusive while any is left unassigned, so two robots in communication
//! get different regions whenever at least two exist; only when a subteam has more robots
//! than regions do the extra robots bid over all regions again.

use crate::grid::Cell;
use crate::regions::Region;
use crate::utility::{RegionWeights, argmax, region_utilities, spread};

/// Runs the auction. `dist[k][q]` is bidder `k`'s path distance to region `q`'s point
/// (non-finite = unreachable); `claims` are the region points claimed by robots outside the
/// subteam (from stored plans). Returns the won region per bidder (`None` if it could reach
/// none), in bidder order.
///
/// # Complexity
/// `O(|S|² · |Q|)` for `|S|` bidders and `|Q|` regions.
pub fn auction_regions(
    regions: &[Region],
    dist: &[&[f64]],
    claims: &[Cell],
    weights: &RegionWeights,
) -> Vec<Option<usize>> {
    let n_bidders = dist.len();
    let mut won: Vec<Option<usize>> = vec![None; n_bidders];
    let mut done = vec![false; n_bidders];
    let mut taken = vec![false; regions.len()];
    let mut claimed: Vec<Cell> = claims.to_vec();
    let gains: Vec<f64> = regions.iter().map(|r| r.gain).collect();
    let (mut d, mut s, mut u) = (Vec::new(), Vec::new(), Vec::new());
    for _round in 0..n_bidders {
        let all_taken = taken.iter().all(|&t| t);
        let mut best: Option<(f64, usize, usize)> = None;
        for k in 0..n_bidders {
            if done[k] {
                continue;
            }
            d.clear();
            s.clear();
            for (q, r) in regions.iter().enumerate() {
                let available = all_taken || !taken[q];
                d.push(if available { dist[k][q] } else { f64::INFINITY });
                s.push(spread(r.point, &claimed));
            }
            region_utilities(&d, &gains, &s, weights, &mut u);
            if let Some(q) = argmax(&u) {
                let bid = u[q];
                if best.is_none_or(|(b, _, _)| bid > b) {
                    best = Some((bid, k, q));
                }
            }
        }
        let Some((_, k, q)) = best else { break };
        won[k] = Some(q);
        done[k] = true;
        taken[q] = true;
        claimed.push(regions[q].point);
    }
    won
}

#[cfg(test)]
mod tests {
    use super::*;

    fn region(x: i32, gain: f64) -> Region {
        Region { point: Cell::new(x, 0), weight: 1, gain, members: 1 }
    }

    #[test]
    fn two_robots_get_different_regions() {
        // Both robots prefer region 0 (close and rich); one must take region 1.
        let regions = [region(0, 10.0), region(50, 5.0)];
        let d0 = [1.0, 50.0];
        let d1 = [2.0, 48.0];
        let won = auction_regions(&regions, &[&d0, &d1], &[], &RegionWeights::default());
        assert_eq!(won.iter().flatten().count(), 2);
        assert_ne!(won[0], won[1]);
        assert_eq!(won[0], Some(0), "robot 0 bids higher for region 0");
    }

    #[test]
    fn single_robot_and_shared_regions() {
        let regions = [region(0, 1.0)];
        let d = [3.0];
        assert_eq!(auction_regions(&regions, &[&d], &[], &RegionWeights::default()), vec![Some(0)]);
        // More robots than regions: everyone still gets one.
        let won = auction_regions(&regions, &[&d, &d], &[], &RegionWeights::default());
        assert_eq!(won, vec![Some(0), Some(0)]);
        // Unreachable regions are never won.
        let inf = [f64::INFINITY];
        assert_eq!(auction_regions(&regions, &[&inf], &[], &RegionWeights::default()), vec![None]);
    }

    #[test]
    fn outside_claims_repel() {
        let regions = [region(0, 1.0), region(20, 1.0)];
        let d = [5.0, 5.0];
        let w = RegionWeights { distance: 1.0, gain: 1.0, spread: 1.0 };
        let won = auction_regions(&regions, &[&d], &[Cell::new(1, 0)], &w);
        assert_eq!(won, vec![Some(1)]);
    }
}
