//! Phase 3 of a step: what a subteam does after exchanging (Algorithm 1, lines 9–15).
//!
//! When the subteam's fused map differs from the map at its last region update by more than
//! `Δm` cells (any member's count; all members then restart it, so the decision is the
//! subteam's), the regions are re-auctioned among its members (Algorithm 2) and every member
//! replans. Strategy-specific reactions follow: MACE pairs close their open windows and, on a
//! changed map, get a new window and corridor; a complete Rendezvous team holds its meeting.
//!
//! Everything here is computed once per subteam, on the lowest-id member's fused belief, and
//! the results are written to every member, so the members of a pair always hold identical
//! copies.

use crate::explore;
use crate::observer::Event;
use crate::robot::TargetKind;
use crate::strategy::Strategy;
use crate::trial::Trial;
use crate::workspace::FieldKey;
use crate::{mace, rendezvous};
use mace_core::auction::auction_regions;
use mace_core::distance_field::DistanceField;
use mace_core::grid::{Belief, Cell};
use mace_core::plans::Plan;
use mace_core::regions::merge_frontier_regions;

/// Runs the reaction phase for every subteam of this step.
pub(crate) fn react(trial: &mut Trial<'_>) {
    let t = trial.t;
    for group in trial.links.groups() {
        for &a in &group {
            for &b in &group {
                if a != b {
                    trial.robots[a].windows[b].last_contact = t;
                }
            }
        }
        let changed = group
            .iter()
            .any(|&k| trial.robots[k].map_change() > trial.p.cfg.exploration.map_change_cells);
        let meeting =
            trial.strategy == Strategy::Rendezvous && rendezvous::meeting_due(trial, &group);
        if changed || meeting {
            update_regions(trial, &group);
        }
        match trial.strategy {
            Strategy::Mace => mace::on_contact(trial, &group, changed),
            Strategy::Rendezvous if meeting => rendezvous::hold_meeting(trial, &group),
            Strategy::Rendezvous | Strategy::Opportunistic => {}
        }
    }
}

/// `UpdateRegions` for subteam `group` (ascending ids): regions from the fused frontiers,
/// the greedy auction, plans stamped now, every member's `m_prev` reset and targets dropped
/// (a member waiting at a communication point keeps waiting; its wait ends in the strategy's
/// reaction if its teammate is here).
pub(crate) fn update_regions(trial: &mut Trial<'_>, group: &[usize]) {
    let t = trial.t;
    let leader = group[0];
    trial.comm.region_updates += 1;
    trial.events.push(Event::RegionsUpdated { members: group.to_vec() });
    let ws = &mut trial.ws;
    {
        let r = &mut trial.robots[leader];
        explore::collect_frontiers(r, &trial.p, ws, t);
        explore::compute_gains(r, ws);
    }
    merge_frontier_regions(
        &ws.frontiers,
        &ws.gains,
        trial.p.region_radius_cells,
        &mut ws.regions,
        &mut ws.region_of,
    );
    // Members whose belief equals the leader's: every member, after a multi-hop exchange.
    let same: Vec<bool> = group
        .iter()
        .map(|&k| {
            k == leader || trial.robots[k].belief.cells() == trial.robots[leader].belief.cells()
        })
        .collect();
    // Such a member replans right after this on the same belief: hand it the gains just
    // computed, so it does not ray-cast them again (they are exact for its belief too).
    for (slot, &k) in group.iter().enumerate().skip(1) {
        if same[slot] {
            let r = &mut trial.robots[k];
            let stamp = r.journal.len() as u32;
            for (f, &g) in ws.frontiers.iter().zip(&ws.gains) {
                r.gains.insert(&r.belief, f.rep, g, stamp);
            }
        }
    }
    // Each member's distances to the regions on the fused map (the leader's belief). A
    // member with the leader's belief gets this field again when it replans: keep it.
    let n_regions = ws.regions.len();
    let mut dist: Vec<f64> = Vec::with_capacity(group.len() * n_regions);
    {
        let belief = &trial.robots[leader].belief;
        for (slot, &k) in group.iter().enumerate() {
            ws.unkeyed_robot_field(|i| belief.at(i) == Belief::Free, trial.robots[k].pos);
            dist.extend(ws.regions.iter().map(|q| ws.robot_field.cells_at(q.point)));
            if same[slot] {
                if ws.prepared_fields.len() <= k {
                    let geom = *belief.geometry();
                    ws.prepared_fields.resize_with(k + 1, || (None, DistanceField::new(&geom)));
                }
                let prepared = &mut ws.prepared_fields[k];
                std::mem::swap(&mut ws.robot_field, &mut prepared.1);
                prepared.0 = Some(FieldKey::of(&trial.robots[k]));
            }
        }
    }
    let rows: Vec<&[f64]> = dist.chunks(n_regions.max(1)).take(group.len()).collect();
    // Claims of robots outside the subteam, from the leader's (merged) plans.
    let plans = &trial.robots[leader].plans;
    let claims: Vec<Cell> = (0..plans.len())
        .filter(|j| !group.contains(j))
        .filter_map(|j| plans.get(j).and_then(|p| p.region))
        .collect();
    let won = if n_regions == 0 {
        vec![None; group.len()]
    } else {
        auction_regions(&ws.regions, &rows, &claims, &trial.p.cfg.exploration.region_weights)
    };
    let region_points: Vec<Cell> = ws.regions.iter().map(|r| r.point).collect();
    for (slot, &k) in group.iter().enumerate() {
        let q = won[slot].map(|w| region_points[w]);
        for &m in group {
            trial.robots[m].plans.set(k, Plan { stamp: t, region: q, frontier: None });
        }
    }
    for &k in group {
        let r = &mut trial.robots[k];
        r.map_at_update = r.journal.len();
        r.last_regions.clone_from(&region_points);
        let keep = matches!(
            r.target.map(|x| x.kind),
            Some(TargetKind::Meeting | TargetKind::CommPoint { .. })
        );
        if !keep {
            r.clear_target();
        }
    }
}
