//! MACE (paper Sec. IV-B, IV-C, Algorithm 1; SPEC §5, §6): communication windows, corridors,
//! the orienteering detour decision, waiting, missed windows and mandatory rendezvous.
//!
//! Per pair `(i, j)` both robots keep `t_c_ij`, `missed_ij` and `C_ij`. They are set together
//! when the pair is in contact and advanced by the same rule when a window passes, so the two
//! copies never differ (a test checks this over whole trials):
//! - **contact** during an open window (`t ≥ t_c − δ`) closes it as successful; contact on a
//!   changed map (`Δm`) schedules a new window `t + Δc` and a new corridor;
//! - a window closes as **missed** when `t > t_c + grace` without contact (`grace` is the
//!   waiting time, longer for a mandatory rendezvous), and the next is `t + Δc`;
//! - once `missed ≥ missed_limit + offset_ij` the window is **mandatory**: both go to `C_ij`
//!   whatever the cost and wait longer. `offset_ij` is the pair's index, so no robot owes two
//!   mandatory meetings at the same miss count. After [`FORCED_ATTEMPTS`] failed mandatory
//!   meetings the pair drops its corridor until it next meets.
//!
//! When a robot needs a target and a window is within `δ` (`t > t_c − δ`), it takes the
//! teammate it has been out of contact with longest and solves the budgeted orienteering
//! problem from its position through frontiers to a sink of `C_ij` within `B = t_c − t`; the
//! route's first waypoint becomes its target, and it re-solves after each frontier (receding
//! horizon). A robot on a default-exploration target drops it once, at the step a window
//! opens, so that it reconsiders with the window in mind.

use crate::config::{CorridorAnchor, SimConfig, VariantConfig};
use crate::explore;
use crate::observer::Event;
use crate::robot::{Robot, Target, TargetKind, Wait};
use crate::strategy::{StrategyHooks, StrategyInfo};
use crate::view::{Contact, Route, TrialView};
use crate::windows::{PendingWindow, WindowKind, WindowOutcome, WindowRecord};
use crate::workspace::Workspace;
use mace_core::corridor::{
    CommNeighbourMemo, WeightedPoint, cluster_across_team, corridor_cells,
    solve_comm_points_penalised,
};
use mace_core::distance_field::DistanceField;
use mace_core::grid::{Belief, Cell, GridGeometry};
use mace_core::orienteering::{RouteKind, SolveOptions, VopInstance};
use mace_core::planning_graph::PlanningGraph;

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "mace",
    label: "MACE",
    description: "communication windows, orienteering detours, waiting, mandatory rendezvous \
                  (the paper's MACE)",
    records_windows: true,
    build: |config, geom| Box::new(Mace::new(config, geom)),
};

/// MACE's hooks. Its schedules are the robots' own (`Robot::windows`, `Robot::wait`); the
/// hooks keep the window records, which no decision reads, and the variant mechanisms the
/// trial uses. A variant of MACE in a sibling file can hold one and forward the hooks it
/// does not change, or build one [`Mace::with_variants`].
pub(super) struct Mace {
    log: WindowLog,
    var: Variants,
}

impl Mace {
    /// The hooks of one trial with `cfg` on a grid of `geom`, with the variant switches of
    /// `cfg.variants` (all off by default: the paper's MACE).
    pub(super) fn new(cfg: &SimConfig, geom: &GridGeometry) -> Self {
        Self::with_variants(cfg, geom, Variants::from_config(&cfg.variants))
    }

    /// The hooks of one trial using the mechanisms `var`.
    pub(super) fn with_variants(cfg: &SimConfig, geom: &GridGeometry, var: Variants) -> Self {
        Self { log: WindowLog::new(cfg, geom), var }
    }
}

/// The variant mechanisms of one MACE trial (`docs/strategies.md`); [`Variants::PAPER`]
/// has them all off.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Variants {
    /// Corridor anchors: the paper's aggregate centroids, or the claimed regions.
    pub anchor: CorridorAnchor,
    /// Pursue an unforced window only when the partner's estimate fits too.
    pub partner_aware: bool,
    /// Productive meeting points: penalty per cell of distance to the nearest frontier.
    pub frontier_weight: Option<f64>,
    /// Drop a mandatory trip longer than this fraction of `Δc`.
    pub cap_fraction: Option<f64>,
}

impl Variants {
    /// The paper's MACE: no variant mechanism.
    #[cfg(test)]
    pub const PAPER: Variants = Variants {
        anchor: CorridorAnchor::Centroid,
        partner_aware: false,
        frontier_weight: None,
        cap_fraction: None,
    };

    /// The mechanisms `v` switches on, with its parameters.
    pub fn from_config(v: &VariantConfig) -> Self {
        Variants {
            anchor: v.anchor,
            partner_aware: v.partner_aware,
            frontier_weight: v.frontier_preference.then_some(v.frontier_weight),
            cap_fraction: v.cap_trips.then_some(v.cap_fraction),
        }
    }

    /// [`Self::from_config`] with corridor anchors at the claimed regions.
    pub fn anchored(v: &VariantConfig) -> Self {
        Variants { anchor: CorridorAnchor::Region, ..Self::from_config(v) }
    }

    /// [`Self::from_config`] with partner-aware pursuit.
    pub fn partner_aware(v: &VariantConfig) -> Self {
        Variants { partner_aware: true, ..Self::from_config(v) }
    }

    /// [`Self::from_config`] with productive meeting points.
    pub fn frontier_preferring(v: &VariantConfig) -> Self {
        Variants { frontier_weight: Some(v.frontier_weight), ..Self::from_config(v) }
    }

    /// [`Self::from_config`] with capped mandatory trips.
    pub fn capped(v: &VariantConfig) -> Self {
        Variants { cap_fraction: Some(v.cap_fraction), ..Self::from_config(v) }
    }

    /// `mace-adaptive`: the combination chosen on the tuning seeds 100–119
    /// (`docs/tuning.md`, "MACE variants"): of the single mechanisms and the combinations
    /// tried, partner-aware pursuit alone had the lowest mean change in finish time against
    /// the paper's MACE over the four shipped maps; adding frontier-preferring corridors,
    /// region anchors or the cap made that mean worse. The other mechanisms follow `v`.
    pub fn adaptive(v: &VariantConfig) -> Self {
        Self::partner_aware(v)
    }
}

