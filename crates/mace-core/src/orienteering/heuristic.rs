//! The VOP heuristic the simulation runs at every communication window. It never returns a
//! route over budget and does not guarantee optimality; [`super::exact`] does, for small
//! instances.
//!
//! For each of the nearest few sinks it builds one route by a local search: cheapest
//! insertion by best prize per added length while the budget allows, alternating with 2-opt
//! on the route's interior and the prize-raising one-for-one exchange. The route is then
//! polished by *drop-and-refill*: each visited node in turn is taken out and kept out while
//! the local search refills the route, then let back in; the result is kept if it is better.
//! The best route over the sinks wins (prize, then length, then node sequence), so the
//! answer is deterministic.
//!
//! On the scored random family of [`super::random`] (14 frontiers, 3 sinks) insertion,
//! 2-opt and exchange alone reach 98.0 % of the optimal prize on the mean and 83.4 % on the
//! worst instance; with drop-and-refill, 99.8 % and 95.6 % (`docs/performance.md`). Tried
//! and left out, because on that family they cost time without raising the worst case:
//! more construction criteria (squared prize, or squared length, per added length), or-opt
//! segment moves, and moving the route's end to a nearer sink.

use super::{RouteKind, Solution, VopInstance, compare_routes};
use std::cmp::Ordering;

/// Parameters of [`solve`] / [`VopWorkspace::solve`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SolveOptions {
    /// How many sinks to build a route for: the `max_sinks` nearest to the source by direct
    /// distance (ties by index); the best of their routes is returned. Corridor points are
    /// close together, so routes to far sinks rarely win and cost a full construction each.
    /// `usize::MAX` tries every sink; 0 counts as 1. Default 3.
    pub max_sinks: usize,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self { max_sinks: 3 }
    }
}

/// Reusable buffers for [`VopWorkspace::solve`], so the simulation's frequent re-solves
/// allocate only the returned route. One per thread; any instance size.
#[derive(Debug, Clone, Default)]
pub struct VopWorkspace {
    /// Route under construction.
    route: Vec<usize>,
    /// Best route found so far.
    best: Vec<usize>,
    /// Copy of `route` before a move, restored if it must be undone.
    saved: Vec<usize>,
    /// The route drop-and-refill tries to beat, restored when a try fails.
    incumbent: Vec<usize>,
    /// `in_route[v]`: node `v` is on `route`. Reset by walking `route`, not the whole vec.
    in_route: Vec<bool>,
    /// `banned[v]`: node `v` may not be inserted or exchanged in (drop-and-refill).
    banned: Vec<bool>,
    /// `pos_of[v]`: index of `v` in `route` (meaningful only while `in_route[v]`).
    pos_of: Vec<usize>,
    /// Cheapest insertion of each unvisited prize node: the route node after which it would
    /// go (`NO_EDGE` if none is known) ...
    ins_after: Vec<usize>,
    /// ... and the length it would add there.
    ins_cost: Vec<f64>,
    /// Per route index `k`: the route length with `route[k]` removed (exchange scratch).
    without: Vec<f64>,
}

/// A 2-opt move must shorten the route by more than this fraction of its length, so
/// rounding noise cannot make the search cycle. Drop-and-refill keeps an equal-prize result
/// only if it is shorter by this fraction too.
const TWO_OPT_RTOL: f64 = 1e-12;

/// Relative room given to rounding when a candidate is screened against the budget; the
/// winner is then checked exactly.
const SCREEN_RTOL: f64 = 1e-9;

/// Added length below which an insertion counts as free when ranking by prize per length
/// (zero-length detours in coincident points, or shortcuts in non-metric matrices).
const MIN_ADDED: f64 = 1e-12;

/// `ins_after` value of a node with no known insertion edge.
const NO_EDGE: usize = usize::MAX;

/// Solves with a fresh workspace; see [`VopWorkspace::solve`].
pub fn solve(instance: &VopInstance, options: &SolveOptions) -> Option<Solution> {
    VopWorkspace::new().solve(instance, options)
}

impl VopWorkspace {
    /// Empty buffers; they grow to the largest instance solved.
    pub fn new() -> Self {
        Self::default()
    }

