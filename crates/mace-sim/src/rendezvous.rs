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
use crate::trial::Trial;
use mace_core::grid::{Belief, Cell};

/// Whether subteam `group` holds a meeting now: it is the whole team, and the team has no
/// schedule yet or someone is on the way to (or waiting at) the meeting.
pub(crate) fn meeting_due(trial: &Trial<'_>, group: &[usize]) -> bool {
    if group.len() != trial.robots.len() {
        return false;
    }
    trial.robots.iter().any(|r| match r.meeting {
        None => true,
        Some(m) => m.returning || r.wait.is_some() || trial.t >= m.at,
    })
}

/// Holds the meeting of the whole team (after `react::update_regions` assigned regions and
/// left the frontiers in the workspace) and schedules the next one.
pub(crate) fn hold_meeting(trial: &mut Trial<'_>, group: &[usize]) {
    let t = trial.t;
    let cfg = trial.p.cfg;
    let leader = group[0];
    let ws = &mut trial.ws;
    let belief = &trial.robots[leader].belief;
    let free = |i: usize| belief.at(i) == Belief::Free;
    let geom = *belief.geometry();
    // Centre of mass of the frontier representatives, snapped to the nearest known-free
    // cell reachable from the team (ties: lowest index).
    let lpos = trial.robots[leader].pos;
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
    let plans = &trial.robots[leader].plans;
    let buffer_cells = group
        .iter()
        .flat_map(|&k| [plans.get(k).and_then(|p| p.region), Some(trial.robots[k].pos)])
        .flatten()
        .map(|q| ws.aux_field.cells_at(q))
        .filter(|d| d.is_finite())
        .fold(0.0f64, f64::max);
    let buffer_steps = trial.p.steps_for(2.0 * buffer_cells).ceil() as u64;
    let at = t + cfg.windows.interval_steps + buffer_steps;
    for &k in group {
        let r = &mut trial.robots[k];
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
    trial.comm.meetings += 1;
    trial.events.push(Event::Meeting { point, at });
}

/// Phase 4 for Rendezvous: a meeting whose timeout passed is moved `Δc + buffer` later, by
/// every robot at the same step.
pub(crate) fn check_timeouts(trial: &mut Trial<'_>) {
    let t = trial.t;
    let cfg = trial.p.cfg;
    for r in &mut trial.robots {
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
pub(crate) fn before_plan(trial: &mut Trial<'_>, i: usize) {
    let t = trial.t;
    let speed = trial.p.speed_cells;
    let r = &mut trial.robots[i];
    let Some(m) = r.meeting else { return };
    if m.returning || r.wait.is_some() {
        return;
    }
    let bound = m.dist_cells + (t - m.dist_step) as f64 * speed;
    if (t as f64) + bound / speed + 1.0 < m.at as f64 {
        return;
    }
    explore::compute_robot_field(r, &mut trial.ws);
    let d = trial.ws.robot_field.cells_at(m.point);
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
pub(crate) fn plan(trial: &mut Trial<'_>, i: usize) -> Option<Target> {
    let t = trial.t;
    let Some(m) = trial.robots[i].meeting else { return trial.plan_default(i) };
    if m.returning {
        let r = &trial.robots[i];
        if r.pos == m.point {
            trial.ws.path.clear();
            trial.ws.path.push(r.pos);
            return Some(Target { cell: r.pos, kind: TargetKind::Meeting });
        }
        explore::compute_robot_field(r, &mut trial.ws);
        let belief = &r.belief;
        trial.ws.robot_field.path_to(|k| belief.at(k) == Belief::Free, m.point, &mut trial.ws.path);
        return (!trial.ws.path.is_empty())
            .then_some(Target { cell: m.point, kind: TargetKind::Meeting });
    }
    let target = trial.plan_default(i);
    if target.is_none() {
        // Default exploration stopped before computing a field: measure the distance anyway.
        explore::compute_robot_field(&trial.robots[i], &mut trial.ws);
    }
    let d = trial.ws.robot_field.cells_at(m.point);
    if let Some(m) = trial.robots[i].meeting.as_mut() {
        m.dist_cells = d;
        m.dist_step = t;
    }
    target
}

/// A robot reached the meeting point: it waits for the team until the timeout.
pub(crate) fn start_waiting(r: &mut Robot, _t: u64, cfg: &SimConfig) {
    if let Some(m) = r.meeting {
        r.wait = Some(Wait { teammate: None, until: m.at + cfg.windows.meeting_timeout_steps });
    }
}

/// The meeting point of robot `r`, if it has a schedule (for logs).
pub fn meeting_point(r: &Robot) -> Option<Cell> {
    r.meeting.map(|m| m.point)
}
