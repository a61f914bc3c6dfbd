//! Communication points (paper Sec. IV-B, Algorithm 3, Eq. 5): where robots `i` and `j`
//! should go to be sure to talk at their next window.
//!
//! 1. [`cluster_across_team`] divides the current regions among all robots and gives each an
//!    aggregate centroid `c̄_k`.
//! 2. [`solve_comm_points`] finds the `G_comm` edge `(v_i, v_j)` minimising
//!    `max(d_move(c̄_i, v_i), d_move(c̄_j, v_j))`, exactly.
//! 3. [`corridor_cells`] samples the segment `v_i–v_j` into the corridor `C_ij`, keeping only
//!    cells that are all pairwise in communication.
//!
//! Everything is a deterministic function of its inputs and symmetric in the pair, so both
//! robots compute the same corridor from the same fused information.

use crate::comm::CommModel;
use crate::grid::Cell;
use crate::planning_graph::{GraphScratch, PlanningGraph};

/// A region as the corridor planner sees it: its point (cells) and weight (frontier cells).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightedPoint {
    /// Position in cell coordinates.
    pub point: Cell,
    /// Weight, e.g. the number of frontier cells in the region.
    pub weight: f64,
}

/// `clusterAcrossTeam`: every region goes to the robot whose anchor (its claimed region
/// point, from the latest known plan) is nearest — so a robot keeps the region it claims,
/// and unclaimed regions go to the robot with the nearest claim. Robot `k`'s aggregate
/// centroid is the weight-averaged point of its regions; a robot with no region gets its
/// anchor, and one with no anchor gets `fallback[k]` (e.g. its last known position).
///
/// Returns one centroid per robot, in cell coordinates. Ties go to the lower robot index.
///
/// # Complexity
/// `O(regions · robots)`.
pub fn cluster_across_team(
    regions: &[WeightedPoint],
    anchors: &[Option<Cell>],
    fallback: &[Cell],
) -> Vec<[f64; 2]> {
    let n = anchors.len();
    let mut sum = vec![[0.0f64; 3]; n];
    for r in regions {
        let owner = anchors
            .iter()
            .enumerate()
            .filter_map(|(k, a)| a.map(|a| (a.dist2_cells(r.point), k)))
            .min();
        if let Some((_, k)) = owner {
            sum[k][0] += r.weight * f64::from(r.point.x);
            sum[k][1] += r.weight * f64::from(r.point.y);
            sum[k][2] += r.weight;
        }
    }
    (0..n)
        .map(|k| {
            if sum[k][2] > 0.0 {
                [sum[k][0] / sum[k][2], sum[k][1] / sum[k][2]]
            } else {
                let c = anchors[k].unwrap_or(fallback[k]);
                [f64::from(c.x), f64::from(c.y)]
            }
        })
        .collect()
}

/// The optimum of Eq. 5: vertices `v_i` (for robot `i`) and `v_j` joined by a `G_comm` edge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommPoints {
    /// Robot `i`'s point.
    pub v_i: u32,
    /// Robot `j`'s point.
    pub v_j: u32,
    /// `max(d_move(c̄_i, v_i), d_move(c̄_j, v_j))`, cells.
    pub cost_cells: f64,
}

/// Reusable buffers for [`solve_comm_points`].
#[derive(Debug, Clone, Default)]
pub struct CorridorScratch {
    graph: GraphScratch,
    dist_i: Vec<f64>,
    dist_j: Vec<f64>,
    order: Vec<(f64, u8, u32)>,
    neighbours: Vec<u32>,
}

/// `G_comm` neighbourhoods of one graph, each computed at most once and shared by every
/// [`solve_comm_points`] call on that graph: an encounter of `k` robots solves `k(k-1)/2`
/// pairs, and their wavefronts query largely the same vertices, so without it the
/// visible-set queries grow with the square of the subteam size.
///
/// A memo belongs to one graph, communication model and `blocked` predicate; make a new
/// one (or [`Self::reset`] it) when any of them changes. Answers equal
/// [`PlanningGraph::comm_neighbors`] exactly, so results do not depend on its use.
#[derive(Debug, Clone, Default)]
pub struct CommNeighbourMemo {
    /// Per vertex `(start, len)` in `flat`; `start == u32::MAX`: not computed yet.
    span: Vec<(u32, u32)>,
    flat: Vec<u32>,
}