    /// The best route the heuristic finds, or `None` when it finds none within the budget.
    ///
    /// For each of the [`SolveOptions::max_sinks`] sinks nearest to the source:
    /// 1. start from `source → sink` (if that alone is over budget, from the one-frontier
    ///    route `source → f → sink` with the best prize per length that fits, so a sink
    ///    reachable only through a frontier still counts; if none fits, skip the sink);
    /// 2. insert, one at a time, the unvisited prize node with the highest prize per added
    ///    length at its cheapest position, among those that keep the route within budget,
    ///    until none fits;
    /// 3. run 2-opt (best improvement, source and sink fixed); if it shortened the route, go
    ///    back to 2;
    /// 4. try the best *exchange*: one route node out, an unvisited node of higher prize in
    ///    at its cheapest position, within budget. If one exists, apply it and go back to 2;
    /// 5. *drop-and-refill*: for the prize nodes of the route in turn, take the node out,
    ///    run 2–4 with it banned; if that gained prize over the shortened route, run 2–4
    ///    again with the node allowed, and keep the result if it has more prize than the
    ///    route before the drop, or as much and is shorter; otherwise restore the route.
    ///    Go on round the route until every node has failed once in a row.
    ///
    /// The best route over the sinks wins (prize, then length, then node sequence). Every
    /// length compared against the budget is summed afresh in route order, so the answer is
    /// within budget exactly, not up to rounding.
    ///
    /// # Complexity
    /// With `m` prize nodes, `r ≤ m + 2` nodes on the route and `s` sinks tried: an
    /// insertion costs `O(m + r)` thanks to cached cheapest positions (an `O(r)` rescan for
    /// the few nodes whose cached edge was split), a 2-opt move `O(r²)`, an exchange pass
    /// and each cache refresh `O(m·r)`. One run of 2–4 is in practice `O(m·r)` per
    /// exchange; drop-and-refill runs one to two of them per node tried, `r` tries per
    /// improvement it keeps, and each kept change raises the prize or shortens the route,
    /// so it ends. Memory `O(n)` in the workspace, no allocation after warm-up except the
    /// returned route. Timings: `docs/performance.md`.
    pub fn solve(&mut self, instance: &VopInstance, options: &SolveOptions) -> Option<Solution> {
        let n = instance.len();
        self.in_route.clear();
        self.in_route.resize(n, false);
        self.banned.clear();
        self.banned.resize(n, false);
        self.pos_of.resize(n, 0);
        self.ins_after.resize(n, NO_EDGE);
        self.ins_cost.resize(n, f64::INFINITY);
        self.route.clear();
        self.best.clear();
        let mut best: Option<(f64, f64)> = None;
        let tries = options.max_sinks.max(1);
        for &sink in instance.sinks_by_distance().iter().take(tries) {
            let Some(length) = self.start_route(instance, sink) else {
                continue;
            };
            let length = self.improve(instance, length);
            let length = self.drop_and_refill(instance, length);
            offer(instance, &self.route, length, &mut best, &mut self.best);
        }
        let (prize, length) = best?;
        debug_assert!(instance.is_valid_route(&self.best));
        Some(Solution { kind: RouteKind::Budgeted, route: self.best.clone(), prize, length })
    }

    /// Replaces `self.route` by `self.incumbent`, keeping `in_route` in step.
    fn load_incumbent(&mut self) {
        for &v in &self.route {
            self.in_route[v] = false;
        }
        self.route.clone_from(&self.incumbent);
        for &v in &self.route {
            self.in_route[v] = true;
        }
    }

    /// Sets `self.route` to the start route for `sink` (step 1 of [`VopWorkspace::solve`])
    /// and returns its length, or `None` (route emptied) if no start route fits.
    fn start_route(&mut self, inst: &VopInstance, sink: usize) -> Option<f64> {
        for &v in &self.route {
            self.in_route[v] = false;
        }
        self.route.clear();
        let source = inst.source();
        let mut length = inst.dist(source, sink);
        if inst.fits(length) {
            self.route.extend([source, sink]);
        } else {
            let (node, seeded) = best_seed(inst, sink)?;
            self.route.extend([source, node, sink]);
            length = seeded;
        }
        for &v in &self.route {
            self.in_route[v] = true;
        }
        Some(length)
    }

    /// Steps 2–4 of [`VopWorkspace::solve`] on `self.route` (of `length`, within budget):
    /// returns the final length.
    fn improve(&mut self, inst: &VopInstance, mut length: f64) -> f64 {
        loop {
            self.refresh_insertions(inst);
            while let Some(grown) = self.insert_best(inst, length) {
                length = grown;
            }
            if let Some(shorter) = self.two_opt(inst, length) {
                length = shorter;
                continue;
            }
            match self.exchange_best(inst, length) {
                Some(swapped) => length = swapped,
                None => return length,
            }
        }
    }

