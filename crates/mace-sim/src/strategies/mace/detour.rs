//! Planning in MACE (paper Sec. IV-C, Algorithm 1; SPEC §6): when a window is open, the
//! orienteering detour decision. The robot solves the budgeted orienteering problem from
//! its position through frontiers to a sink of the corridor `C_ij` within the budget
//! `B = t_c − t`, takes the route's first waypoint as its target and re-solves after each
//! frontier (receding horizon); without a route that fits it explores by default, except for
//! a mandatory rendezvous, which goes to the nearest corridor cell whatever the cost.
//!
//! Two variants change the decision: `mace-partner` skips an unforced window the partner
//! cannot reach ([`mace_partner::partner_cannot_make_it`]), `mace-cap` drops a mandatory
//! trip that is too long ([`mace_cap::exceeds_cap`]).

use super::log::WindowLog;
use super::schedule::{is_idle, is_open, measure_corridors};
use super::{Variants, is_forced, pair_index};
use crate::config::SimConfig;
use crate::explore;
use crate::event::Event;
use crate::robot::{Target, TargetKind};
use crate::strategies::{mace_cap, mace_partner, mace_value};
use crate::view::{Route, TrialView};
use crate::workspace::Workspace;
use mace_core::frontier::Frontier;
use mace_core::grid::{Belief, Cell};
use mace_core::orienteering::{RouteKind, SolveOptions, VopInstance};