impl StrategyHooks for Mace {
    fn on_contact(&mut self, v: &mut TrialView<'_, '_>, group: &[usize], contact: Contact) {
        on_contact(v, &mut self.log, group, contact.map_changed, &self.var);
    }

    fn after_contacts(&mut self, v: &mut TrialView<'_, '_>) {
        close_windows(v, &mut self.log);
        self.log.measure_openings(v);
    }

    fn before_plan(&mut self, v: &mut TrialView<'_, '_>, i: usize) {
        before_plan(v, i);
        self.log.note_serving(v, i);
    }

    fn plan(&mut self, v: &mut TrialView<'_, '_>, i: usize) -> Option<Route> {
        plan(v, &mut self.log, i, &self.var)
    }

    fn on_arrival(&mut self, v: &mut TrialView<'_, '_>, i: usize, target: Target) {
        if let TargetKind::CommPoint { teammate } = target.kind {
            start_waiting(&mut v.robots[i], teammate, v.p.cfg);
            self.log.window(i, teammate).arrive(i, v.t);
        }
    }

    fn end_of_step(&mut self, v: &mut TrialView<'_, '_>) {
        self.log.count_effort(v);
    }

    fn window_records(&self, end_step: u64) -> Vec<WindowRecord> {
        self.log.records(end_step)
    }
}

/// How a window ends when the pair gets a new one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Closing {
    /// The pair communicated while it was open.
    Met,
    /// Its grace passed without contact.
    Missed,
    /// The pair met before it opened, on a changed map, neither robot having gone for it: it
    /// never came due and leaves no record.
    Replaced,
}

/// The record of every pair's current window and of the windows that closed. Its
/// measurements use their own distance field, so they cannot change a decision.
struct WindowLog {
    /// Team size.
    n: usize,
    /// `δ`.
    lookahead_steps: u64,
    /// The grid (corridor centres in metres).
    geom: GridGeometry,
    /// Per pair, in [`pair_index`] order: its window now scheduled.
    pending: Vec<PendingWindow>,
    /// Windows that closed, in closing order.
    closed: Vec<WindowRecord>,
    /// Scratch field for the distance to a corridor when a window opens, allocated at the
    /// first opening.
    field: Option<DistanceField>,
}

impl WindowLog {
    /// The windows every pair starts with: `t_c = Δc`, no corridor yet.
    fn new(cfg: &SimConfig, geom: &GridGeometry) -> Self {
        let n = cfg.team_size;
        let mut pending = Vec::with_capacity(n * n.saturating_sub(1) / 2);
        for a in 0..n {
            for b in a + 1..n {
                let forced = cfg.windows.missed_limit + pair_index(a, b, n) as u32 == 0;
                pending.push(PendingWindow::new(
                    WindowKind::Window,
                    [a, b],
                    0,
                    cfg.windows.interval_steps,
                    forced,
                    &[],
                    geom,
                ));
            }
        }
        Self {
            n,
            lookahead_steps: cfg.windows.lookahead_steps,
            geom: *geom,
            pending,
            closed: Vec::new(),
            field: None,
        }
    }

    /// The current window of the pair `(i, j)`.
    fn window(&mut self, i: usize, j: usize) -> &mut PendingWindow {
        &mut self.pending[pair_index(i, j, self.n)]
    }

    /// The pair `(a, b)` has a new window, as robot `a` now holds it (scheduled at `t`);
    /// the one it replaces closes as `how`.
    fn reschedule(
        &mut self,
        robots: &[Robot],
        a: usize,
        b: usize,
        t: u64,
        cfg: &SimConfig,
        how: Closing,
    ) {
        let w = &robots[a].windows[b];
        let next = PendingWindow::new(
            WindowKind::Window,
            [a.min(b), a.max(b)],
            t,
            w.t_c,
            is_forced(&robots[a], b, cfg),
            &w.corridor,
            &self.geom,
        );
        let old = std::mem::replace(self.window(a, b), next);
        match how {
            Closing::Met => self.closed.push(old.close_met(t)),
            Closing::Missed => self.closed.push(old.close(WindowOutcome::Missed, t)),
            Closing::Replaced => {}
        }
    }

    /// Phase 4: each robot's path distance to the corridor of every window that opens now
    /// (`t = t_c − δ`), on its own belief.
    fn measure_openings(&mut self, v: &TrialView<'_, '_>) {
        let t = v.t;
        for a in 0..self.n {
            for b in a + 1..self.n {
                let k = pair_index(a, b, self.n);
                if t + self.lookahead_steps != self.pending[k].t_c() {
                    continue;
                }
                let corridor = &v.robots[a].windows[b].corridor;
                if corridor.is_empty() {
                    continue;
                }
                let field = self.field.get_or_insert_with(|| DistanceField::new(&self.geom));
                for r in [&v.robots[a], &v.robots[b]] {
                    let belief = &r.belief;
                    field.compute(|i| belief.at(i) == Belief::Free, &[r.pos], None);
                    let d = corridor.iter().map(|&c| field.cells_at(c)).fold(f64::INFINITY, f64::min);
                    self.pending[k].robot(r.id).dist_at_open_m =
                        d.is_finite().then(|| d * self.geom.resolution_m());
                }
            }
        }
    }

    /// After `before_plan`: a robot that keeps serving one window (on its way, or waiting)
    /// serves it instead of every other window open now.
    fn note_serving(&mut self, v: &TrialView<'_, '_>, i: usize) {
        let r = &v.robots[i];
        let serving = match (r.wait, r.target.map(|x| x.kind)) {
            (Some(Wait { teammate: Some(k), .. }), _) => k,
            (None, Some(TargetKind::Detour { teammate } | TargetKind::CommPoint { teammate })) => {
                teammate
            }
            _ => return,
        };
        self.note_other_windows(v, i, serving);
    }

    /// Robot `i` serves its window with `serving`: every other window of `i` open now is
    /// served by another window.
    fn note_other_windows(&mut self, v: &TrialView<'_, '_>, i: usize, serving: usize) {
        let r = &v.robots[i];
        for j in 0..self.n {
            if j != i && j != serving && is_open(r, j, v.t, v.p.speed_cells, v.p.cfg) {
                self.window(i, j).reasons(i).other_window = true;
            }
        }
    }