    /// Drop-and-refill on `self.route` (of `length`): see [`VopWorkspace::solve`]. Returns
    /// the final length; the route is never worse than on entry.
    ///
    /// The nodes are tried round the route, going on from the same index after a kept
    /// change, until every node on the route has failed once in a row. A drop whose refill
    /// (with the node banned) gained no prize over the shortened route is undone at once:
    /// letting the node back in could at best restore the route.
    fn drop_and_refill(&mut self, inst: &VopInstance, mut length: f64) -> f64 {
        let mut prize = inst.route_prize(&self.route);
        let mut k = 1;
        let mut failures = 0;
        while failures + 2 < self.route.len() {
            if k + 1 >= self.route.len() {
                k = 1;
            }
            self.incumbent.clone_from(&self.route);
            let dropped = self.route.remove(k);
            self.in_route[dropped] = false;
            let shortened = inst.route_length(&self.route);
            let mut kept = false;
            // In a non-metric matrix dropping a node may lengthen the route past the budget.
            if inst.fits(shortened) {
                self.banned[dropped] = true;
                let mut refilled = self.improve(inst, shortened);
                self.banned[dropped] = false;
                if inst.route_prize(&self.route) > prize - inst.prizes()[dropped] {
                    refilled = self.improve(inst, refilled);
                    let refilled_prize = inst.route_prize(&self.route);
                    if refilled_prize > prize
                        || (refilled_prize == prize && refilled < length * (1.0 - TWO_OPT_RTOL))
                    {
                        (prize, length) = (refilled_prize, refilled);
                        kept = true;
                    }
                }
            }
            if kept {
                failures = 0;
            } else {
                self.load_incumbent();
                failures += 1;
                k += 1;
            }
        }
        length
    }

    /// Recomputes `pos_of` and every unvisited prize node's cheapest insertion, after the
    /// route changed in a way the incremental update does not follow (2-opt, exchange).
    fn refresh_insertions(&mut self, inst: &VopInstance) {
        for (i, &v) in self.route.iter().enumerate() {
            self.pos_of[v] = i;
        }
        for &node in inst.prize_nodes() {
            if !self.in_route[node] {
                let (pos, added) = cheapest_position(inst, &self.route, node);
                self.ins_after[node] = self.route[pos - 1];
                self.ins_cost[node] = added;
            }
        }
    }

    /// Inserts the best feasible node at its cheapest position and returns the new length,
    /// or `None` when no insertion fits the budget. `length` is the current route length.
    fn insert_best(&mut self, inst: &VopInstance, length: f64) -> Option<f64> {
        #[cfg(debug_assertions)]
        self.check_insertion_cache(inst);
        let prizes = inst.prizes();
        let limit = inst.budget() + SCREEN_RTOL * length.max(1.0);
        loop {
            // Best so far: (prize per length, added length, node).
            let mut best: Option<(f64, f64, usize)> = None;
            for &node in inst.prize_nodes() {
                let added = self.ins_cost[node];
                if self.in_route[node]
                    || self.banned[node]
                    || !added.is_finite()
                    || length + added > limit
                {
                    continue;
                }
                let score = prizes[node] / added.max(MIN_ADDED);
                // Higher ratio wins, then the smaller detour; nodes come in ascending order,
                // so keeping the first on a full tie breaks it by index.
                let wins = best.is_none_or(|(s, a, _)| match score.total_cmp(&s) {
                    Ordering::Greater => true,
                    Ordering::Less => false,
                    Ordering::Equal => added < a,
                });
                if wins {
                    best = Some((score, added, node));
                }
            }
            let (_, _, node) = best?;
            let pos = self.pos_of[self.ins_after[node]] + 1;
            let exact = inserted_length(inst, &self.route, pos, node);
            if !inst.fits(exact) {
                // Only rounding can get here: forget this position and choose again.
                self.ins_after[node] = NO_EDGE;
                self.ins_cost[node] = f64::INFINITY;
                continue;
            }
            let (a, b) = (self.route[pos - 1], self.route[pos]);
            self.route.insert(pos, node);
            self.in_route[node] = true;
            for i in pos..self.route.len() {
                self.pos_of[self.route[i]] = i;
            }
            self.update_insertions(inst, a, node, b);
            return Some(exact);
        }
    }
    /// Follows the insertion of `c` between `a` and `b`: for each unvisited node, the new
    /// edges `a–c` and `c–b` may be cheaper than its cached best; a node whose cached edge
    /// was `a–b` is rescanned. Ties keep the earliest position, as a full rescan would.
    fn update_insertions(&mut self, inst: &VopInstance, a: usize, c: usize, b: usize) {
        let (ac, cb) = (inst.dist(a, c), inst.dist(c, b));
        for &x in inst.prize_nodes() {
            if self.in_route[x] {
                continue;
            }
            if self.ins_after[x] == a {
                let (pos, added) = cheapest_position(inst, &self.route, x);
                self.ins_after[x] = self.route[pos - 1];
                self.ins_cost[x] = added;
                continue;
            }
            let (ax, xc, xb) = (inst.dist(a, x), inst.dist(x, c), inst.dist(x, b));
            let mut best = (self.ins_cost[x], self.ins_after[x], self.slot_of(self.ins_after[x]));
            for (cost, after) in [(ax + xc - ac, a), (xc + xb - cb, c)] {
                let slot = self.pos_of[after];
                if cost < best.0 || (cost == best.0 && slot < best.2) {
                    best = (cost, after, slot);
                }
            }
            self.ins_after[x] = best.1;
            self.ins_cost[x] = best.0;
        }
    }

