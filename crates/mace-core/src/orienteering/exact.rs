//! Exact VOP by dynamic programming over subsets of prize nodes (Held–Karp style), for
//! instances of up to [`EXACT_MAX_PRIZE_NODES`] prize nodes. It exists to check the
//! heuristic and to let users verify a plan; the simulation does not call it.

use super::{RouteKind, Solution, VopError, VopInstance, compare_routes};
use std::cmp::Ordering;

/// Most prize nodes [`solve_exact`] accepts: `2^16 · 16` table entries (about 9 MB), well
/// under a second in release. Twelve is instantaneous even in debug builds.
pub const EXACT_MAX_PRIZE_NODES: usize = 16;

/// Marks a table entry whose path starts at the source (no predecessor prize node).
const FROM_SOURCE: u8 = u8::MAX;

/// The optimal route: highest prize, then shortest, then lexicographically smallest node
/// sequence, over every sink and every subset and order of prize nodes. `Ok(None)` when no
/// route fits the budget.
///
/// `best[S][j]` is the shortest path that leaves the source, visits exactly the prize nodes
/// in `S` and ends at node `j ∈ S`; among equally short paths it keeps the lexicographically
/// smallest, which is enough because two paths with the same `(S, j)` differ only in their
/// prefix. Partial paths already over budget are dropped (distances are non-negative).
///
/// # Errors
/// [`VopError::TooManyPrizeNodes`] above [`EXACT_MAX_PRIZE_NODES`] prize nodes.
///
/// # Complexity
/// `O(2^m · m · (m + s))` time and `O(2^m · m)` memory for `m` prize nodes and `s` sinks.
pub fn solve_exact(instance: &VopInstance) -> Result<Option<Solution>, VopError> {
    let nodes = instance.prize_nodes();
    let m = nodes.len();
    if m > EXACT_MAX_PRIZE_NODES {
        return Err(VopError::TooManyPrizeNodes { count: m, max: EXACT_MAX_PRIZE_NODES });
    }
    let source = instance.source();
    let subsets = 1usize << m;
    let mut best = vec![f64::INFINITY; subsets * m];
    let mut pred = vec![FROM_SOURCE; subsets * m];
    for (j, &v) in nodes.iter().enumerate() {
        best[(1 << j) * m + j] = instance.dist(source, v);
    }
    let mut prefix_a = Vec::new();
    let mut prefix_b = Vec::new();
    for set in 1..subsets {
        for last in 0..m {
            let here = best[set * m + last];
            if set & (1 << last) == 0 || !instance.fits(here) {
                continue;
            }
            for next in 0..m {
                if set & (1 << next) != 0 {
                    continue;
                }
                let grown = here + instance.dist(nodes[last], nodes[next]);
                if !instance.fits(grown) {
                    continue;
                }
                let slot = (set | (1 << next)) * m + next;
                let take = match grown.total_cmp(&best[slot]) {
                    Ordering::Less => true,
                    Ordering::Greater => false,
                    // Equal length: keep the lexicographically smaller prefix. Both prefixes
                    // cover `set`; the incumbent ends at `pred[slot]`.
                    Ordering::Equal => {
                        path(nodes, &pred, m, set, last, &mut prefix_a);
                        path(nodes, &pred, m, set, usize::from(pred[slot]), &mut prefix_b);
                        prefix_a < prefix_b
                    }
                };
                if take {
                    best[slot] = grown;
                    // `m ≤ 16`, so the index fits.
                    pred[slot] = last as u8;
                }
            }
        }
    }

    // Prize of every subset, summed in a fixed order.
    let mut set_prize = vec![0.0; subsets];
    for set in 1..subsets {
        let low = set.trailing_zeros() as usize;
        set_prize[set] = set_prize[set & (set - 1)] + instance.prizes()[nodes[low]];
    }

    let mut winner: Option<(f64, f64, Vec<usize>)> = None;
    let mut candidate = Vec::new();
    let mut consider = |prize: f64, length: f64, route: &mut dyn FnMut(&mut Vec<usize>)| {
        if !instance.fits(length) {
            return;
        }
        let better = match &winner {
            None => true,
            Some((wp, wl, wr)) => match wp.total_cmp(&prize).then(length.total_cmp(wl)) {
                Ordering::Less => true,
                Ordering::Greater => false,
                Ordering::Equal => {
                    route(&mut candidate);
                    compare_routes(prize, length, &candidate, *wp, *wl, wr) == Ordering::Less
                }
            },
        };
        if better {
            route(&mut candidate);
            winner = Some((prize, length, candidate.clone()));
        }
    };
    for &sink in instance.sinks() {
        consider(0.0, instance.dist(source, sink), &mut |out| {
            out.clear();
            out.extend([source, sink]);
        });
        for set in 1..subsets {
            for last in 0..m {
                if set & (1 << last) == 0 {
                    continue;
                }
                let length = best[set * m + last] + instance.dist(nodes[last], sink);
                consider(set_prize[set], length, &mut |out| {
                    path(nodes, &pred, m, set, last, out);
                    out.insert(0, source);
                    out.push(sink);
                });
            }
        }
    }
    Ok(winner.map(|(_, length, route)| Solution {
        kind: RouteKind::Budgeted,
        prize: instance.route_prize(&route),
        length,
        route,
    }))
}