impl CommNeighbourMemo {
    /// An empty memo for `graph`.
    pub fn for_graph(graph: &PlanningGraph) -> Self {
        let mut memo = Self::default();
        memo.reset(graph);
        memo
    }

    /// Forgets every neighbourhood and sizes the memo for `graph`, keeping the buffers.
    pub fn reset(&mut self, graph: &PlanningGraph) {
        self.span.clear();
        self.span.resize(graph.vertex_count(), (u32::MAX, 0));
        self.flat.clear();
    }

    /// Vertex `v`'s `G_comm` neighbours, ascending.
    ///
    /// # Complexity
    /// One [`PlanningGraph::comm_neighbors`] query the first time, `O(1)` after.
    fn get(
        &mut self,
        graph: &PlanningGraph,
        v: u32,
        model: &CommModel,
        blocked: &impl Fn(Cell) -> bool,
        scratch: &mut GraphScratch,
        tmp: &mut Vec<u32>,
    ) -> &[u32] {
        debug_assert_eq!(self.span.len(), graph.vertex_count(), "memo of another graph");
        let (start, len) = self.span[v as usize];
        if start != u32::MAX {
            return &self.flat[start as usize..(start + len) as usize];
        }
        graph.comm_neighbors(v, model, blocked, scratch, tmp);
        let start = self.flat.len();
        self.flat.extend_from_slice(tmp);
        self.span[v as usize] = (start as u32, tmp.len() as u32);
        &self.flat[start..]
    }
}

/// Solves Eq. 5 exactly: among all `G_comm` edges `{u, w}` (either orientation), the pair
/// `(v_i, v_j)` minimising `max(d_i(v_i), d_j(v_j))`, where `d_i`, `d_j` are `G_move` distances
/// from the snapped centroids `c_i`, `c_j`. Ties break by `(v_i, v_j)` ascending. `None` when no
/// edge has both ends reachable.
///
/// It is the "optimal wavefront" of the paper: vertices enter two growing sets in order of
/// `d_i` and `d_j`; when a vertex enters one set, its `G_comm` neighbours (one visible-set
/// query) are checked against the other set; the first threshold at which a pair completes is
/// the optimum, and all pairs completing at that threshold are compared for the tie-break.
/// Only vertices closer than the optimum are ever queried, so a nearby meeting is cheap even
/// on a large map.
///
/// # Complexity
/// Two `G_move` Dijkstra passes, a sort of `V` keys, and one `G_comm` neighbourhood query
/// per vertex with `min(d_i, d_j)` below the optimum that `memo` does not hold yet.
pub fn solve_comm_points(
    graph: &PlanningGraph,
    model: &CommModel,
    blocked: &impl Fn(Cell) -> bool,
    c_i: u32,
    c_j: u32,
    scratch: &mut CorridorScratch,
    memo: &mut CommNeighbourMemo,
) -> Option<CommPoints> {
    solve_comm_points_penalised(graph, model, blocked, c_i, c_j, None, scratch, memo)
}

