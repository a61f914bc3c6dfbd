//! [`TrialView`]: the part of a running trial a strategy's hooks may see and change — the
//! step, the config, the robots (their beliefs, targets, schedules), this step's links, the
//! planning helpers and the event list. It deliberately leaves out the true map, the
//! coverage counters, the progress records and the clocks: a strategy decides from what its
//! robots know, and the measurements stay the trial's.
//!
//! Hooks defined in this crate also reach the planning scratch space (`ws`) and the derived
//! parameters (`p`) directly; hooks defined elsewhere use the public methods.

use crate::config::SimConfig;
use crate::event::Event;
use crate::exchange::Links;
use crate::explore;
use crate::metrics::CommStats;
use crate::params::Params;
use crate::robot::{Robot, Target, TargetKind, Wait};
use crate::workspace::Workspace;
use mace_core::grid::{Belief, Cell, GridGeometry};
use mace_core::plans::Plan;

/// A target with its path, ready to be followed: made only by [`TrialView`]'s planning
/// methods (and this crate's strategies), so a target always comes with the path the view
/// just computed for it. Return it from `StrategyHooks::plan` before asking the
/// view for another one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[must_use]
pub struct Route {
    target: Target,
}

impl Route {
    /// A route to `target` whose path (from the robot's cell) is in `ws.path`.
    pub(crate) fn new(target: Target) -> Self {
        Self { target }
    }

    /// Where it goes, and why.
    pub fn target(&self) -> Target {
        self.target
    }
}

/// What a subteam's exchange changed, for `StrategyHooks::on_contact`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Contact {
    /// Some member's map changed by more than `Δm` since its last region update.
    pub map_changed: bool,
    /// The subteam re-auctioned its regions (on a changed map, or because the strategy
    /// asked for it).
    pub regions_updated: bool,
}

/// What a robot did in the move and sense phases of this step (for
/// `StrategyHooks::end_of_step`; earlier hooks see the previous step's).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Activity {
    /// It stood waiting (and did not move).
    pub wait: Option<Wait>,
    /// Otherwise, the target it drove towards (`None`: it had none and stood still).
    pub target: Option<Target>,
    /// Cells new to its belief that its sensing found after the move.
    pub new_cells: u32,
}

/// What a strategy's hooks see of a trial (see the module documentation).
#[derive(Debug)]
pub struct TrialView<'v, 'a> {
    pub(crate) t: u64,
    pub(crate) p: &'v Params<'a>,
    pub(crate) robots: &'v mut [Robot],
    pub(crate) links: &'v Links,
    pub(crate) ws: &'v mut Workspace,
    pub(crate) events: &'v mut Vec<Event>,
    pub(crate) comm: &'v mut CommStats,
    pub(crate) activity: &'v [Activity],
}

impl TrialView<'_, '_> {
    /// The current step (0 during the first step).
    pub fn step(&self) -> u64 {
        self.t
    }

    /// The trial's config.
    pub fn config(&self) -> &SimConfig {
        self.p.cfg
    }

    /// Distance a robot drives per step, cells.
    pub fn speed_cells(&self) -> f64 {
        self.p.speed_cells
    }

    /// The grid's geometry (size, resolution, origin).
    pub fn geometry(&self) -> GridGeometry {
        *self.robots[0].belief.geometry()
    }

    /// The robots, by id.
    pub fn robots(&self) -> &[Robot] {
        self.robots
    }

    /// Robot `i`, to change its target, wait or schedule.
    pub fn robot_mut(&mut self, i: usize) -> &mut Robot {
        &mut self.robots[i]
    }

    /// This step's links (on true positions, as the radios see them).
    pub fn links(&self) -> &Links {
        self.links
    }

    /// What robot `i` did in this step's move and sense phases.
    pub fn activity(&self, i: usize) -> Activity {
        self.activity[i]
    }

    /// Adds an event to this step's list (observers and logs see it).
    pub fn emit(&mut self, event: Event) {
        self.events.push(event);
    }

    /// Default exploration for robot `i` (the frontier with the highest `U_front`), or `None`
    /// when it has no reachable frontier (it is then done until it learns more).
    pub fn explore(&mut self, i: usize) -> Option<Route> {
        let t = self.t;
        let r = &mut self.robots[i];
        if r.done {
            return None;
        }
        let target = if explore::prepare(r, self.p, self.ws, t) {
            explore::pick_frontier(r, self.ws, t)
        } else {
            None
        };
        if target.is_none() {
            r.done = true;
            self.events.push(Event::RobotDone { robot: i });
        }
        target.map(Route::new)
    }

    /// A route for robot `i` to `cell` over the cells it believes free, labelled `kind`;
    /// `None` when it knows no way there.
    pub fn route_to(&mut self, i: usize, cell: Cell, kind: TargetKind) -> Option<Route> {
        let r = &self.robots[i];
        if r.pos == cell {
            self.ws.path.clear();
            self.ws.path.push(cell);
            return Some(Route::new(Target { cell, kind }));
        }
        explore::compute_robot_field(r, self.ws);
        let belief = &r.belief;
        self.ws.robot_field.path_to(|k| belief.at(k) == Belief::Free, cell, &mut self.ws.path);
        (!self.ws.path.is_empty()).then_some(Route::new(Target { cell, kind }))
    }

    /// Robot `i`'s path distance to `cell` over the cells it believes free, in cells
    /// (infinite when it knows no way there).
    pub fn distance_cells(&mut self, i: usize, cell: Cell) -> f64 {
        explore::compute_robot_field(&self.robots[i], self.ws);
        self.ws.robot_field.cells_at(cell)
    }

    /// Robot `i`'s reachable frontier cells (each group's representative) with their
    /// `U_front`, into `out`, highest first, as default exploration prepares them before it
    /// picks the first (including the individual region update when it is due, as default
    /// exploration would make it). Empty when the robot knows no reachable frontier.
    pub fn rank_frontiers(&mut self, i: usize, out: &mut Vec<(Cell, f64)>) {
        out.clear();
        if explore::prepare(&mut self.robots[i], self.p, self.ws, self.t) {
            explore::ranked_into(self.ws, out);
        }
    }

    /// A route for robot `i` to frontier cell `cell`, recorded as its plan (the frontier it
    /// claims, which teammates see at the next exchange) as default exploration records
    /// its own choice; `None` when it knows no way there.
    pub fn frontier_route(&mut self, i: usize, cell: Cell) -> Option<Route> {
        let route = self.route_to(i, cell, TargetKind::Frontier)?;
        let r = &mut self.robots[i];
        let region = r.plans.get(i).and_then(|pl| pl.region);
        r.plans.set(i, Plan { stamp: self.t, region, frontier: Some(cell) });
        Some(route)
    }
}