/// Phase 5 for MACE: a comm-aware target when a window is within `δ` and a route fits,
/// otherwise default exploration.
pub(super) fn plan(
    v: &mut TrialView<'_, '_>,
    log: &mut WindowLog,
    i: usize,
    var: &Variants,
) -> Option<Route> {
    let t = v.t;
    let cfg = v.p.cfg;
    let speed = v.p.speed_cells;
    let r = &v.robots[i];
    let n = r.windows.len();
    for j in (0..n).filter(|&j| j != i && is_idle(r, j)) {
        log.window(i, j).reasons(i).nothing_new = true;
    }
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
    for (k, &(unforced, _, _, j)) in open.iter().enumerate() {
        // Variant: an unforced window is pursued only when the meeting is worth its cost.
        if let Some(ratio) = var.value_ratio
            && unforced
            && not_worth(v, i, j, ratio)
        {
            log.window(i, j).reasons(i).not_worth = true;
            continue;
        }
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

/// Whether the window of `i` with `j` is not worth its trip and wait at `ratio`
/// ([`mace_value::worth`]), the trip measured just now.
fn not_worth(v: &TrialView<'_, '_>, i: usize, j: usize, ratio: f64) -> bool {
    let r = &v.robots[i];
    let cfg = v.p.cfg;
    let geom = r.belief.geometry();
    let radius_cells = cfg.exploration.region_radius_m / geom.resolution_m();
    let steps = r.windows[j].dist_cells / v.p.speed_cells + cfg.windows.wait_steps as f64;
    let worth = mace_value::worth(r, j, v.t, steps, radius_cells, geom);
    mace_value::not_worth_it(worth, ratio)
}

/// The detour decision for teammate `j` (after `explore::prepare`): `Some(target)` with its
/// path in `ws.path`, or `None` to try another teammate / explore normally.
fn detour(v: &mut TrialView<'_, '_>, i: usize, j: usize, var: &Variants) -> Option<Route> {
    let t = v.t;
    let p = &v.p;
    let cfg = p.cfg;
    let ws = &mut *v.ws;
    let r = &mut v.robots[i];
    let belief = &r.belief;
    let free = |k: usize| belief.at(k) == Belief::Free;
    let forced = is_forced(r, j, cfg);
    let w = &r.windows[j];
    let budget = (w.t_c as f64 - t as f64) * p.speed_cells;
    let slack = cfg.windows.slack_steps as f64 * p.speed_cells;
    // Variant: an unforced window is pursued only if the partner could also reach the
    // corridor in time.
    if var.partner_aware
        && !forced
        && mace_partner::partner_cannot_make_it(&r.plans, j, &w.corridor, budget, slack)
    {
        return None;
    }
    if w.corridor.contains(&r.pos) {
        ws.path.clear();
        ws.path.push(r.pos);
        r.windows[j].pursued = true;
        return Some(Route::new(Target { cell: r.pos, kind: TargetKind::CommPoint { teammate: j } }));
    }
    let mut sinks = nearest_sinks(&w.corridor, ws);
    if sinks.is_empty() {
        return None;
    }
    // Variant: a mandatory trip longer than the cap is dropped; the window passes as missed.
    if let Some(fraction) = var.cap_fraction
        && forced
        && mace_cap::exceeds_cap(sinks[0].0, p.speed_cells, fraction, cfg)
    {
        r.windows[j].dropped = true;
        return None;
    }
    sinks.truncate(cfg.vop.max_sinks.min(ws.sink_fields.len()));
    r.stats.vop_solves += 1;

    let cands = candidates(ws, free, &sinks, budget, cfg);
    let nodes = Nodes { robot: r.pos, frontiers: &ws.frontiers, cands: &cands, sinks: &sinks };
    let (kf, n) = (nodes.kf(), nodes.len());
    // `candidates` computed the sink fields only with a budget and frontiers; otherwise they
    // hold an earlier detour's fields and must not be read.
    let fresh = budget > 0.0 && !ws.frontiers.is_empty();
    let dist = distances(&nodes, ws, fresh);
    let mut prizes = vec![0.0f64; n];
    for (slot, &(prize, _)) in cands.iter().enumerate() {
        prizes[1 + slot] = prize;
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
    let cell = nodes.cell(node);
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

/// The sinks of a detour: the cells of `corridor` the robot's field reaches, with their
/// distance in cells, nearest first (ties by cell).
fn nearest_sinks(corridor: &[Cell], ws: &Workspace) -> Vec<(f64, Cell)> {
    let mut sinks: Vec<(f64, Cell)> = corridor
        .iter()
        .map(|&c| (ws.robot_field.cells_at(c), c))
        .filter(|(d, _)| d.is_finite())
        .collect();
    sinks.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    sinks
}

/// Candidate frontiers of a detour, as `(prize, index into ws.frontiers)`: worth something
/// and reachable to a sink within the budget on their own; the best by prize, at most
/// `vop.max_frontiers`. With a budget and frontiers it first computes the field of each of
/// `sinks` into `ws.sink_fields`, bounded by the budget; otherwise there are none and the
/// sink fields stay as they are.
fn candidates<F: Fn(usize) -> bool + Copy>(
    ws: &mut Workspace,
    free: F,
    sinks: &[(f64, Cell)],
    budget: f64,
    cfg: &SimConfig,
) -> Vec<(f64, usize)> {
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
    cands
}

/// The nodes of one detour problem: node 0 is the robot, `1..=kf` the candidate frontiers,
/// then the sinks.
struct Nodes<'a> {
    /// The robot's cell.
    robot: Cell,
    /// The frontiers [`candidates`] indexes.
    frontiers: &'a [Frontier],
    /// The candidate frontiers, `(prize, index into frontiers)`.
    cands: &'a [(f64, usize)],
    /// The sinks, `(distance from the robot, cell)`.
    sinks: &'a [(f64, Cell)],
}

impl Nodes<'_> {
    /// `kf`, the number of candidate frontiers.
    fn kf(&self) -> usize {
        self.cands.len()
    }

    /// The number of nodes.
    fn len(&self) -> usize {
        1 + self.cands.len() + self.sinks.len()
    }

    /// The cell of `node`.
    fn cell(&self, node: usize) -> Cell {
        let kf = self.kf();
        if node == 0 {
            self.robot
        } else if node <= kf {
            self.frontiers[self.cands[node - 1].1].rep
        } else {
            self.sinks[node - 1 - kf].1
        }
    }
}

/// The symmetric distance matrix (row-major, cells) between `nodes`. Robot and sink
/// distances are exact field values; frontier-to-frontier distances are the best lower
/// bound the fields give (triangle inequality through the robot and each sink, and the
/// octile distance), which is exact along a corridor and optimistic around corners — the
/// route is re-solved after every frontier, and its first leg and last leg are exact. The
/// sink fields are read only when `fresh` ([`candidates`] computed them for these sinks:
/// with a positive budget and frontiers); otherwise sink-to-sink distances are octile.
fn distances(nodes: &Nodes<'_>, ws: &Workspace, fresh: bool) -> Vec<f64> {
    let (kf, ks, n) = (nodes.kf(), nodes.sinks.len(), nodes.len());
    let cell_of = |node: usize| nodes.cell(node);
    let mut dist = vec![0.0f64; n * n];
    let field_dist = |a: usize, b: usize| -> f64 {
        // Distance between nodes when one of them is the robot or a sink.
        let (ca, cb) = (cell_of(a), cell_of(b));
        if a == 0 {
            ws.robot_field.cells_at(cb)
        } else if b == 0 {
            ws.robot_field.cells_at(ca)
        } else if a > kf && fresh {
            ws.sink_fields[a - 1 - kf].cells_at(cb)
        } else if b > kf && fresh {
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
    dist
}