    /// Debug builds: the incrementally kept cheapest insertions equal a full rescan.
    #[cfg(debug_assertions)]
    fn check_insertion_cache(&self, inst: &VopInstance) {
        for (i, &v) in self.route.iter().enumerate() {
            debug_assert_eq!(self.pos_of[v], i, "pos_of[{v}]");
        }
        for &x in inst.prize_nodes() {
            if self.in_route[x] || self.ins_after[x] == NO_EDGE {
                continue;
            }
            let (pos, added) = cheapest_position(inst, &self.route, x);
            debug_assert_eq!(
                (self.ins_after[x], self.ins_cost[x]),
                (self.route[pos - 1], added),
                "cached insertion of node {x} on route {:?}",
                self.route
            );
        }
    }

    /// Route index of the edge starting at `after`, for tie-breaks (`usize::MAX` if none).
    fn slot_of(&self, after: usize) -> usize {
        if after == NO_EDGE { usize::MAX } else { self.pos_of[after] }
    }

    /// Best-improvement 2-opt on the interior of the route (source and sink stay put).
    /// Returns the new length if the route got strictly shorter, else leaves it unchanged
    /// and returns `None`.
    fn two_opt(&mut self, inst: &VopInstance, length: f64) -> Option<f64> {
        if self.route.len() < 4 {
            return None;
        }
        self.saved.clone_from(&self.route);
        let moved = two_opt_in_place(inst, &mut self.route);
        if !moved {
            return None;
        }
        let shorter = inst.route_length(&self.route);
        if shorter < length {
            Some(shorter)
        } else {
            // The moves' deltas said shorter but re-summing disagrees (rounding): keep the
            // old order so 2-opt never lengthens a route.
            self.route.clone_from(&self.saved);
            None
        }
    }

    /// The best exchange: one route node out, an unvisited node of higher prize in at its
    /// cheapest position in the shortened route, within budget. Ranked by prize gain, then
    /// the shorter result, then the earliest removed position and the smallest node.
    /// Applies it and returns the new length, or `None` (route unchanged) if none fits.
    ///
    /// Each candidate costs `O(1)` after an `O(r)` scan per node: the cheapest position in
    /// the shortened route is either on the new edge that closes the gap or on one of the
    /// node's three cheapest old edges (the gap removes only two of them).
    fn exchange_best(&mut self, inst: &VopInstance, length: f64) -> Option<f64> {
        let r = self.route.len();
        if r < 3 {
            return None;
        }
        let prizes = inst.prizes();
        let limit = inst.budget() + SCREEN_RTOL * length.max(1.0);
        self.without.clear();
        self.without.push(f64::NAN);
        for k in 1..r - 1 {
            let (a, u, b) = (self.route[k - 1], self.route[k], self.route[k + 1]);
            self.without.push(length - inst.dist(a, u) - inst.dist(u, b) + inst.dist(a, b));
        }
        // Best so far: (gain, approximate new length, removed index, node, edge index in
        // the shortened route).
        let mut best: Option<(f64, f64, usize, usize, usize)> = None;
        for &w in inst.prize_nodes() {
            if self.in_route[w] || self.banned[w] {
                continue;
            }
            // The three cheapest old edges for `w`, as (added length, edge index), sorted
            // by cost then index.
            let mut top = [(f64::INFINITY, usize::MAX); 3];
            for (e, pair) in self.route.windows(2).enumerate() {
                let cost =
                    inst.dist(pair[0], w) + inst.dist(w, pair[1]) - inst.dist(pair[0], pair[1]);
                if cost < top[2].0 {
                    top[2] = (cost, e);
                    if top[2].0 < top[1].0 {
                        top.swap(1, 2);
                        if top[1].0 < top[0].0 {
                            top.swap(0, 1);
                        }
                    }
                }
            }
            for k in 1..r - 1 {
                let gain = prizes[w] - prizes[self.route[k]];
                if gain <= 0.0 {
                    continue;
                }
                let (a, b) = (self.route[k - 1], self.route[k + 1]);
                // Edge indices in the shortened route: old edges before `k - 1` keep theirs,
                // the closing edge `a–b` is `k - 1`, old edges after `k` move down by one.
                let mut ins = (inst.dist(a, w) + inst.dist(w, b) - inst.dist(a, b), k - 1);
                if let Some(&(cost, e)) = top.iter().find(|&&(_, e)| e != k - 1 && e != k) {
                    let e = if e < k { e } else { e - 1 };
                    if cost < ins.0 || (cost == ins.0 && e < ins.1) {
                        ins = (cost, e);
                    }
                }
                let new_length = self.without[k] + ins.0;
                if !new_length.is_finite() || new_length > limit {
                    continue;
                }
                let wins = best.is_none_or(|(g, l, bk, bw, _)| {
                    gain.total_cmp(&g)
                        .reverse()
                        .then(new_length.total_cmp(&l))
                        .then(k.cmp(&bk))
                        .then(w.cmp(&bw))
                        == Ordering::Less
                });
                if wins {
                    best = Some((gain, new_length, k, w, ins.1));
                }
            }
        }
        let (_, _, k, w, edge) = best?;
        self.saved.clone_from(&self.route);
        let out = self.route.remove(k);
        self.route.insert(edge + 1, w);
        let exact = inst.route_length(&self.route);
        if !inst.fits(exact) {
            // Only rounding can get here; stop exchanging rather than risk the budget.
            self.route.clone_from(&self.saved);
            return None;
        }
        self.in_route[out] = false;
        self.in_route[w] = true;
        Some(exact)
    }
}

