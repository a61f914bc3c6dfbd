//! Phase 3 of a step: what a subteam does after exchanging (Algorithm 1, lines 9–15).
//!
//! When the subteam's fused map differs from the map at its last region update by more than
//! `Δm` cells (any member's count; all members then restart it, so the decision is the
//! subteam's), or its strategy asks for it ([`StrategyHooks::wants_regions`]), the regions
//! are re-auctioned among its members (Algorithm 2) and every member replans. The
//! strategy's reaction follows ([`StrategyHooks::on_contact`]): MACE pairs close their open
//! windows and, on a changed map, get a new window and corridor; a complete Rendezvous team
//! holds its meeting.
//!
//! Everything here is computed once per subteam, on the lowest-id member's fused belief, and
//! the results are written to every member, so the members of a pair always hold identical
//! copies.

use crate::event::Event;
use crate::explore;
use crate::robot::TargetKind;
use crate::strategy::StrategyHooks;
use crate::view::{Contact, TrialView};
use crate::workspace::FieldKey;
use mace_core::auction::auction_regions;
use mace_core::distance_field::DistanceField;
use mace_core::grid::{Belief, Cell};
use mace_core::plans::Plan;
use mace_core::regions::merge_frontier_regions;

/// Runs the reaction phase for every subteam of this step, in subteam order.
pub(crate) fn react(hooks: &mut dyn StrategyHooks, v: &mut TrialView<'_, '_>) {
    let t = v.t;
    for group in v.links.groups() {
        for &a in &group {
            for &b in &group {
                if a != b {
                    let len = v.robots[a].journal.len();
                    let w = &mut v.robots[a].windows[b];
                    w.last_contact = t;
                    w.contact_journal = len;
                }
            }
        }
        let changed =
            group.iter().any(|&k| v.robots[k].map_change() > v.p.cfg.exploration.map_change_cells);
        let asked = hooks.wants_regions(v, &group);
        if changed || asked {
            update_regions(v, &group);
        }
        hooks.on_contact(
            v,
            &group,
            Contact { map_changed: changed, regions_updated: changed || asked },
        );
    }
}

/// `UpdateRegions` for subteam `group` (ascending ids): regions from the fused frontiers,
/// the greedy auction, plans stamped now, every member's `m_prev` reset and targets dropped
/// (a member waiting at a communication point keeps waiting; its wait ends in the strategy's
/// reaction if its teammate is here).
fn update_regions(v: &mut TrialView<'_, '_>, group: &[usize]) {
    let t = v.t;
    let leader = group[0];
    v.comm.region_updates += 1;
    v.events.push(Event::RegionsUpdated { members: group.to_vec() });
    let ws = &mut *v.ws;
    {
        let r = &mut v.robots[leader];
        explore::collect_frontiers(r, v.p, ws, t);
        explore::compute_gains(r, ws);
    }
    merge_frontier_regions(
        &ws.frontiers,
        &ws.gains,
        v.p.region_radius_cells,
        &mut ws.regions,
        &mut ws.region_of,
    );
    // Members whose belief equals the leader's: every member, after a multi-hop exchange.
    let same: Vec<bool> = group
        .iter()
        .map(|&k| k == leader || v.robots[k].belief.cells() == v.robots[leader].belief.cells())
        .collect();
    // Such a member replans right after this on the same belief: hand it the gains just
    // computed, so it does not ray-cast them again (they are exact for its belief too).
    for (slot, &k) in group.iter().enumerate().skip(1) {
        if same[slot] {
            let r = &mut v.robots[k];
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
        let belief = &v.robots[leader].belief;
        for (slot, &k) in group.iter().enumerate() {
            ws.unkeyed_robot_field(|i| belief.at(i) == Belief::Free, v.robots[k].pos);
            dist.extend(ws.regions.iter().map(|q| ws.robot_field.cells_at(q.point)));
            if same[slot] {
                if ws.prepared_fields.len() <= k {
                    let geom = *belief.geometry();
                    ws.prepared_fields.resize_with(k + 1, || (None, DistanceField::new(&geom)));
                }
                let prepared = &mut ws.prepared_fields[k];
                std::mem::swap(&mut ws.robot_field, &mut prepared.1);
                prepared.0 = Some(FieldKey::of(&v.robots[k]));
            }
        }
    }
    let rows: Vec<&[f64]> = dist.chunks(n_regions.max(1)).take(group.len()).collect();
    // Claims of robots outside the subteam, from the leader's (merged) plans.
    let plans = &v.robots[leader].plans;
    let claims: Vec<Cell> = (0..plans.len())
        .filter(|j| !group.contains(j))
        .filter_map(|j| plans.get(j).and_then(|p| p.region))
        .collect();
    let won = if n_regions == 0 {
        vec![None; group.len()]
    } else {
        auction_regions(&ws.regions, &rows, &claims, &v.p.cfg.exploration.region_weights)
    };
    let region_points: Vec<Cell> = ws.regions.iter().map(|r| r.point).collect();
    for (slot, &k) in group.iter().enumerate() {
        let q = won[slot].map(|w| region_points[w]);
        for &m in group {
            v.robots[m].plans.set(k, Plan { stamp: t, region: q, frontier: None });
        }
    }
    for &k in group {
        let r = &mut v.robots[k];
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
