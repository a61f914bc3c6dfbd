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
use crate::event::Event;
use crate::robot::{Meeting, Robot, Target, TargetKind, Wait};
use crate::strategy::{StrategyHooks, StrategyInfo};
use crate::view::{Contact, Route, TrialView};
use crate::windows::{PendingWindow, WindowKind, WindowOutcome, WindowRecord};
use mace_core::distance_field::DistanceField;
use mace_core::grid::{Belief, Cell, GridGeometry};

/// The registry entry.
pub(crate) const INFO: StrategyInfo = StrategyInfo {
    name: "rendezvous",
    label: "Rendezvous",
    description: "whole-team meetings at the frontier centre of mass, every Δc steps of \
                  exploration",
    records_windows: true,
    build: |config, geom| Box::new(Rendezvous { log: MeetingLog::new(config, geom) }),
};

/// Rendezvous' hooks. The schedule is the robots' own (`Robot::meeting`, `Robot::wait`);
/// the hooks keep only the meeting records, which no decision reads.
struct Rendezvous {
    log: MeetingLog,
}

impl StrategyHooks for Rendezvous {
    fn wants_regions(&mut self, v: &TrialView<'_, '_>, group: &[usize]) -> bool {
        meeting_due(v, group)
    }

    fn on_contact(&mut self, v: &mut TrialView<'_, '_>, group: &[usize], contact: Contact) {
        // The region update just made leaves every schedule as it was, so the meeting is
        // still due exactly when `wants_regions` said so.
        if contact.regions_updated && meeting_due(v, group) {
            hold_meeting(v, &mut self.log, group);
        }
    }

    fn after_contacts(&mut self, v: &mut TrialView<'_, '_>) {
        check_timeouts(v, &mut self.log);
        self.log.measure_opening(v);
    }

    fn before_plan(&mut self, v: &mut TrialView<'_, '_>, i: usize) {
        before_plan(v, i);
        if v.robots[i].meeting.is_some_and(|m| m.returning)
            && let Some(p) = self.log.pending.as_mut()
        {
            p.pursue(i);
        }
    }

    fn plan(&mut self, v: &mut TrialView<'_, '_>, i: usize) -> Option<Route> {
        plan(v, i)
    }

    fn on_arrival(&mut self, v: &mut TrialView<'_, '_>, i: usize, target: Target) {
        if target.kind == TargetKind::Meeting {
            start_waiting(&mut v.robots[i], v.p.cfg);
            if let Some(p) = self.log.pending.as_mut() {
                p.arrive(i, v.t);
            }
        }
    }

    fn end_of_step(&mut self, v: &mut TrialView<'_, '_>) {
        let Some(p) = self.log.pending.as_mut() else { return };
        for (i, a) in v.activity.iter().enumerate() {
            match (a.wait, a.target.map(|x| x.kind)) {
                (Some(Wait { teammate: None, .. }), _) => p.robot(i).waited_steps += 1,
                (None, Some(TargetKind::Meeting)) => {
                    let r = p.robot(i);
                    r.travel_steps += 1;
                    r.travel_new_cells += u64::from(a.new_cells);
                }
                _ => {}
            }
        }
    }

    fn window_records(&self, end_step: u64) -> Vec<WindowRecord> {
        let mut out = self.log.closed.clone();
        out.extend(self.log.pending.iter().map(|p| p.clone().close(WindowOutcome::OpenAtEnd, end_step)));
        out
    }
}

/// The record of the meeting now scheduled and of those held or timed out. Its
/// measurements use their own distance field, so they cannot change a decision.
struct MeetingLog {
    /// Team size.
    n: usize,
    /// `δ`: distances are measured `δ` steps before the meeting.
    lookahead_steps: u64,
    /// The grid (meeting points in metres).
    geom: GridGeometry,
    /// The meeting now scheduled (none before the team's first gathering).
    pending: Option<PendingWindow>,
    /// Meetings held or timed out, in order.
    closed: Vec<WindowRecord>,
    /// Scratch field for the distances at opening, allocated at the first opening.
    field: Option<DistanceField>,
}

impl MeetingLog {
    fn new(cfg: &SimConfig, geom: &GridGeometry) -> Self {
        Self {
            n: cfg.team_size,
            lookahead_steps: cfg.windows.lookahead_steps,
            geom: *geom,
            pending: None,
            closed: Vec::new(),
            field: None,
        }
    }

    /// The team's schedule changed at step `t` to `point` at `at`; the meeting it replaces
    /// closes as `outcome` (held or timed out).
    fn reschedule(&mut self, t: u64, point: Cell, at: u64, outcome: WindowOutcome) {
        let next = PendingWindow::new(WindowKind::Meeting, 0..self.n, t, at, false, &[point], &self.geom);
        if let Some(old) = self.pending.replace(next) {
            self.closed.push(if outcome.met() { old.close_met(t) } else { old.close(outcome, t) });
        }
    }

    /// Phase 4: each robot's path distance to the meeting point `δ` steps before the
    /// meeting, on its own belief.
    fn measure_opening(&mut self, v: &TrialView<'_, '_>) {
        let Some(p) = self.pending.as_mut() else { return };
        if v.t + self.lookahead_steps != p.t_c() {
            return;
        }
        let field = self.field.get_or_insert_with(|| DistanceField::new(&self.geom));
        for r in v.robots.iter() {
            let Some(m) = r.meeting else { continue };
            let belief = &r.belief;
            field.compute(|i| belief.at(i) == Belief::Free, &[r.pos], None);
            let d = field.cells_at(m.point);
            p.robot(r.id).dist_at_open_m = d.is_finite().then(|| d * self.geom.resolution_m());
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
/// left the frontiers in the workspace) and schedules the next one. The team's first
/// gathering (at step 0, where it starts) only makes the first schedule.
fn hold_meeting(v: &mut TrialView<'_, '_>, log: &mut MeetingLog, group: &[usize]) {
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
    if log.pending.is_some() {
        v.comm.meetings += 1;
    }
    log.reschedule(t, point, at, WindowOutcome::Met);
    v.events.push(Event::Meeting { point, at });
}

/// Phase 4 for Rendezvous: a meeting whose timeout passed is moved `Δc + buffer` later, by
/// every robot at the same step.
fn check_timeouts(v: &mut TrialView<'_, '_>, log: &mut MeetingLog) {
    let t = v.t;
    let cfg = v.p.cfg;
    // Every robot holds the same schedule, so all of them time out together.
    let timed_out = v.robots[0].meeting.is_some_and(|m| t > m.at + cfg.windows.meeting_timeout_steps);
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
    if timed_out && let Some(m) = v.robots[0].meeting {
        log.reschedule(t, m.point, m.at, WindowOutcome::TimedOut);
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