/// Keeps `route` (of `length`) in `store` if it beats `best`, the route `store` holds.
fn offer(
    inst: &VopInstance,
    route: &[usize],
    length: f64,
    best: &mut Option<(f64, f64)>,
    store: &mut Vec<usize>,
) {
    let prize = inst.route_prize(route);
    let better = best.is_none_or(|(best_prize, best_length)| {
        compare_routes(prize, length, route, best_prize, best_length, store) == Ordering::Less
    });
    if better {
        *best = Some((prize, length));
        store.clear();
        store.extend_from_slice(route);
    }
}

/// The position (index in `route`, 1..len) where inserting `node` adds the least length,
/// and that added length. Ties go to the earliest position.
fn cheapest_position(inst: &VopInstance, route: &[usize], node: usize) -> (usize, f64) {
    let mut best = (1, f64::INFINITY);
    for (k, w) in route.windows(2).enumerate() {
        let added = inst.dist(w[0], node) + inst.dist(node, w[1]) - inst.dist(w[0], w[1]);
        if added < best.1 {
            best = (k + 1, added);
        }
    }
    best
}

/// Length of `route` with `node` inserted before index `pos`, summed front to back exactly
/// as [`VopInstance::route_length`] would sum the new route.
fn inserted_length(inst: &VopInstance, route: &[usize], pos: usize, node: usize) -> f64 {
    let mut total = 0.0;
    for (k, w) in route.windows(2).enumerate() {
        if k + 1 == pos {
            total += inst.dist(w[0], node);
            total += inst.dist(node, w[1]);
        } else {
            total += inst.dist(w[0], w[1]);
        }
    }
    total
}

/// The one-frontier route `source → f → sink` with the best prize per length among those
/// within budget: `(f, length)`. Used when the sink alone is out of reach.
fn best_seed(inst: &VopInstance, sink: usize) -> Option<(usize, f64)> {
    let source = inst.source();
    let mut best: Option<(f64, usize, f64)> = None;
    for &f in inst.prize_nodes() {
        let length = inst.dist(source, f) + inst.dist(f, sink);
        if !inst.fits(length) {
            continue;
        }
        let ratio = inst.prizes()[f] / length.max(MIN_ADDED);
        if best.is_none_or(|(r, _, _)| ratio > r) {
            best = Some((ratio, f, length));
        }
    }
    best.map(|(_, f, length)| (f, length))
}

/// Applies best-improvement 2-opt moves to `route[1..len-1]` until none shortens it by more
/// than the rounding tolerance. Returns whether any move was made. The caller re-sums the
/// length: a move's delta is computed on the four edges it changes, which relies on the
/// matrix being symmetric (as [`VopInstance`] guarantees).
///
/// # Complexity
/// `O(r²)` per move on a route of `r` nodes.
pub(crate) fn two_opt_in_place(inst: &VopInstance, route: &mut [usize]) -> bool {
    let r = route.len();
    if r < 4 {
        return false;
    }
    let threshold = -TWO_OPT_RTOL * inst.route_length(route).max(1.0);
    let mut moved = false;
    loop {
        let mut best_delta = threshold;
        let mut best_move = None;
        // Reverse route[i..=j]; edges (i-1, i) and (j, j+1) become (i-1, j) and (i, j+1).
        for i in 1..r - 2 {
            let (a, b) = (route[i - 1], route[i]);
            let ab = inst.dist(a, b);
            for j in (i + 1)..r - 1 {
                let (c, d) = (route[j], route[j + 1]);
                let delta = inst.dist(a, c) + inst.dist(b, d) - ab - inst.dist(c, d);
                if delta < best_delta {
                    best_delta = delta;
                    best_move = Some((i, j));
                }
            }
        }
        let Some((i, j)) = best_move else {
            return moved;
        };
        route[i..=j].reverse();
        moved = true;
    }
}