    /// Phase 8: waiting and travel of every robot, to the window it served.
    fn count_effort(&mut self, v: &TrialView<'_, '_>) {
        for i in 0..self.n {
            let a = v.activity[i];
            match (a.wait, a.target.map(|x| x.kind)) {
                (Some(Wait { teammate: Some(j), .. }), _) => {
                    self.window(i, j).robot(i).waited_steps += 1;
                }
                (None, Some(TargetKind::Detour { teammate: j } | TargetKind::CommPoint { teammate: j })) => {
                    let r = self.window(i, j).robot(i);
                    r.travel_steps += 1;
                    r.travel_new_cells += u64::from(a.new_cells);
                }
                _ => {}
            }
        }
    }

    /// The closed records and, closed as open at the end, the pending ones.
    fn records(&self, end_step: u64) -> Vec<WindowRecord> {
        let mut out = self.closed.clone();
        out.extend(self.pending.iter().map(|p| p.clone().close(WindowOutcome::OpenAtEnd, end_step)));
        out
    }
}

/// Index of the pair `(a, b)` among all pairs of an `n`-robot team, in `(0,1), (0,2), …`
/// order: the pair's mandatory-rendezvous offset.
pub fn pair_index(a: usize, b: usize, n: usize) -> usize {
    let (a, b) = (a.min(b), a.max(b));
    a * n - a * (a + 1) / 2 + (b - a - 1)
}

/// Whether the window of `i` with `j` is a mandatory rendezvous.
pub fn is_forced(r: &Robot, j: usize, cfg: &SimConfig) -> bool {
    let n = r.windows.len();
    r.windows[j].missed >= cfg.windows.missed_limit + pair_index(r.id, j, n) as u32
}

fn grace(r: &Robot, j: usize, cfg: &SimConfig) -> u64 {
    if is_forced(r, j, cfg) { cfg.windows.forced_wait_steps } else { cfg.windows.wait_steps }
}

/// Mandatory rendezvous that may fail in a row before a pair gives its corridor up until it
/// next meets (a corridor one robot cannot reach would otherwise hold both forever).
pub const FORCED_ATTEMPTS: u32 = 3;

/// Drops a target or wait that served the window with `j`.
fn release(r: &mut Robot, j: usize) {
    if r.wait.is_some_and(|w| w.teammate == Some(j)) {
        r.wait = None;
    }
    if let Some(t) = r.target
        && matches!(t.kind, TargetKind::Detour { teammate } | TargetKind::CommPoint { teammate } if teammate == j)
    {
        r.clear_target();
    }
}

/// Phase 3 for MACE: subteam `group` is in contact at step `t`.
fn on_contact(
    v: &mut TrialView<'_, '_>,
    log: &mut WindowLog,
    group: &[usize],
    map_changed: bool,
    var: &Variants,
) {
    let t = v.t;
    let cfg = v.p.cfg;
    let mut rescheduled = Vec::new();
    for (ia, &a) in group.iter().enumerate() {
        for &b in &group[ia + 1..] {
            let w = &v.robots[a].windows[b];
            let open = t + cfg.windows.lookahead_steps >= w.t_c;
            // A pair that went for its window (a mandatory rendezvous departs before the
            // window opens) and meets on the way on a changed map met for that window: it
            // is rescheduled like any meeting, and recorded and counted as one.
            let pursued = w.pursued || v.robots[b].windows[a].pursued;
            let open = open || (map_changed && pursued);
            if open {
                v.comm.windows_scheduled += 1;
                v.comm.windows_successful += 1;
                v.events.push(Event::WindowSuccess { a, b });
            }
            if open || map_changed {
                for (me, other) in [(a, b), (b, a)] {
                    let r = &mut v.robots[me];
                    let w = &mut r.windows[other];
                    if open && (w.reached || w.pursued) {
                        v.comm.windows_attended += 1;
                        r.stats.windows_attended += 1;
                    }
                    w.t_c = t + cfg.windows.interval_steps;
                    w.missed = 0;
                    w.pursued = false;
                    w.reached = false;
                    w.dropped = false;
                    release(r, other);
                }
                rescheduled.push((a, b, open));
            }
        }
    }
    if map_changed {
        update_corridors(v, group, var);
    }
    for (a, b, open) in rescheduled {
        if open && log.window(a, b).forced() {
            v.comm.forced_rendezvous += 1;
        }
        let how = if open { Closing::Met } else { Closing::Replaced };
        log.reschedule(v.robots, a, b, t, cfg, how);
    }
}

