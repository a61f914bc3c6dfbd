//! Where a pair's corridor lies (paper Sec. IV-B, Algorithm 3 `updateCommPoints`; SPEC §5):
//! at an encounter on a changed map, for every pair of the subteam, on the leader's fused
//! belief. Each robot's anchor is its aggregate centroid from `clusterAcrossTeam`; the two
//! anchors snap into the part of the planning graph the pair can reach, and Eq. 5 gives the
//! pair of communication points between them, whose corridor `C_ij` both robots keep.
//!
//! Two variants change this search: `mace-anchor` anchors at the claimed regions
//! ([`mace_anchor::region_anchors`]), `mace-frontier` penalises end points far from
//! frontiers ([`mace_frontier::frontier_penalty`]).

use super::Variants;
use crate::config::CorridorAnchor;
use crate::event::Event;
use crate::strategies::{mace_anchor, mace_frontier};
use crate::view::TrialView;
use mace_core::corridor::{
    CommNeighbourMemo, WeightedPoint, cluster_across_team, corridor_cells,
    solve_comm_points_penalised,
};
use mace_core::grid::{Belief, Cell};
use mace_core::planning_graph::PlanningGraph;

/// `updateCommPoints` (Algorithm 3) for every pair of `group`, on the leader's fused belief,
/// after `react::update_regions` left the subteam's regions in the workspace.
pub(super) fn update_corridors(v: &mut TrialView<'_, '_>, group: &[usize], var: &Variants) {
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
        CorridorAnchor::Region => mace_anchor::region_anchors(&anchors, &fallback),
    };
    let graph = PlanningGraph::build(&geom, free, v.p.spacing_cells);
    // Variant: end points far from every fused frontier cost more.
    let penalty = var.frontier_weight.and_then(|weight| {
        mace_frontier::frontier_penalty(&graph, &v.ws.frontiers, weight, free, &mut v.ws.aux_field)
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