#[cfg(test)]
mod tests {
    use super::super::exact::solve_exact;
    use super::super::random::scored_instances;
    use super::*;
    use proptest::prelude::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Euclidean instance: node 0 the source, the last `sinks` nodes the sinks, prizes in
    /// between.
    fn euclidean(points: &[[f64; 2]], prizes: &[f64], sinks: usize, budget: f64) -> VopInstance {
        let n = points.len();
        let mut all = vec![0.0];
        all.extend_from_slice(prizes);
        all.resize(n, 0.0);
        VopInstance::from_coordinates(points, 0, ((n - sinks)..n).collect(), all, budget).unwrap()
    }

    /// Random metric matrix: random symmetric weights closed under shortest paths
    /// (Floyd–Warshall), so the triangle inequality holds.
    fn random_metric(rng: &mut ChaCha8Rng, n: usize) -> Vec<f64> {
        let mut d = vec![0.0; n * n];
        for i in 0..n {
            for j in (i + 1)..n {
                let w = rng.random_range(1.0..100.0);
                d[i * n + j] = w;
                d[j * n + i] = w;
            }
        }
        for k in 0..n {
            for i in 0..n {
                for j in 0..n {
                    let via = d[i * n + k] + d[k * n + j];
                    if via < d[i * n + j] {
                        d[i * n + j] = via;
                    }
                }
            }
        }
        d
    }