/// `updateCommPoints` (Algorithm 3) for every pair of `group`, on the leader's fused belief,
/// after `react::update_regions` left the subteam's regions in the workspace.
fn update_corridors(v: &mut TrialView<'_, '_>, group: &[usize], var: &Variants) {
    let t = v.t;
    let cfg = v.p.cfg;
    let leader = group[0];
    let n = v.robots.len();
    let belief = &v.robots[leader].belief;
    let geom = *belief.geometry();
    let free = |i: usize| belief.at(i) == Belief::Free;
    let blocked = |c: Cell| belief.get(c) != Some(Belief::Free);
    // clusterAcrossTeam over the current regions, anchored at each robot's claimed region.
    let regions: Vec<WeightedPoint> = v
        .ws
        .regions
        .iter()
        .map(|r| WeightedPoint { point: r.point, weight: f64::from(r.weight) })
        .collect();
    let plans = &v.robots[leader].plans;
    let anchors: Vec<Option<Cell>> = (0..n).map(|k| plans.get(k).and_then(|p| p.region)).collect();
    let fallback: Vec<Cell> = (0..n)
        .map(|k| {
            if group.contains(&k) {
                v.robots[k].pos
            } else {
                plans.get(k).and_then(|p| p.frontier).unwrap_or(v.robots[leader].pos)
            }
        })
        .collect();
    let centroids = match var.anchor {
        CorridorAnchor::Centroid => cluster_across_team(&regions, &anchors, &fallback),
        // Variant: where each robot is going, its claimed region.
        CorridorAnchor::Region => (0..n)
            .map(|k| {
                let c = anchors[k].unwrap_or(fallback[k]);
                [f64::from(c.x), f64::from(c.y)]
            })
            .collect(),
    };
    let graph = PlanningGraph::build(&geom, free, v.p.spacing_cells);
    // Variant: end points far from every fused frontier cost more.
    let penalty = var.frontier_weight.and_then(|weight| {
        frontier_penalty(&graph, &v.ws.frontiers, weight, free, &mut v.ws.aux_field)
    });
    let labels = graph.component_labels();
    // One memo for all pairs: their wavefronts cross largely the same vertices.
    let mut memo = CommNeighbourMemo::for_graph(&graph);
    let mut results = Vec::new();
    for (ia, &a) in group.iter().enumerate() {
        for &b in &group[ia + 1..] {
            // Snap both centroids into the part of G_move the pair can reach (the component
            // nearest robot `a`, which stands in the same subteam as `b`).
            let pos_a = v.robots[a].pos;
            let home = graph
                .nearest_vertex([f64::from(pos_a.x), f64::from(pos_a.y)])
                .map(|v| labels[v as usize]);
            let snap =
                |c: [f64; 2]| graph.nearest_vertex_where(c, |v| Some(labels[v as usize]) == home);
            let points = match (snap(centroids[a]), snap(centroids[b])) {
                (Some(va), Some(vb)) => solve_comm_points_penalised(
                    &graph,
                    &cfg.comm,
                    &blocked,
                    va,
                    vb,
                    penalty.as_deref(),
                    &mut v.ws.corridor,
                    &mut memo,
                )
                .map(|p| (graph.cell(p.v_i), graph.cell(p.v_j))),
                _ => None,
            };
            let corridor = match points {
                Some((ca, cb)) => corridor_cells(
                    ca,
                    cb,
                    &cfg.comm,
                    geom.resolution_m(),
                    &blocked,
                    cfg.windows.corridor_max_cells,
                ),
                // No communication edge between the two areas: a directly linked pair meets
                // where it stands now; a pair linked only through relays keeps its corridor.
                None if v.links.linked(a, b) => corridor_cells(
                    pos_a,
                    v.robots[b].pos,
                    &cfg.comm,
                    geom.resolution_m(),
                    &blocked,
                    cfg.windows.corridor_max_cells,
                ),
                None => v.robots[a].windows[b].corridor.clone(),
            };
            results.push((a, b, corridor));
        }
    }
    for (a, b, corridor) in results {
        v.events.push(Event::WindowScheduled {
            a,
            b,
            t_c: t + cfg.windows.interval_steps,
            corridor_cells: corridor.len(),
        });
        v.robots[b].windows[a].corridor.clone_from(&corridor);
        v.robots[a].windows[b].corridor = corridor;
    }
}

/// Per vertex of `graph`: `weight` times its path distance (cells, on the belief `free`
/// describes) to the nearest of `frontiers`; a vertex no frontier reaches gets the largest
/// finite value. `None` without frontiers.
fn frontier_penalty(
    graph: &PlanningGraph,
    frontiers: &[mace_core::frontier::Frontier],
    weight: f64,
    free: impl Fn(usize) -> bool,
    field: &mut DistanceField,
) -> Option<Vec<f64>> {
    if frontiers.is_empty() {
        return None;
    }
    let reps: Vec<Cell> = frontiers.iter().map(|f| f.rep).collect();
    field.compute(free, &reps, None);
    let mut pen: Vec<f64> =
        (0..graph.vertex_count() as u32).map(|v| field.cells_at(graph.cell(v))).collect();
    let worst = pen.iter().copied().filter(|d| d.is_finite()).fold(0.0, f64::max);
    for p in &mut pen {
        *p = weight * if p.is_finite() { *p } else { worst };
    }
    Some(pen)
}

/// Phase 4 for MACE: windows that passed without contact are missed. Both robots of a pair
/// apply the same rule to the same values; events are counted once per pair.
fn close_windows(v: &mut TrialView<'_, '_>, log: &mut WindowLog) {
    let t = v.t;
    let cfg = v.p.cfg;
    let n = v.robots.len();
    for i in 0..n {
        for j in 0..n {
            if i == j || v.links.connected(i, j) {
                continue;
            }
            let g = grace(&v.robots[i], j, cfg);
            let r = &mut v.robots[i];
            let w = &mut r.windows[j];
            if t <= w.t_c + g {
                continue;
            }
            if w.reached {
                v.comm.windows_attended += 1;
                r.stats.windows_attended += 1;
            }
            w.missed += 1;
            w.t_c = t + cfg.windows.interval_steps;
            w.pursued = false;
            w.reached = false;
            w.dropped = false;
            let missed = w.missed;
            if missed >= cfg.windows.missed_limit + pair_index(i, j, n) as u32 + FORCED_ATTEMPTS {
                w.corridor.clear();
            }
            release(r, j);
            if i < j {
                v.comm.windows_scheduled += 1;
                v.comm.windows_missed += 1;
                v.events.push(Event::WindowMissed { a: i, b: j, missed });
                if missed == cfg.windows.missed_limit + pair_index(i, j, n) as u32 {
                    v.events.push(Event::ForcedRendezvous { a: i, b: j });
                }
                if log.window(i, j).forced() {
                    v.comm.forced_rendezvous += 1;
                }
                log.reschedule(v.robots, i, j, t, cfg, Closing::Missed);
            }
        }
    }
}

/// Steps of margin a mandatory rendezvous keeps when it departs just in time.
const DEPARTURE_MARGIN_STEPS: f64 = 2.0;

/// Whether the window with `j` is open for planning at `t`: within the lookahead,
/// `t > t_c − δ` (Algorithm 1), or, for a mandatory rendezvous, when the corridor is so far
/// that the robot must leave now to be there by `t_c` (its last measured distance plus what
/// it may have driven since).
fn is_open(r: &Robot, j: usize, t: u64, speed_cells: f64, cfg: &SimConfig) -> bool {
    let w = &r.windows[j];
    if w.corridor.is_empty() {
        return false;
    }
    if within_lookahead(w.t_c, t, cfg) {
        return true;
    }
    is_forced(r, j, cfg) && {
        let bound = w.dist_cells + (t - w.dist_step) as f64 * speed_cells;
        t as f64 + bound / speed_cells + DEPARTURE_MARGIN_STEPS >= w.t_c as f64
    }
}

/// `t > t_c − δ`: the window at `t_c` is within the lookahead at `t`.
fn within_lookahead(t_c: u64, t: u64, cfg: &SimConfig) -> bool {
    t + cfg.windows.lookahead_steps > t_c
}

/// `t = t_c − δ + 1`: the first step of [`within_lookahead`], the one step at which an
/// unforced window opens for planning.
fn opens_now(t_c: u64, t: u64, cfg: &SimConfig) -> bool {
    t + cfg.windows.lookahead_steps == t_c + 1
}