/// The prize nodes of the table path for `(set, last)`, in visiting order, into `out`.
fn path(nodes: &[usize], pred: &[u8], m: usize, set: usize, last: usize, out: &mut Vec<usize>) {
    out.clear();
    let (mut set, mut last) = (set, last);
    loop {
        out.push(nodes[last]);
        let p = pred[set * m + last];
        set &= !(1 << last);
        if p == FROM_SOURCE || set == 0 {
            break;
        }
        last = usize::from(p);
    }
    out.reverse();
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every route, by brute force over all ordered subsets: the definition `solve_exact`
    /// must agree with.
    fn brute_force(inst: &VopInstance) -> Option<(f64, f64, Vec<usize>)> {
        fn extend(
            inst: &VopInstance,
            route: &mut Vec<usize>,
            used: &mut Vec<bool>,
            best: &mut Option<(f64, f64, Vec<usize>)>,
        ) {
            for &sink in inst.sinks() {
                route.push(sink);
                let length = inst.route_length(route);
                if inst.fits(length) {
                    let prize = inst.route_prize(route);
                    let better = best.as_ref().is_none_or(|(bp, bl, br)| {
                        compare_routes(prize, length, route, *bp, *bl, br) == Ordering::Less
                    });
                    if better {
                        *best = Some((prize, length, route.clone()));
                    }
                }
                route.pop();
            }
            for (k, &v) in inst.prize_nodes().iter().enumerate() {
                if !used[k] {
                    used[k] = true;
                    route.push(v);
                    extend(inst, route, used, best);
                    route.pop();
                    used[k] = false;
                }
            }
        }
        let mut best = None;
        let mut used = vec![false; inst.prize_nodes().len()];
        extend(inst, &mut vec![inst.source()], &mut used, &mut best);
        best
    }

    fn grid_instance(budget: f64, prizes: &[f64]) -> VopInstance {
        // A 3 x 3 lattice of unit spacing: plenty of equal-length ties.
        let pts: Vec<[f64; 2]> = (0..9).map(|i| [f64::from(i % 3), f64::from(i / 3)]).collect();
        let mut all = vec![0.0];
        all.extend_from_slice(prizes);
        all.resize(9, 0.0);
        VopInstance::from_coordinates(&pts, 0, vec![8, 7], all, budget).unwrap()
    }

    #[test]
    fn agrees_with_brute_force_including_tie_breaks() {
        for budget in [0.0, 2.0, 3.5, 4.0, 5.0, 6.5, 9.0, 100.0] {
            for prizes in [
                vec![1.0; 6],
                vec![1.0, 2.0, 1.0, 2.0, 1.0, 0.0],
                vec![3.0, 0.0, 0.0, 1.0, 1.0, 1.0],
            ] {
                let inst = grid_instance(budget, &prizes);
                let exact = solve_exact(&inst).unwrap();
                let brute = brute_force(&inst);
                match (exact, brute) {
                    (None, None) => {}
                    (Some(e), Some((bp, bl, br))) => {
                        assert_eq!(e.route, br, "budget {budget}, prizes {prizes:?}");
                        assert_eq!((e.prize, e.length), (bp, bl));
                        assert!(inst.is_valid_route(&e.route));
                    }
                    (e, b) => panic!("budget {budget}: exact {e:?}, brute force {b:?}"),
                }
            }
        }
    }

    #[test]
    fn infeasible_gives_none_and_too_large_is_refused() {
        let inst = grid_instance(1.0, &[1.0; 6]);
        assert_eq!(solve_exact(&inst), Ok(None));
        let n = EXACT_MAX_PRIZE_NODES + 3;
        let pts: Vec<[f64; 2]> = (0..n).map(|i| [i as f64, 0.0]).collect();
        let mut prizes = vec![1.0; n];
        prizes[0] = 0.0;
        prizes[n - 1] = 0.0;
        let inst = VopInstance::from_coordinates(&pts, 0, vec![n - 1], prizes, 1e3).unwrap();
        assert_eq!(
            solve_exact(&inst),
            Err(VopError::TooManyPrizeNodes {
                count: EXACT_MAX_PRIZE_NODES + 1,
                max: EXACT_MAX_PRIZE_NODES
            })
        );
    }
}