    /// A random instance like those the test suite scores: `m` prize nodes (1..=9),
    /// 1–3 sinks, Euclidean or random metric, budget between the nearest sink and a tour
    /// of most of the nodes.
    fn random_instance(rng: &mut ChaCha8Rng) -> VopInstance {
        let m = rng.random_range(1..=9);
        let sinks = rng.random_range(1..=3);
        let n = 1 + m + sinks;
        let mut prizes = vec![0.0; n];
        for p in &mut prizes[1..=m] {
            *p = f64::from(rng.random_range(1..=10u32));
        }
        let dist = if rng.random_bool(0.5) {
            let mut d = vec![0.0; n * n];
            let pts: Vec<[f64; 2]> = (0..n)
                .map(|_| [rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)])
                .collect();
            for i in 0..n {
                for j in 0..n {
                    d[i * n + j] = (pts[i][0] - pts[j][0]).hypot(pts[i][1] - pts[j][1]);
                }
            }
            d
        } else {
            random_metric(rng, n)
        };
        let nearest = ((n - sinks)..n).map(|s| dist[s]).fold(f64::INFINITY, f64::min);
        let budget = nearest * rng.random_range(1.0..4.0);
        VopInstance::new(dist, 0, ((n - sinks)..n).collect(), prizes, budget).unwrap()
    }

    #[test]
    fn collects_everything_on_a_line_in_order() {
        let pts: Vec<[f64; 2]> = (0..6).map(|i| [f64::from(i), 0.0]).collect();
        let inst = euclidean(&pts, &[1.0, 1.0, 1.0, 1.0], 1, 5.0);
        let s = solve(&inst, &SolveOptions::default()).unwrap();
        assert_eq!(s.route, vec![0, 1, 2, 3, 4, 5]);
        assert_eq!((s.prize, s.length, s.kind), (4.0, 5.0, RouteKind::Budgeted));
    }

    #[test]
    fn infeasible_budget_gives_none() {
        let pts = [[0.0, 0.0], [1.0, 1.0], [10.0, 0.0]];
        let inst = euclidean(&pts, &[5.0], 1, 9.99);
        assert_eq!(solve(&inst, &SolveOptions::default()), None);
        let inst = euclidean(&pts, &[5.0], 1, -1.0);
        assert_eq!(solve(&inst, &SolveOptions::default()), None);
    }

    #[test]
    fn prefers_the_sink_with_more_prize_on_the_way() {
        // Sink 3 is nearer, but sink 4 lies behind the valuable frontier 2.
        let pts = [[0.0, 0.0], [-1.0, 0.0], [5.0, 0.0], [-2.0, 0.0], [6.0, 0.0]];
        let prizes = vec![0.0, 1.0, 10.0, 0.0, 0.0];
        let inst = VopInstance::from_coordinates(&pts, 0, vec![3, 4], prizes, 7.0).unwrap();
        let s = solve(&inst, &SolveOptions::default()).unwrap();
        assert_eq!(s.route, vec![0, 2, 4]);
        // With only the nearest sink tried, the far one is never considered.
        let one = SolveOptions { max_sinks: 1 };
        assert_eq!(solve(&inst, &one).unwrap().route, vec![0, 1, 3]);
    }

    #[test]
    fn sink_reachable_only_through_a_frontier_is_used() {
        let inf = f64::INFINITY;
        // 0 = source, 1 = frontier, 2 = sink; no direct 0–2 edge.
        let d = vec![0.0, 2.0, inf, 2.0, 0.0, 3.0, inf, 3.0, 0.0];
        let inst = VopInstance::new(d, 0, vec![2], vec![0.0, 4.0, 0.0], 5.0).unwrap();
        let s = solve(&inst, &SolveOptions::default()).unwrap();
        assert_eq!((s.route, s.length), (vec![0, 1, 2], 5.0));
        let tight =
            VopInstance::new(inst.into_distances(), 0, vec![2], vec![0.0, 4.0, 0.0], 4.9).unwrap();
        assert_eq!(solve(&tight, &SolveOptions::default()), None);
    }

    #[test]
    fn zero_prize_nodes_are_never_visited() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]];
        let inst = euclidean(&pts, &[0.0, 2.0], 1, 10.0);
        assert_eq!(inst.prize_nodes(), &[2]);
        let s = solve(&inst, &SolveOptions::default()).unwrap();
        assert_eq!(s.route, vec![0, 2, 3]);
    }

    #[test]
    fn two_opt_untangles_a_crossing() {
        // Source (0,0), sink (3,0); prize nodes at (1,1), (2,1), (1,-1), (2,-1).
        let pts = [[0.0, 0.0], [1.0, 1.0], [2.0, 1.0], [1.0, -1.0], [2.0, -1.0], [3.0, 0.0]];
        let inst = euclidean(&pts, &[1.0; 4], 1, 100.0);
        let mut crossed = vec![0, 1, 4, 3, 2, 5];
        let before = inst.route_length(&crossed);
        assert!(two_opt_in_place(&inst, &mut crossed));
        assert!(inst.route_length(&crossed) < before - 1.0);
        assert_eq!(crossed[0], 0);
        assert_eq!(crossed[5], 5);
    }

    #[test]
    fn workspace_reuse_across_sizes_gives_the_same_answers() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let instances: Vec<VopInstance> = (0..40).map(|_| random_instance(&mut rng)).collect();
        let mut ws = VopWorkspace::new();
        for inst in &instances {
            let opts = SolveOptions::default();
            assert_eq!(ws.solve(inst, &opts), solve(inst, &opts));
        }
    }

    /// The quality bar of the brief: over random small instances the heuristic collects at
    /// least 97 % of the optimal prize on average (ratio of sums).
    #[test]
    fn heuristic_mean_prize_is_at_least_97_percent_of_optimal() {
        let mut rng = ChaCha8Rng::seed_from_u64(2024);
        let opts = SolveOptions { max_sinks: 3 };
        let (mut heur_sum, mut exact_sum) = (0.0, 0.0);
        let (mut optimal, mut count) = (0, 0);
        let mut worst: f64 = 1.0;
        for _ in 0..600 {
            let inst = random_instance(&mut rng);
            let exact = solve_exact(&inst).unwrap();
            let heur = solve(&inst, &opts);
            // Metric instances: the direct route is the shortest way to a sink, so the
            // heuristic finds a route exactly when one exists.
            assert_eq!(heur.is_some(), exact.is_some());
            let (Some(h), Some(e)) = (heur, exact) else {
                continue;
            };
            assert!(inst.is_valid_route(&h.route));
            assert!(h.prize <= e.prize + 1e-9, "heuristic beat the optimum");
            heur_sum += h.prize;
            exact_sum += e.prize;
            count += 1;
            if h.prize >= e.prize - 1e-9 {
                optimal += 1;
            }
            if e.prize > 0.0 {
                worst = worst.min(h.prize / e.prize);
            }
        }
        let ratio = heur_sum / exact_sum;
        println!(
            "VOP heuristic: mean prize {:.2} % of optimal over {count} feasible instances; \
             optimal on {optimal}; worst instance {:.1} %",
            100.0 * ratio,
            100.0 * worst
        );
        assert!(count > 400, "too few feasible instances: {count}");
        assert!(ratio >= 0.97, "mean prize {:.2} % < 97 %", 100.0 * ratio);
    }

    /// The heuristic's share of the optimal prize on each instance of the scored random
    /// family ([`super::super::random`]), with the default options the simulation uses.
    fn scored_family_shares() -> Vec<f64> {
        let opts = SolveOptions::default();
        let mut ws = VopWorkspace::new();
        scored_instances()
            .iter()
            .map(|inst| {
                let e = solve_exact(inst).unwrap().expect("the nearest sink is always in budget");
                let h = ws.solve(inst, &opts).expect("the nearest sink is always in budget");
                assert!(inst.is_valid_route(&h.route), "{:?}", h.route);
                assert!(h.prize <= e.prize + 1e-9, "heuristic beat the optimum");
                h.prize / e.prize
            })
            .collect()
    }

    /// The quality bar on the detour-shaped family (14 frontiers, 3 sinks): at least 99.5 %
    /// of the optimal prize on the mean over the 40 scored instances and 95 % on the worst.
    #[test]
    fn heuristic_reaches_99_5_percent_of_optimal_on_the_scored_family() {
        let shares = scored_family_shares();
        let mean = shares.iter().sum::<f64>() / shares.len() as f64;
        let worst = shares.iter().copied().fold(f64::INFINITY, f64::min);
        let below = shares.iter().filter(|&&s| s < 0.99).count();
        println!(
            "VOP heuristic on the scored family: mean {:.2} % of optimal, worst {:.2} %, \
             {below} of {} below 99 %",
            100.0 * mean,
            100.0 * worst,
            shares.len()
        );
        assert!(mean >= 0.995, "mean share {:.2} % < 99.5 %", 100.0 * mean);
        assert!(worst >= 0.95, "worst share {:.2} % < 95 %", 100.0 * worst);
    }

    fn arb_instance() -> impl Strategy<Value = VopInstance> {
        (1usize..=9, 1usize..=3, any::<u64>(), 0.5f64..4.0).prop_map(|(m, sinks, seed, scale)| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let n = 1 + m + sinks;
            let pts: Vec<[f64; 2]> = (0..n)
                .map(|_| [rng.random_range(0.0..50.0), rng.random_range(0.0..50.0)])
                .collect();
            let prizes: Vec<f64> = (0..m).map(|_| rng.random_range(0.0..5.0)).collect();
            let nearest = ((n - sinks)..n)
                .map(|s| (pts[s][0] - pts[0][0]).hypot(pts[s][1] - pts[0][1]))
                .fold(f64::INFINITY, f64::min);
            euclidean(&pts, &prizes, sinks, nearest * scale)
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        #[test]
        fn routes_are_valid_and_within_budget(inst in arb_instance(), max_sinks in 1usize..4) {
            let opts = SolveOptions { max_sinks };
            match solve(&inst, &opts) {
                Some(s) => {
                    prop_assert_eq!(s.route[0], inst.source());
                    prop_assert!(inst.sinks().contains(&s.sink()));
                    prop_assert!(inst.is_valid_route(&s.route), "{:?}", s.route);
                    prop_assert!(s.length <= inst.budget());
                    prop_assert_eq!(s.length, inst.route_length(&s.route));
                    prop_assert_eq!(s.prize, inst.route_prize(&s.route));
                }
                None => {
                    // Euclidean: no route at all iff even the nearest tried sink is too far.
                    let nearest = inst.sinks_by_distance()[0];
                    prop_assert!(inst.dist(inst.source(), nearest) > inst.budget());
                }
            }
        }

        #[test]
        fn two_opt_never_lengthens(inst in arb_instance(), seed in any::<u64>()) {
            // A random route through every prize node to the first sink.
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut interior = inst.prize_nodes().to_vec();
            for i in (1..interior.len()).rev() {
                interior.swap(i, rng.random_range(0..=i));
            }
            let mut route = vec![inst.source()];
            route.extend(interior);
            route.push(inst.sinks()[0]);
            let before = inst.route_length(&route);
            let mut ws = VopWorkspace::new();
            ws.in_route.resize(inst.len(), false);
            ws.route.clone_from(&route);
            match ws.two_opt(&inst, before) {
                Some(after) => {
                    prop_assert!(after < before);
                    prop_assert_eq!(after, inst.route_length(&ws.route));
                }
                None => prop_assert_eq!(&ws.route, &route),
            }
            prop_assert_eq!(ws.route[0], inst.source());
            prop_assert_eq!(*ws.route.last().unwrap(), inst.sinks()[0]);
            let mut sorted = ws.route.clone();
            sorted.sort_unstable();
            let mut orig = route.clone();
            orig.sort_unstable();
            prop_assert_eq!(sorted, orig, "2-opt must permute, not change, the nodes");
        }

        #[test]
        fn heuristic_never_beats_the_exact_optimum(inst in arb_instance()) {
            let exact = solve_exact(&inst).unwrap();
            let heur = solve(&inst, &SolveOptions { max_sinks: usize::MAX });
            prop_assert_eq!(heur.is_some(), exact.is_some());
            if let (Some(h), Some(e)) = (heur, exact) {
                prop_assert!(h.prize <= e.prize + 1e-9);
                prop_assert!(inst.is_valid_route(&e.route));
            }
        }
    }
}