/// Before planning: a window that opens now (or a mandatory one that must be left for now)
/// interrupts a default target, so the robot reconsiders once with the window in mind; an
/// expired wait ends.
fn before_plan(v: &mut TrialView<'_, '_>, i: usize) {
    let t = v.t;
    let cfg = v.p.cfg;
    let speed = v.p.speed_cells;
    let r = &mut v.robots[i];
    if r.wait.is_some_and(|w| w.until < t) {
        r.wait = None;
    }
    if r.target.is_some_and(|x| x.kind == TargetKind::Frontier) {
        let interrupt = (0..r.windows.len()).any(|j| {
            let w = &r.windows[j];
            j != i
                && !w.pursued
                && !w.dropped
                && (opens_now(w.t_c, t, cfg) || is_forced(r, j, cfg))
                && is_open(r, j, t, speed, cfg)
        });
        if interrupt {
            r.clear_target();
        }
    }
}

/// A robot reached a point of `C_ij`: it waits for `j` until the window's grace ends.
fn start_waiting(r: &mut Robot, j: usize, cfg: &SimConfig) {
    let until = r.windows[j].t_c + grace(r, j, cfg);
    r.windows[j].reached = true;
    r.wait = Some(Wait { teammate: Some(j), until });
}

/// Phase 5 for MACE: a comm-aware target when a window is within `δ` and a route fits,
/// otherwise default exploration.
fn plan(v: &mut TrialView<'_, '_>, log: &mut WindowLog, i: usize, var: &Variants) -> Option<Route> {
    let t = v.t;
    let cfg = v.p.cfg;
    let speed = v.p.speed_cells;
    let r = &v.robots[i];
    let n = r.windows.len();
    // Mandatory rendezvous first, in pair order (every robot applies the same order, so the
    // two robots of the lowest forced pair go for each other); then the other open windows,
    // the teammate out of contact longest first.
    let mut open: Vec<(bool, usize, u64, usize)> = (0..n)
        .filter(|&j| j != i && !r.windows[j].dropped && is_open(r, j, t, speed, cfg))
        .map(|j| {
            let forced = is_forced(r, j, cfg);
            (!forced, if forced { pair_index(i, j, n) } else { 0 }, r.windows[j].last_contact, j)
        })
        .collect();
    if open.is_empty() {
        let target = v.explore(i);
        if !v.robots[i].done {
            measure_corridors(&mut v.robots[i], v.ws, t);
        }
        return target;
    }
    open.sort_unstable();
    let has_frontiers = explore::prepare(&mut v.robots[i], v.p, v.ws, t);
    // The detour needs exact distances to the corridor and to every frontier, also beyond
    // a planning radius (`exploration.plan_radius_m`): the full field, which is the one
    // `prepare` left unless a radius limited it.
    explore::compute_robot_field(&v.robots[i], v.ws);
    if !has_frontiers {
        v.ws.frontiers.clear();
    }
    measure_corridors(&mut v.robots[i], v.ws, t);
    for (k, &(_, _, _, j)) in open.iter().enumerate() {
        if let Some(route) = detour(v, i, j, var) {
            log.window(i, j).pursue(i);
            for &(_, _, _, later) in &open[k + 1..] {
                log.window(i, later).reasons(i).other_window = true;
            }
            return Some(route);
        }
        log.window(i, j).reasons(i).no_route = true;
    }
    let r = &mut v.robots[i];
    if !has_frontiers {
        if !r.done {
            r.done = true;
            v.events.push(Event::RobotDone { robot: i });
        }
        return None;
    }
    let target = explore::pick_frontier(r, v.ws, t);
    if target.is_none() && !r.done {
        r.done = true;
        v.events.push(Event::RobotDone { robot: i });
    }
    target.map(Route::new)
}

/// Records the robot's distance to each corridor from the field just computed, for the
/// just-in-time departure of mandatory rendezvous.
fn measure_corridors(r: &mut Robot, ws: &Workspace, t: u64) {
    for w in &mut r.windows {
        if !w.corridor.is_empty() {
            w.dist_cells = w
                .corridor
                .iter()
                .map(|&c| ws.robot_field.cells_at(c))
                .fold(f64::INFINITY, f64::min);
            w.dist_step = t;
        }
    }
}