/// [`solve_comm_points`] with a cost added to every end point: the pair minimising
/// `max(d_i(v_i) + penalty[v_i], d_j(v_j) + penalty[v_j])`, exactly (the penalties are
/// non-negative, so the wavefront runs on the penalised distances unchanged). Without a
/// penalty, or with every penalty 0, it is [`solve_comm_points`]. `cost_cells` is the
/// penalised cost. MACE's productive-meeting-point variant penalises end points far from a
/// frontier.
///
/// # Panics
/// When `penalty` does not hold one value per vertex, or holds a negative or NaN value.
#[allow(clippy::too_many_arguments)]
pub fn solve_comm_points_penalised(
    graph: &PlanningGraph,
    model: &CommModel,
    blocked: &impl Fn(Cell) -> bool,
    c_i: u32,
    c_j: u32,
    penalty: Option<&[f64]>,
    scratch: &mut CorridorScratch,
    memo: &mut CommNeighbourMemo,
) -> Option<CommPoints> {
    let CorridorScratch { graph: gs, dist_i, dist_j, order, neighbours } = scratch;
    graph.move_distances(c_i, dist_i, gs);
    graph.move_distances(c_j, dist_j, gs);
    if let Some(p) = penalty {
        assert_eq!(p.len(), graph.vertex_count(), "one penalty per vertex");
        assert!(p.iter().all(|&p| p >= 0.0), "penalties must be non-negative");
        for (d, &p) in dist_i.iter_mut().zip(p).chain(dist_j.iter_mut().zip(p)) {
            *d += p;
        }
    }
    order.clear();
    for v in 0..graph.vertex_count() as u32 {
        if dist_i[v as usize].is_finite() {
            order.push((dist_i[v as usize], 0, v));
        }
        if dist_j[v as usize].is_finite() {
            order.push((dist_j[v as usize], 1, v));
        }
    }
    order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let mut best: Option<CommPoints> = None;
    for &(key, side, v) in order.iter() {
        if let Some(b) = best
            && key > b.cost_cells
        {
            break;
        }
        // `v` joins set `side`; a pair completes with any neighbour already in the other set.
        for &u in memo.get(graph, v, model, blocked, gs, neighbours) {
            let (vi, vj) = if side == 0 { (v, u) } else { (u, v) };
            let (di, dj) = (dist_i[vi as usize], dist_j[vj as usize]);
            let cost = di.max(dj);
            if !cost.is_finite() || cost > key {
                continue;
            }
            let cand = CommPoints { v_i: vi, v_j: vj, cost_cells: cost };
            let better = match best {
                None => true,
                Some(b) => {
                    cost.total_cmp(&b.cost_cells).then((vi, vj).cmp(&(b.v_i, b.v_j))).is_lt()
                }
            };
            if better {
                best = Some(cand);
            }
        }
    }
    best
}

/// Reference solver for tests: scans every `G_comm` edge in both orientations.
///
/// # Complexity
/// `O(E_comm)` after building the whole `G_comm` and two Dijkstra passes.
pub fn solve_comm_points_brute_force(
    graph: &PlanningGraph,
    comm_edges: &[(u32, u32)],
    c_i: u32,
    c_j: u32,
) -> Option<CommPoints> {
    let mut gs = GraphScratch::default();
    let (mut di, mut dj) = (Vec::new(), Vec::new());
    graph.move_distances(c_i, &mut di, &mut gs);
    graph.move_distances(c_j, &mut dj, &mut gs);
    let mut best: Option<CommPoints> = None;
    for &(u, w) in comm_edges {
        for (vi, vj) in [(u, w), (w, u)] {
            let cost = di[vi as usize].max(dj[vj as usize]);
            if !cost.is_finite() {
                continue;
            }
            let better = best.is_none_or(|b| {
                cost.total_cmp(&b.cost_cells).then((vi, vj).cmp(&(b.v_i, b.v_j))).is_lt()
            });
            if better {
                best = Some(CommPoints { v_i: vi, v_j: vj, cost_cells: cost });
            }
        }
    }
    best
}

