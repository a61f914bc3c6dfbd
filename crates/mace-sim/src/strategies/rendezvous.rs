//! The Rendezvous baseline (paper Sec. V-B, SPEC §7): the whole team meets at a point fixed
//! at every meeting — the centre of mass of all frontier representatives known then, snapped
//! to the nearest reachable known-free cell — at a time `Δc + buffer` later, where `buffer`
//! is twice the longest path from the point to a region assigned at the meeting or to a robot
//! (the round trip to where the robots will be exploring). Each robot explores with default exploration
//! and leaves for the point just in time: when `t + d(pos, point) / speed` reaches the
//! meeting time, with `d` re-evaluated as it moves. Robots wait at the point until the whole
//! team is in communication (the meeting) or `meeting_timeout_steps` after the meeting time;
//! on a timeout every robot moves the meeting to the same point, `Δc + buffer` later.
//!
//! The team starts together, so the first meeting is held at step 0.

use crate::config::SimConfig;
use crate::explore;
use crate::observer::Event;
use crate::robot::{Meeting, Robot, Target, TargetKind, Wait};
use crate::strategy::{StrategyHooks, StrategyInfo};
use crate::view::{Contact, Route, TrialView};
use mace_core::grid::Belief;

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "rendezvous",
    label: "Rendezvous",
    description: "whole-team meetings at the frontier centre of mass, every Δc steps of \
                  exploration",
    build: |_| Box::new(Rendezvous),
};

/// Rendezvous' hooks. The schedule is the robots' own (`Robot::meeting`, `Robot::wait`).
struct Rendezvous;

impl StrategyHooks for Rendezvous {
    fn wants_regions(&mut self, v: &TrialView<'_, '_>, group: &[usize]) -> bool {
        meeting_due(v, group)
    }

    fn on_contact(&mut self, v: &mut TrialView<'_, '_>, group: &[usize], contact: Contact) {
        // The region update just made leaves every schedule as it was, so the meeting is
        // still due exactly when `wants_regions` said so.
        if contact.regions_updated && meeting_due(v, group) {
            hold_meeting(v, group);
        }
    }

    fn after_contacts(&mut self, v: &mut TrialView<'_, '_>) {
        check_timeouts(v);
    }

    fn before_plan(&mut self, v: &mut TrialView<'_, '_>, i: usize) {
        before_plan(v, i);
    }

    fn plan(&mut self, v: &mut TrialView<'_, '_>, i: usize) -> Option<Route> {
        plan(v, i)
    }

    fn on_arrival(&mut self, v: &mut TrialView<'_, '_>, i: usize, target: Target) {
        if target.kind == TargetKind::Meeting {
            start_waiting(&mut v.robots[i], v.p.cfg);
        }
    }
}

/// Whether subteam `group` holds a meeting now: it is the whole team, and the team has no
/// schedule yet or someone is on the way to (or waiting at) the meeting.
fn meeting_due(v: &TrialView<'_, '_>, group: &[usize]) -> bool {
    if group.len() != v.robots.len() {
        return false;
    }
    v.robots.iter().any(|r| match r.meeting {
        None => true,
        Some(m) => m.returning || r.wait.is_some() || v.t >= m.at,
    })
}