/// The detour decision for teammate `j` (after `explore::prepare`): `Some(target)` with its
/// path in `ws.path`, or `None` to try another teammate / explore normally.
fn detour(v: &mut TrialView<'_, '_>, i: usize, j: usize, var: &Variants) -> Option<Route> {
    let t = v.t;
    let p = &v.p;
    let cfg = p.cfg;
    let ws = &mut v.ws;
    let r = &mut v.robots[i];
    let belief = &r.belief;
    let free = |k: usize| belief.at(k) == Belief::Free;
    let forced = is_forced(r, j, cfg);
    let w = &r.windows[j];
    let budget = (w.t_c as f64 - t as f64) * p.speed_cells;
    let slack = cfg.windows.slack_steps as f64 * p.speed_cells;
    // Variant: an unforced window is pursued only if the partner, from where its last known
    // plan sends it, could also reach the corridor in time (a straight-line lower bound, so
    // only a partner that surely cannot make it is ruled out).
    if var.partner_aware && !forced {
        let partner = r.plans.get(j).and_then(|p| p.frontier.or(p.region));
        if let Some(at) = partner {
            let d = w.corridor.iter().map(|&c| at.octile_cells(c)).fold(f64::INFINITY, f64::min);
            if d > budget + slack {
                return None;
            }
        }
    }
    if w.corridor.contains(&r.pos) {
        ws.path.clear();
        ws.path.push(r.pos);
        r.windows[j].pursued = true;
        return Some(Route::new(Target { cell: r.pos, kind: TargetKind::CommPoint { teammate: j } }));
    }
    // Sinks: the corridor cells nearest to the robot.
    let mut sinks: Vec<(f64, Cell)> = w
        .corridor
        .iter()
        .map(|&c| (ws.robot_field.cells_at(c), c))
        .filter(|(d, _)| d.is_finite())
        .collect();
    if sinks.is_empty() {
        return None;
    }
    sinks.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    // Variant: a mandatory trip longer than the cap is dropped; the window passes as missed.
    if let Some(fraction) = var.cap_fraction
        && forced
        && sinks[0].0 / p.speed_cells > fraction * cfg.windows.interval_steps as f64
    {
        r.windows[j].dropped = true;
        return None;
    }
    sinks.truncate(cfg.vop.max_sinks.min(ws.sink_fields.len()));
    r.stats.vop_solves += 1;

    // Candidate frontiers: worth something and reachable to a sink within the budget on
    // their own; the best by prize.
    let shift = cfg.exploration.frontier_weights.alignment;
    let mut cands: Vec<(f64, usize)> = Vec::new();
    if budget > 0.0 && !ws.frontiers.is_empty() {
        let limit = budget + 1.0;
        for (s, &(_, c)) in sinks.iter().enumerate() {
            ws.sink_fields[s].compute(free, &[c], Some(limit));
        }
        for (k, f) in ws.frontiers.iter().enumerate() {
            let prize = ws.u_no_d[k] + shift;
            let d0 = ws.robot_field.cells_at(f.rep);
            if !(prize > 0.0 && d0.is_finite()) {
                continue;
            }
            let back = (0..sinks.len())
                .map(|s| ws.sink_fields[s].cells_at(f.rep))
                .fold(f64::INFINITY, f64::min);
            if d0 + back <= budget {
                cands.push((prize, k));
            }
        }
        cands.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        cands.truncate(cfg.vop.max_frontiers);
    }
    let (kf, ks) = (cands.len(), sinks.len());
    let n = 1 + kf + ks;
    // Node 0 is the robot, 1..=kf frontiers, then the sinks. Robot and sink distances are
    // exact field values; frontier-to-frontier distances are the best lower bound the fields
    // give (triangle inequality through the robot and each sink, and the octile distance),
    // which is exact along a corridor and optimistic around corners — the route is re-solved
    // after every frontier, and its first leg and last leg are exact.
    let cell_of = |node: usize| {
        if node == 0 {
            r.pos
        } else if node <= kf {
            ws.frontiers[cands[node - 1].1].rep
        } else {
            sinks[node - 1 - kf].1
        }
    };
    let mut dist = vec![0.0f64; n * n];
    let mut prizes = vec![0.0f64; n];
    for (slot, &(prize, _)) in cands.iter().enumerate() {
        prizes[1 + slot] = prize;
    }
    let field_dist = |a: usize, b: usize| -> f64 {
        // Distance between nodes when one of them is the robot or a sink.
        let (ca, cb) = (cell_of(a), cell_of(b));
        if a == 0 {
            ws.robot_field.cells_at(cb)
        } else if b == 0 {
            ws.robot_field.cells_at(ca)
        } else if a > kf && budget > 0.0 {
            ws.sink_fields[a - 1 - kf].cells_at(cb)
        } else if b > kf && budget > 0.0 {
            ws.sink_fields[b - 1 - kf].cells_at(ca)
        } else {
            ca.octile_cells(cb)
        }
    };
    for a in 0..n {
        for b in a + 1..n {
            let d = if a == 0 || a > kf || b > kf {
                let d = field_dist(a, b);
                // Sink-to-sink pairs are symmetric fields; take the larger to be safe.
                if a > kf && b > kf { d.max(field_dist(b, a)) } else { d }
            } else {
                let (ca, cb) = (cell_of(a), cell_of(b));
                let mut lb = ca.octile_cells(cb);
                lb = lb.max((ws.robot_field.cells_at(ca) - ws.robot_field.cells_at(cb)).abs());
                for s in 0..ks {
                    let (da, db) = (ws.sink_fields[s].cells_at(ca), ws.sink_fields[s].cells_at(cb));
                    if da.is_finite() && db.is_finite() {
                        lb = lb.max((da - db).abs());
                    }
                }
                lb
            };
            dist[a * n + b] = d;
            dist[b * n + a] = d;
        }
    }
    let sink_nodes: Vec<usize> = (1 + kf..n).collect();
    let options = SolveOptions { max_sinks: cfg.vop.max_sinks };
    let solution =
        VopInstance::new(dist, 0, sink_nodes, prizes, budget.max(0.0)).ok().and_then(|inst| {
            ws.vop.plan_detour(&inst, &options, slack + budget.min(0.0)).map(|s| (s, inst))
        });
    let (node, kind, length, slack_route) = match solution {
        Some((s, _)) => {
            let first = s.first_waypoint();
            let kind = if first <= kf {
                TargetKind::Detour { teammate: j }
            } else {
                TargetKind::CommPoint { teammate: j }
            };
            (first, kind, s.length, s.kind == RouteKind::Slack)
        }
        // A mandatory rendezvous goes to the nearest corridor cell whatever the cost.
        None if forced => (1 + kf, TargetKind::CommPoint { teammate: j }, sinks[0].0, true),
        None => return None,
    };
    let cell = cell_of(node);
    ws.robot_field.path_to(free, cell, &mut ws.path);
    if ws.path.is_empty() {
        return None;
    }
    r.windows[j].pursued = true;
    v.events.push(Event::Detour {
        robot: i,
        teammate: j,
        length_cells: length,
        slack: slack_route,
    });
    Some(Route::new(Target { cell, kind }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Trial;
    use crate::config::{FrontierConfig, SimConfig, WindowConfig};
    use crate::strategy::Strategy;
    use mace_core::formats::ascii;
    use mace_core::grid::TruthGrid;

    /// A long room; robot 0 knows all of it but a pocket on the top row, whose edge is the
    /// only frontier.
    const ROOM: &str = "
        ################################################################################
        #..............................................................................#
        #..............................................................................#
        #..............................................................................#
        ################################################################################
    ";

    fn scenario(truth: &TruthGrid, corridor: Vec<Cell>, budget_steps: u64) -> Option<Target> {
        scenario_with(truth, corridor, budget_steps, &Variants::PAPER, |_| ()).0
    }

    /// [`scenario`] with the variant mechanisms `var`, after `setup` changed robot 0; also
    /// returns robot 0's window with robot 1 after planning.
    fn scenario_with(
        truth: &TruthGrid,
        corridor: Vec<Cell>,
        budget_steps: u64,
        var: &Variants,
        setup: impl FnOnce(&mut Robot),
    ) -> (Option<Target>, crate::robot::PairWindow) {
        let cfg = SimConfig {
            team_size: 2,
            lidar_range_m: 3.0,
            frontier: FrontierConfig { min_cells: 1, ..FrontierConfig::default() },
            windows: WindowConfig {
                interval_steps: 100,
                lookahead_steps: 60,
                slack_steps: 5,
                ..WindowConfig::default()
            },
            ..SimConfig::default()
        };
        let mut trial =
            Trial::new("room", truth, Cell::new(10, 2), &cfg, Strategy::Mace, 0).unwrap();
        let (_, mut v) = trial.split();
        let r = &mut v.robots[0];
        let geom = *truth.geometry();
        let before = r.journal.len();
        for i in 0..geom.len() {
            let c = geom.cell(i);
            let pocket = c.y == 1 && (40..=44).contains(&c.x);
            if !pocket && r.belief.at(i) == Belief::Unknown {
                r.belief.set(i, truth.at(i).into());
                r.journal.push(i as u32);
            }
        }
        r.absorb_journal_tail(before, |_| ());
        r.windows[1].t_c = v.t + budget_steps;
        r.windows[1].corridor = corridor;
        r.clear_target();
        setup(r);
        let mut log = WindowLog::new(&cfg, truth.geometry());
        let target = plan(&mut v, &mut log, 0, var).map(|route| route.target());
        (target, v.robots[0].windows[1].clone())
    }

    fn partner_at(r: &mut Robot, at: Cell) {
        r.plans.set(1, mace_core::plans::Plan { stamp: 0, region: Some(at), frontier: Some(at) });
    }

    #[test]
    fn partner_aware_pursuit_refuses_when_the_partner_cannot_make_it() {
        let truth = ascii::parse(ROOM).unwrap().truth;
        let corridor = vec![Cell::new(48, 2), Cell::new(49, 2)];
        let partner = Variants { partner_aware: true, ..Variants::PAPER };
        // The partner's plan is 150 cells from the corridor: more than the 50-step budget
        // plus 5 of slack even in a straight line.
        let far = |r: &mut Robot| partner_at(r, Cell::new(200, 2));
        let (paper, _) = scenario_with(&truth, corridor.clone(), 50, &Variants::PAPER, far);
        assert_eq!(paper.unwrap().kind, TargetKind::Detour { teammate: 1 }, "the paper goes");
        let (t, w) = scenario_with(&truth, corridor.clone(), 50, &partner, far);
        assert_eq!(t.unwrap().kind, TargetKind::Frontier, "partner-aware explores on: {t:?}");
        assert!(!w.pursued);
        // A partner 12 cells away can make it: the detour is taken.
        let near = |r: &mut Robot| partner_at(r, Cell::new(60, 2));
        let (t, w) = scenario_with(&truth, corridor, 50, &partner, near);
        assert_eq!(t.unwrap().kind, TargetKind::Detour { teammate: 1 }, "{t:?}");
        assert!(w.pursued);
    }

    #[test]
    fn the_cap_drops_a_long_mandatory_trip() {
        let truth = ascii::parse(ROOM).unwrap().truth;
        // Forced (missed = missed_limit), corridor 68 cells away, Δc = 100: the paper goes
        // whatever the cost; a cap of 0.5 Δc = 50 steps drops it, a cap of 0.9 does not.
        let corridor = vec![Cell::new(78, 2), Cell::new(77, 3)];
        let forced = |r: &mut Robot| r.windows[1].missed = WindowConfig::default().missed_limit;
        let (paper, w) = scenario_with(&truth, corridor.clone(), 50, &Variants::PAPER, forced);
        assert_eq!(paper.unwrap().kind, TargetKind::CommPoint { teammate: 1 });
        assert!(w.pursued && !w.dropped);
        let cap = |f| Variants { cap_fraction: Some(f), ..Variants::PAPER };
        let (t, w) = scenario_with(&truth, corridor.clone(), 50, &cap(0.5), forced);
        assert_eq!(t.unwrap().kind, TargetKind::Frontier, "dropped: {t:?}");
        assert!(w.dropped && !w.pursued, "{w:?}");
        let (t, w) = scenario_with(&truth, corridor, 50, &cap(0.9), forced);
        assert_eq!(t.unwrap().kind, TargetKind::CommPoint { teammate: 1 }, "under the cap");
        assert!(!w.dropped);
    }

    /// Two robots in [`ROOM`] with a 3 m LiDAR, windows every 100 steps, lookahead 60.
    fn two_in_the_room() -> SimConfig {
        SimConfig {
            team_size: 2,
            lidar_range_m: 3.0,
            windows: WindowConfig {
                interval_steps: 100,
                lookahead_steps: 60,
                ..WindowConfig::default()
            },
            ..SimConfig::default()
        }
    }

    #[test]
    fn a_dropped_trip_is_missed_and_no_longer_interrupts() {
        let truth = ascii::parse(ROOM).unwrap().truth;
        let cfg = two_in_the_room();
        let mut trial = Trial::new("room", &truth, Cell::new(10, 2), &cfg, Strategy::Mace, 0).unwrap();
        let (_, mut v) = trial.split();
        v.t = 10;
        for k in 0..2 {
            let w = &mut v.robots[k].windows[1 - k];
            w.t_c = 40;
            w.missed = cfg.windows.missed_limit;
            w.corridor = vec![Cell::new(78, 2)];
            w.dist_cells = 68.0;
            w.dist_step = 10;
        }
        v.robots[0].windows[1].dropped = true;
        v.robots[0].set_target(
            Target { cell: Cell::new(12, 2), kind: TargetKind::Frontier },
            &[Cell::new(10, 2), Cell::new(11, 2), Cell::new(12, 2)],
        );
        assert!(is_open(&v.robots[0], 1, v.t, v.p.speed_cells, &cfg), "forced and due to leave");
        before_plan(&mut v, 0);
        assert!(v.robots[0].target.is_some(), "a dropped trip does not interrupt");
        // It passes as missed at the end of its grace, and the next window is not dropped.
        let mut log = WindowLog::new(&cfg, truth.geometry());
        v.t = 40 + cfg.windows.forced_wait_steps + 1;
        assert!(!v.links.connected(0, 1), "a new trial has no links yet");
        close_windows(&mut v, &mut log);
        let w = &v.robots[0].windows[1];
        assert_eq!(w.missed, cfg.windows.missed_limit + 1, "missed");
        assert!(!w.dropped, "the next window starts afresh");
        assert_eq!(v.robots[1].windows[0].missed, w.missed);
    }

    /// Robot 0 knowing the whole room, regions and plans set, the corridor of pair (0, 1)
    /// after an encounter computed with `var`.
    fn corridor_after_encounter(var: &Variants, frontiers: &[Cell]) -> Vec<Cell> {
        let truth = ascii::parse(ROOM).unwrap().truth;
        let cfg = SimConfig { team_size: 2, lidar_range_m: 3.0, ..SimConfig::default() };
        let mut trial = Trial::new("room", &truth, Cell::new(10, 2), &cfg, Strategy::Mace, 0).unwrap();
        let (_, mut v) = trial.split();
        let geom = *truth.geometry();
        let r = &mut v.robots[0];
        for i in 0..geom.len() {
            r.belief.set(i, truth.at(i).into());
        }
        // Robot 0 claims a region at x = 20, robot 1 one at x = 70; a heavy unclaimed region
        // at x = 35 goes to robot 0's cluster and pulls its centroid there.
        let region = |x, weight| mace_core::regions::Region {
            point: Cell::new(x, 2),
            weight,
            gain: 1.0,
            members: 1,
        };
        v.ws.regions = vec![region(20, 1), region(70, 1), region(35, 50)];
        for (k, x) in [(0, 20), (1, 70)] {
            let plan = mace_core::plans::Plan { stamp: 1, region: Some(Cell::new(x, 2)), frontier: None };
            v.robots[0].plans.set(k, plan);
        }
        v.ws.frontiers = frontiers
            .iter()
            .map(|&c| mace_core::frontier::Frontier { rep: c, size: 4, centroid: [f64::from(c.x), f64::from(c.y)] })
            .collect();
        update_corridors(&mut v, &[0, 1], var);
        let c = v.robots[0].windows[1].clone().corridor;
        assert_eq!(c, v.robots[1].windows[0].corridor, "both robots hold it");
        assert!(!c.is_empty());
        c
    }

    #[test]
    fn region_anchors_put_the_corridor_where_the_robots_go() {
        let near = |c: &[Cell], x: i32| c.iter().any(|p| (p.x - x).abs() <= 3);
        let paper = corridor_after_encounter(&Variants::PAPER, &[]);
        assert!(!near(&paper, 20), "the centroid is pulled to x ≈ 35: {paper:?}");
        let anchored = Variants { anchor: CorridorAnchor::Region, ..Variants::PAPER };
        let c = corridor_after_encounter(&anchored, &[]);
        assert!(near(&c, 20) && near(&c, 70), "at the claimed regions: {c:?}");
    }

    #[test]
    fn frontier_preference_puts_the_corridor_next_to_a_frontier() {
        let anchored = Variants { anchor: CorridorAnchor::Region, ..Variants::PAPER };
        let frontier = [Cell::new(60, 2)];
        let plain = corridor_after_encounter(&anchored, &frontier);
        assert!(plain.iter().any(|p| p.x < 40), "spans the two regions: {plain:?}");
        let preferring = Variants { frontier_weight: Some(2.0), ..anchored };
        let c = corridor_after_encounter(&preferring, &frontier);
        assert!(c.iter().all(|p| (p.x - 60).abs() <= 12), "by the frontier: {c:?}");
    }


    #[test]
    fn a_cheap_detour_is_taken() {
        let truth = ascii::parse(ROOM).unwrap().truth;
        // Frontier ~32 cells ahead, corridor 6 beyond it: 38 of a 50-step budget.
        let t = scenario(&truth, vec![Cell::new(48, 2), Cell::new(49, 2)], 50).unwrap();
        assert_eq!(t.kind, TargetKind::Detour { teammate: 1 }, "{t:?}");
        assert!((39..=45).contains(&t.cell.x), "the first waypoint is the frontier: {t:?}");
    }

    #[test]
    fn an_expensive_detour_is_not_taken() {
        let truth = ascii::parse(ROOM).unwrap().truth;
        // The corridor is 68 cells away: more than the 50-step budget plus 5 of slack.
        let t = scenario(&truth, vec![Cell::new(78, 2), Cell::new(77, 3)], 50).unwrap();
        assert_eq!(t.kind, TargetKind::Frontier, "{t:?}");
    }

    #[test]
    fn a_late_but_reachable_corridor_uses_the_slack() {
        let truth = ascii::parse(ROOM).unwrap().truth;
        // 20 cells away with 17 steps left and 5 of slack: straight to the corridor.
        let t = scenario(&truth, vec![Cell::new(30, 3)], 17).unwrap();
        assert_eq!(t.kind, TargetKind::CommPoint { teammate: 1 }, "{t:?}");
        assert_eq!(t.cell, Cell::new(30, 3));
    }

    /// Issue 11: the interrupt asked for `t + δ == t_c` while a window is open for planning
    /// only once `t + δ > t_c`, so a robot on a default target never reconsidered when an
    /// unforced window opened. It must reconsider at the step the window opens, and only
    /// then.
    #[test]
    fn interrupt_fires_when_an_unforced_window_opens() {
        let truth = ascii::parse(ROOM).unwrap().truth;
        let cfg = two_in_the_room();
        let delta = cfg.windows.lookahead_steps;
        let interrupted = |t_c_ahead: u64| {
            let mut trial =
                Trial::new("room", &truth, Cell::new(10, 2), &cfg, Strategy::Mace, 0).unwrap();
            let (_, mut v) = trial.split();
            v.t = 10;
            let r = &mut v.robots[0];
            r.set_target(
                Target { cell: Cell::new(12, 2), kind: TargetKind::Frontier },
                &[Cell::new(10, 2), Cell::new(11, 2), Cell::new(12, 2)],
            );
            let w = &mut r.windows[1];
            w.t_c = v.t + t_c_ahead;
            w.corridor = vec![Cell::new(60, 2)];
            assert!(!is_forced(&v.robots[0], 1, &cfg));
            let open = is_open(&v.robots[0], 1, v.t, v.p.speed_cells, &cfg);
            before_plan(&mut v, 0);
            (open, v.robots[0].target.is_none())
        };
        // At t the window is open once t + δ > t_c.
        assert_eq!(interrupted(delta - 1), (true, true), "the window opens now: reconsider");
        assert_eq!(interrupted(delta), (false, false), "not open yet");
        assert_eq!(interrupted(delta - 2), (true, false), "open since the last step: once only");
    }

    #[test]
    fn pair_indices_are_distinct() {
        let n = 4;
        let mut seen = Vec::new();
        for a in 0..n {
            for b in a + 1..n {
                assert_eq!(pair_index(a, b, n), pair_index(b, a, n));
                seen.push(pair_index(a, b, n));
            }
        }
        assert_eq!(seen, (0..6).collect::<Vec<_>>());
    }
}
