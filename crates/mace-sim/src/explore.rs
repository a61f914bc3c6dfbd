//! Default exploration (paper Sec. IV-A, SPEC §4), shared by all three strategies: frontier
//! extraction, information gains, the individual region update, frontier utilities and the
//! choice of the next frontier target.
//!
//! [`prepare`] computes everything a planning decision needs into the [`Workspace`]
//! (frontiers, gains, the robot's distance field, region alignment, `U_front` with and
//! without its distance term); [`pick_frontier`] turns that into a target. MACE's
//! orienteering planner reuses the prepared terms for its prizes, so nothing is computed
//! twice.

use crate::params::Params;
use crate::robot::{Robot, Target, TargetKind};
use crate::workspace::{FieldKey, Workspace};
use mace_core::auction::auction_regions;
use mace_core::distance_field::DistanceField;
use mace_core::frontier::{Frontier, FrontierParams, extract_frontiers};
use mace_core::grid::{Belief, Cell};
use mace_core::plans::Plan;
use mace_core::regions::merge_frontier_regions;
use mace_core::utility::{argmax, frontier_utilities, spread};

/// Fills `ws.frontiers` with the robot's current frontiers of at least `min_cells` cells,
/// minus recently dropped targets.
pub(crate) fn collect_frontiers_min(
    robot: &Robot,
    p: &Params<'_>,
    ws: &mut Workspace,
    t: u64,
    min_cells: usize,
) {
    let params = FrontierParams { min_cells, ..p.frontier };
    extract_frontiers(
        &robot.belief,
        &robot.frontiers,
        &params,
        &mut ws.frontier_scratch,
        &mut ws.frontiers,
    );
    ws.frontiers.retain(|f| !robot.is_blacklisted(f.rep, t));
}

/// [`collect_frontiers_min`] with the configured minimum size, falling back to small groups
/// when no group reaches it.
pub(crate) fn collect_frontiers(robot: &Robot, p: &Params<'_>, ws: &mut Workspace, t: u64) {
    collect_frontiers_min(robot, p, ws, t, p.frontier.min_cells);
    if ws.frontiers.is_empty() && p.frontier.min_cells > 1 {
        collect_frontiers_min(robot, p, ws, t, 1);
    }
}

/// Information gain of each frontier in `ws.frontiers`, into `ws.gains`.
pub(crate) fn compute_gains(robot: &mut Robot, ws: &mut Workspace) {
    let stamp = robot.journal.len() as u32;
    ws.gains.clear();
    for f in &ws.frontiers {
        let g = robot.gains.gain(&robot.belief, f.rep, stamp, &mut ws.fov);
        ws.gains.push(g);
    }
}

/// [`compute_gains`] for the frontiers the robot's field reaches within `cut` (those whose
/// utility is finite); the others get NaN, which no utility reads, until
/// [`fill_unreached_gains`] computes them for a region update. With a planning radius most
/// frontiers of a fine map lie beyond it, and their ray casts were most of a decision.
fn compute_reached_gains(robot: &mut Robot, ws: &mut Workspace, cut: Option<f64>) {
    let stamp = robot.journal.len() as u32;
    ws.gains.clear();
    for f in &ws.frontiers {
        let g = if within(&ws.robot_field, cut, f.rep).is_finite() {
            robot.gains.gain(&robot.belief, f.rep, stamp, &mut ws.fov)
        } else {
            f64::NAN
        };
        ws.gains.push(g);
    }
}

/// The gains [`compute_reached_gains`] left out: every frontier's gain, for the region
/// merge, which scores regions by all of them.
fn fill_unreached_gains(robot: &mut Robot, ws: &mut Workspace) {
    let stamp = robot.journal.len() as u32;
    for (f, g) in ws.frontiers.iter().zip(ws.gains.iter_mut()) {
        if g.is_nan() {
            *g = robot.gains.gain(&robot.belief, f.rep, stamp, &mut ws.fov);
        }
    }
}

/// The robot's distance field over its believed-free cells, from its position, into
/// `ws.robot_field`. Planning paths ask for it several times in one step, and the region
/// auction computes it ahead for every subteam member: a field computed for the same robot,
/// cell and belief is reused instead of searched again (it would be identical).
pub(crate) fn compute_robot_field(robot: &Robot, ws: &mut Workspace) {
    compute_robot_field_within(robot, ws, None);
}

/// [`compute_robot_field`], exact only within `limit_cells` of the robot when a limit is
/// given (`exploration.plan_radius_m`): a field already computed for this robot state, full
/// or limited, is reused; a limited one is never handed to [`compute_robot_field`], which
/// computes the full field again.
pub(crate) fn compute_robot_field_within(
    robot: &Robot,
    ws: &mut Workspace,
    limit_cells: Option<f64>,
) {
    let key = FieldKey::of(robot);
    if ws.robot_field_key == Some(key) && (limit_cells.is_some() || !ws.robot_field_limited) {
        return;
    }
    if let Some((prepared, field)) = ws.prepared_fields.get_mut(robot.id)
        && *prepared == Some(key)
    {
        std::mem::swap(&mut ws.robot_field, field);
        *prepared = None;
        ws.robot_field_limited = false;
    } else {
        let belief = &robot.belief;
        ws.robot_field.compute(|i| belief.at(i) == Belief::Free, &[robot.pos], limit_cells);
        ws.robot_field_limited = limit_cells.is_some();
    }
    ws.robot_field_key = Some(key);
}