/// The corridor `C_ij` between communication points `a` and `b` (cells in communication
/// under `model`): up to `max_cells` cells sampled evenly along the segment, both ends always
/// included, each kept only if it is in communication with every cell kept before it, so
/// every pair of the result is in communication. Ordered from `a` to `b`. Canonical in the
/// pair: `corridor_cells(b, a, …)` is the same set reversed. Empty when `a` and `b`
/// themselves are not in communication (there is then no corridor between them).
///
/// # Complexity
/// `O(max_cells² · |a − b|)` line-of-sight walks.
pub fn corridor_cells(
    a: Cell,
    b: Cell,
    model: &CommModel,
    resolution_m: f64,
    blocked: &impl Fn(Cell) -> bool,
    max_cells: usize,
) -> Vec<Cell> {
    // Work in canonical order so both robots of a pair get the same set.
    let (p, q, flipped) = if a <= b { (a, b, false) } else { (b, a, true) };
    if p != q && !model.in_comms(p, q, resolution_m, blocked) {
        return Vec::new();
    }
    let mut kept = vec![p];
    if p != q {
        kept.push(q);
    }
    let steps = (p.x - q.x).abs().max((p.y - q.y).abs());
    let samples = max_cells.saturating_sub(2).min(steps.saturating_sub(1).max(0) as usize);
    for k in 1..=samples {
        let t = k as f64 / (samples + 1) as f64;
        let c = Cell::new(
            (f64::from(p.x) + t * f64::from(q.x - p.x)).round() as i32,
            (f64::from(p.y) + t * f64::from(q.y - p.y)).round() as i32,
        );
        if blocked(c) || kept.contains(&c) {
            continue;
        }
        if kept.iter().all(|&o| model.in_comms(o, c, resolution_m, blocked)) {
            kept.push(c);
        }
    }
    // Order along the segment.
    kept.sort_by_key(|c| c.dist2_cells(p));
    if flipped {
        kept.reverse();
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::GridGeometry;
    use proptest::prelude::*;

    #[test]
    fn clustering_keeps_claims_and_assigns_the_rest() {
        let regions = [
            WeightedPoint { point: Cell::new(0, 0), weight: 1.0 },
            WeightedPoint { point: Cell::new(10, 0), weight: 3.0 },
            WeightedPoint { point: Cell::new(2, 0), weight: 1.0 },
        ];
        let anchors = [Some(Cell::new(0, 0)), Some(Cell::new(10, 0)), None];
        let c = cluster_across_team(
            &regions,
            &anchors,
            &[Cell::new(0, 0), Cell::new(0, 0), Cell::new(5, 5)],
        );
        assert_eq!(c[0], [1.0, 0.0]);
        assert_eq!(c[1], [10.0, 0.0]);
        assert_eq!(c[2], [5.0, 5.0]);
    }

    /// A penalty on end points far from a favoured stretch moves the meeting onto it.
    #[test]
    fn penalties_move_the_meeting_points() {
        let geom = GridGeometry::new(60, 5, 1.0, [0.0, 0.0]).unwrap();
        let g = PlanningGraph::build(&geom, |_| true, 2);
        let blocked = |c: Cell| geom.try_idx(c).is_none();
        let model = CommModel::Disk { range_m: 4.0 };
        let near = |x: f64| g.nearest_vertex([x, 2.0]).unwrap();
        let (ci, cj) = (near(0.0), near(59.0));
        let mut scratch = CorridorScratch::default();
        let mut memo = CommNeighbourMemo::for_graph(&g);
        let plain =
            solve_comm_points(&g, &model, &blocked, ci, cj, &mut scratch, &mut memo).unwrap();
        assert!((25..=35).contains(&g.cell(plain.v_i).x), "midway: {plain:?}");
        let zero = vec![0.0; g.vertex_count()];
        let same = solve_comm_points_penalised(
            &g,
            &model,
            &blocked,
            ci,
            cj,
            Some(&zero),
            &mut scratch,
            &mut memo,
        );
        assert_eq!(same, Some(plain), "no penalty: the paper's solution");
        let pen: Vec<f64> = (0..g.vertex_count() as u32)
            .map(|v| if g.cell(v).x >= 45 { 0.0 } else { 100.0 })
            .collect();
        let p = solve_comm_points_penalised(
            &g,
            &model,
            &blocked,
            ci,
            cj,
            Some(&pen),
            &mut scratch,
            &mut memo,
        )
        .unwrap();
        assert!(g.cell(p.v_i).x >= 45 && g.cell(p.v_j).x >= 45, "on the favoured stretch: {p:?}");
    }

    fn random_map(w: u32, h: u32, seed: u64, density: u64) -> (GridGeometry, Vec<bool>) {
        let geom = GridGeometry::new(w, h, 1.0, [0.0, 0.0]).unwrap();
        let mut s = seed | 1;
        let free = (0..geom.len())
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                s % 100 >= density
            })
            .collect();
        (geom, free)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn wavefront_equals_brute_force(
            seed in any::<u64>(), density in 0u64..40, spacing in 2u32..5,
            range in 3.0f64..20.0, model_kind in 0u8..3, a in any::<u32>(), b in any::<u32>(),
        ) {
            let (geom, free) = random_map(30, 24, seed, density);
            let g = PlanningGraph::build(&geom, |i| free[i], spacing);
            prop_assume!(g.vertex_count() >= 2);
            let blocked = |c: Cell| geom.try_idx(c).is_none_or(|i| !free[i]);
            let model = match model_kind {
                0 => CommModel::LineOfSight { range_m: range },
                1 => CommModel::Disk { range_m: range },
                _ => CommModel::Attenuation { tx_power_dbm: 0.0, ref_loss_db: 20.0, exponent: 2.0, wall_loss_db: 10.0, threshold_dbm: -45.0, range_m: range },
            };
            let n = g.vertex_count() as u32;
            let (ci, cj) = (a % n, b % n);
            let edges = g.comm_edges(&model, &blocked);
            let want = solve_comm_points_brute_force(&g, &edges, ci, cj);
            let mut scratch = CorridorScratch::default();
            let mut memo = CommNeighbourMemo::for_graph(&g);
            let got = solve_comm_points(&g, &model, &blocked, ci, cj, &mut scratch, &mut memo);
            prop_assert_eq!(got, want);
            // A memo filled by other solves on the same graph gives the same answers.
            for (x, y) in [(cj, ci), ((ci + 1) % n, cj), (ci, ci)] {
                let want = solve_comm_points_brute_force(&g, &edges, x, y);
                let fresh = &mut CommNeighbourMemo::for_graph(&g);
                prop_assert_eq!(solve_comm_points(&g, &model, &blocked, x, y, &mut scratch, fresh), want);
                prop_assert_eq!(solve_comm_points(&g, &model, &blocked, x, y, &mut scratch, &mut memo), want);
            }
            // Penalised: the wavefront on penalised distances equals a scan of every edge.
            let pen: Vec<f64> = (0..n).map(|v| f64::from((v.wrapping_mul(2_654_435_761) ^ a) % 7)).collect();
            let mut gs = GraphScratch::default();
            let (mut di, mut dj) = (Vec::new(), Vec::new());
            g.move_distances(ci, &mut di, &mut gs);
            g.move_distances(cj, &mut dj, &mut gs);
            let mut want_pen: Option<CommPoints> = None;
            for &(u, w) in &edges {
                for (vi, vj) in [(u, w), (w, u)] {
                    let cost = (di[vi as usize] + pen[vi as usize]).max(dj[vj as usize] + pen[vj as usize]);
                    if cost.is_finite() && want_pen.is_none_or(|b| cost.total_cmp(&b.cost_cells).then((vi, vj).cmp(&(b.v_i, b.v_j))).is_lt()) {
                        want_pen = Some(CommPoints { v_i: vi, v_j: vj, cost_cells: cost });
                    }
                }
            }
            let fresh = &mut CommNeighbourMemo::for_graph(&g);
            prop_assert_eq!(solve_comm_points_penalised(&g, &model, &blocked, ci, cj, Some(&pen), &mut scratch, fresh), want_pen);
            if let Some(p) = got {
                let cells = corridor_cells(g.cell(p.v_i), g.cell(p.v_j), &model, 1.0, &blocked, 12);
                prop_assert!(cells.contains(&g.cell(p.v_i)) && cells.contains(&g.cell(p.v_j)));
                for x in &cells {
                    for y in &cells {
                        prop_assert!(x == y || model.in_comms(*x, *y, 1.0, blocked));
                    }
                }
                let mut back = corridor_cells(g.cell(p.v_j), g.cell(p.v_i), &model, 1.0, &blocked, 12);
                back.reverse();
                prop_assert_eq!(back, cells);
            }
        }
    }
}