/// Holds the meeting of the whole team (after `react::update_regions` assigned regions and
/// left the frontiers in the workspace) and schedules the next one.
fn hold_meeting(v: &mut TrialView<'_, '_>, group: &[usize]) {
    let t = v.t;
    let cfg = v.p.cfg;
    let leader = group[0];
    let ws = &mut v.ws;
    let belief = &v.robots[leader].belief;
    let free = |i: usize| belief.at(i) == Belief::Free;
    let geom = *belief.geometry();
    // Centre of mass of the frontier representatives, snapped to the nearest known-free
    // cell reachable from the team (ties: lowest index).
    let lpos = v.robots[leader].pos;
    ws.unkeyed_robot_field(free, lpos);
    let point = if ws.frontiers.is_empty() {
        lpos
    } else {
        let n = ws.frontiers.len() as f64;
        let cx = ws.frontiers.iter().map(|f| f64::from(f.rep.x)).sum::<f64>() / n;
        let cy = ws.frontiers.iter().map(|f| f64::from(f.rep.y)).sum::<f64>() / n;
        ws.robot_field
            .reached()
            .map(|i| {
                let c = geom.cell(i);
                ((f64::from(c.x) - cx).powi(2) + (f64::from(c.y) - cy).powi(2), i)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .map_or(lpos, |(_, i)| geom.cell(i))
    };
    // Buffer: the travel the schedule must leave room for, so the team still gets about
    // `Δc` steps of exploration — the round trip from the point to the farthest assigned
    // region (out to explore there and back) or robot.
    ws.aux_field.compute(free, &[point], None);
    let plans = &v.robots[leader].plans;
    let buffer_cells = group
        .iter()
        .flat_map(|&k| [plans.get(k).and_then(|p| p.region), Some(v.robots[k].pos)])
        .flatten()
        .map(|q| ws.aux_field.cells_at(q))
        .filter(|d| d.is_finite())
        .fold(0.0f64, f64::max);
    let buffer_steps = v.p.steps_for(2.0 * buffer_cells).ceil() as u64;
    let at = t + cfg.windows.interval_steps + buffer_steps;
    for &k in group {
        let r = &mut v.robots[k];
        let d = ws.aux_field.cells_at(r.pos);
        r.meeting = Some(Meeting {
            point,
            at,
            buffer_steps,
            returning: false,
            dist_cells: d,
            dist_step: t,
        });
        r.wait = None;
        if r.target.is_some_and(|x| x.kind == TargetKind::Meeting) {
            r.clear_target();
        }
    }
    v.comm.meetings += 1;
    v.events.push(Event::Meeting { point, at });
}

/// Phase 4 for Rendezvous: a meeting whose timeout passed is moved `Δc + buffer` later, by
/// every robot at the same step.
fn check_timeouts(v: &mut TrialView<'_, '_>) {
    let t = v.t;
    let cfg = v.p.cfg;
    for r in v.robots.iter_mut() {
        let Some(m) = r.meeting.as_mut() else { continue };
        if t > m.at + cfg.windows.meeting_timeout_steps {
            m.at += cfg.windows.interval_steps + m.buffer_steps;
            m.returning = false;
            if r.wait.is_some() {
                r.wait = None;
            }
            if r.target.is_some_and(|x| x.kind == TargetKind::Meeting) {
                r.clear_target();
            }
        }
    }
}

/// Before planning: an exploring robot checks whether it must leave for the meeting now.
/// The cheap check uses its last measured distance plus the distance it may have driven
/// since (an upper bound); only when that says "leave" is the distance measured again.
fn before_plan(v: &mut TrialView<'_, '_>, i: usize) {
    let t = v.t;
    let speed = v.p.speed_cells;
    let r = &mut v.robots[i];
    let Some(m) = r.meeting else { return };
    if m.returning || r.wait.is_some() {
        return;
    }
    let bound = m.dist_cells + (t - m.dist_step) as f64 * speed;
    if (t as f64) + bound / speed + 1.0 < m.at as f64 {
        return;
    }
    explore::compute_robot_field(r, v.ws);
    let d = v.ws.robot_field.cells_at(m.point);
    let m = r.meeting.as_mut().expect("checked above");
    m.dist_cells = d;
    m.dist_step = t;
    if (t as f64) + d / speed + 1.0 >= m.at as f64 || !d.is_finite() {
        m.returning = true;
        if r.target.is_some_and(|x| x.kind != TargetKind::Meeting) {
            r.clear_target();
        }
    }
}

/// Phase 5 for Rendezvous: the meeting point when it is time, otherwise default
/// exploration (remembering the distance to the point for the departure check).
fn plan(v: &mut TrialView<'_, '_>, i: usize) -> Option<Route> {
    let t = v.t;
    let Some(m) = v.robots[i].meeting else { return v.explore(i) };
    if m.returning {
        return v.route_to(i, m.point, TargetKind::Meeting);
    }
    let route = v.explore(i);
    if route.is_none() {
        // Default exploration stopped before computing a field: measure the distance anyway.
        explore::compute_robot_field(&v.robots[i], v.ws);
    }
    let d = v.ws.robot_field.cells_at(m.point);
    if let Some(m) = v.robots[i].meeting.as_mut() {
        m.dist_cells = d;
        m.dist_step = t;
    }
    route
}

/// A robot reached the meeting point: it waits for the team until the timeout.
fn start_waiting(r: &mut Robot, cfg: &SimConfig) {
    if let Some(m) = r.meeting {
        r.wait = Some(Wait { teammate: None, until: m.at + cfg.windows.meeting_timeout_steps });
    }
}