/// The field's distance to `c`, or infinite beyond the planning radius `cut` (cells).
fn within(field: &DistanceField, cut: Option<f64>, c: Cell) -> f64 {
    let d = field.cells_at(c);
    if cut.is_some_and(|l| d > l) { f64::INFINITY } else { d }
}

/// Groups smaller than `frontier.min_cells` are noise while a larger one is reachable, except
/// within `region_done_radius_m` (path distance) of the robot: a small group close by — the
/// end of a narrow passage seen at an angle, a corner's shadow — is cleared now for little,
/// where leaving it for a larger one farther off makes some robot come back for it at the
/// end. With no larger or near group reachable, every small group counts (every explorable
/// cell must be seen eventually).
fn drop_far_small_groups(p: &Params<'_>, ws: &mut Workspace, cut: Option<f64>) {
    let min = p.frontier.min_cells as u32;
    let near = p.region_done_cells;
    let field = &ws.robot_field;
    let counts = |f: &Frontier| f.size >= min || within(field, cut, f.rep) <= near;
    if ws.frontiers.iter().any(|f| counts(f) && within(field, cut, f.rep).is_finite()) {
        ws.frontiers.retain(counts);
    }
}

/// Everything a target decision needs, into `ws`: frontiers, gains, the robot's field, the
/// individual region update when due, and `U_front` (`ws.u`) and its distance-free part
/// (`ws.u_no_d`). Returns `false` when the robot has no frontier at all.
pub(crate) fn prepare(robot: &mut Robot, p: &Params<'_>, ws: &mut Workspace, t: u64) -> bool {
    prepare_terms(robot, p, ws, t, true)
}

/// [`prepare`] without changing the robot's plan: no individual region update (the
/// alignment term uses the region it holds) and no record of the frontiers seen. For a
/// ranking outside the planning phase, which must not change what the robot does. (The
/// caches it fills, gains and distance fields, return what a fresh computation would.)
pub(crate) fn rank(robot: &mut Robot, p: &Params<'_>, ws: &mut Workspace, t: u64) -> bool {
    prepare_terms(robot, p, ws, t, false)
}

/// [`prepare`], with the region update and the record of the frontiers seen only when
/// `plan` is set.
fn prepare_terms(
    robot: &mut Robot,
    p: &Params<'_>,
    ws: &mut Workspace,
    t: u64,
    plan: bool,
) -> bool {
    // Every group, small ones included: which small ones count depends on how far they are.
    collect_frontiers_min(robot, p, ws, t, 1);
    if ws.frontiers.is_empty() {
        return false;
    }
    // With a planning radius, the field is searched only that far, and what lies beyond
    // counts as unreachable, unless nothing is reachable within it: then the full field.
    let mut cut = p.plan_radius_cells;
    compute_robot_field_within(robot, ws, cut);
    let any_reachable = |ws: &Workspace, cut| {
        ws.frontiers.iter().any(|f| within(&ws.robot_field, cut, f.rep).is_finite())
    };
    if cut.is_some() && !any_reachable(ws, cut) {
        compute_robot_field(robot, ws);
        cut = None;
    }
    drop_far_small_groups(p, ws, cut);
    compute_reached_gains(robot, ws, cut);
    if plan {
        robot.last_frontiers.clone_from(&ws.frontiers);
    }

    // Individual region update (Algorithm 1, lines 25-27; S = {i}) when the robot has no
    // region or its region has no frontier within d_f of it.
    let own = robot.plans.get(robot.id).copied();
    let region = own.and_then(|pl| pl.region);
    let region_done = plan
        && region.is_none_or(|q| {
            let r2 = p.region_done_cells * p.region_done_cells;
            !ws.frontiers.iter().any(|f| (f.rep.dist2_cells(q) as f64) <= r2)
        });
    let region = if region_done {
        fill_unreached_gains(robot, ws);
        merge_frontier_regions(
            &ws.frontiers,
            &ws.gains,
            p.region_radius_cells,
            &mut ws.regions,
            &mut ws.region_of,
        );
        ws.d.clear();
        ws.d.extend(ws.regions.iter().map(|r| within(&ws.robot_field, cut, r.point)));
        robot.plans.claimed_regions(robot.id, &mut ws.claimed);
        let won =
            auction_regions(&ws.regions, &[&ws.d], &ws.claimed, &p.cfg.exploration.region_weights);
        let q = won[0].map(|k| ws.regions[k].point);
        robot
            .plans
            .set(robot.id, Plan { stamp: t, region: q, frontier: own.and_then(|pl| pl.frontier) });
        robot.last_regions.clear();
        robot.last_regions.extend(ws.regions.iter().map(|r| r.point));
        q
    } else {
        region
    };

    // Region alignment needs the distance from the region point to every frontier.
    let d_robot_to_region = region.map(|q| within(&ws.robot_field, cut, q));
    ws.d.clear();
    ws.r.clear();
    ws.s.clear();
    robot.plans.claimed_frontiers(robot.id, &mut ws.claimed);
    for f in &ws.frontiers {
        ws.d.push(within(&ws.robot_field, cut, f.rep));
        ws.s.push(spread(f.rep, &ws.claimed));
    }
    match (region, d_robot_to_region) {
        (Some(q), Some(dq)) if dq.is_finite() => {
            let field = robot.region_field(q);
            ws.r.extend(ws.frontiers.iter().map(|f| field.cells_at(f.rep) - dq));
        }
        _ => ws.r.resize(ws.frontiers.len(), 0.0),
    }
    frontier_utilities(
        &ws.d,
        &ws.gains,
        &ws.r,
        &ws.s,
        &p.cfg.exploration.frontier_weights,
        &mut ws.u_no_d,
        &mut ws.u,
    );
    true
}

/// The frontiers of `ws` (after [`prepare`] or [`rank`]) that are reachable, as each
/// group's representative with its `U_front`, into `out`, highest first; equal utilities
/// keep the frontier order (the sort is stable), as [`argmax`] takes the first, so `out[0]`
/// is what [`pick_frontier`] would pick.
pub(crate) fn ranked_into(ws: &Workspace, out: &mut Vec<(Cell, f64)>) {
    out.clear();
    out.extend(
        ws.frontiers.iter().zip(&ws.u).filter(|(_, u)| u.is_finite()).map(|(f, &u)| (f.rep, u)),
    );
    out.sort_by(|a, b| b.1.total_cmp(&a.1));
}

/// The reachable frontier with the highest `U_front` (after [`prepare`]), with its path in
/// `ws.path`, recorded as the robot's plan. `None` when no frontier is reachable.
pub(crate) fn pick_frontier(robot: &mut Robot, ws: &mut Workspace, t: u64) -> Option<Target> {
    let k = argmax(&ws.u)?;
    let cell = ws.frontiers[k].rep;
    let belief = &robot.belief;
    ws.robot_field.path_to(|i| belief.at(i) == Belief::Free, cell, &mut ws.path);
    if ws.path.is_empty() {
        return None;
    }
    let region = robot.plans.get(robot.id).and_then(|pl| pl.region);
    robot.plans.set(robot.id, Plan { stamp: t, region, frontier: Some(cell) });
    Some(Target { cell, kind: TargetKind::Frontier })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SimConfig;
    use mace_core::grid::GridGeometry;

    fn group(x: i32, size: u32) -> Frontier {
        Frontier { rep: Cell::new(x, 0), size, centroid: [f64::from(x), 0.0] }
    }

    /// On an open corridor 60 cells long, from its west end: a small group counts within
    /// `region_done_radius_m` of the robot (path distance), and beyond it only while no
    /// larger or nearer group is reachable.
    #[test]
    fn small_groups_count_near_the_robot_or_when_nothing_else_is_left() {
        let geom = GridGeometry::new(60, 1, 1.0, [0.0, 0.0]).unwrap();
        let mut cfg = SimConfig::default();
        cfg.frontier.min_cells = 4;
        cfg.exploration.region_done_radius_m = 10.0;
        let p = Params::new(&cfg, &geom);
        let mut ws = Workspace::new(&geom, 1);
        ws.robot_field.compute(|_| true, &[Cell::new(0, 0)], None);
        let reps = |ws: &Workspace| ws.frontiers.iter().map(|f| f.rep.x).collect::<Vec<_>>();

        ws.frontiers = vec![group(5, 2), group(30, 2), group(50, 6)];
        drop_far_small_groups(&p, &mut ws, None);
        assert_eq!(reps(&ws), [5, 50], "the far small group waits, the near one counts");

        ws.frontiers = vec![group(30, 2), group(50, 1)];
        drop_far_small_groups(&p, &mut ws, None);
        assert_eq!(reps(&ws), [30, 50], "nothing larger or nearer: every small group counts");

        // Beyond a planning radius, the large group is out of reach: the near one remains.
        ws.frontiers = vec![group(8, 3), group(50, 6)];
        drop_far_small_groups(&p, &mut ws, Some(20.0));
        assert_eq!(reps(&ws), [8, 50]);
        ws.frontiers = vec![group(15, 3), group(50, 6)];
        drop_far_small_groups(&p, &mut ws, Some(20.0));
        assert_eq!(reps(&ws), [15, 50], "no group that counts is in reach: every group stays");
    }
}
