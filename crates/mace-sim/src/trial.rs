//! A trial: one map, one strategy, one seed, stepped until shared coverage reaches the target
//! or `max_steps` pass. [`Trial::step`] is the step loop of Algorithm 1 for the whole team.

use crate::config::SimConfig;
use crate::event::Event;
use crate::exchange::{Links, exchange};
use crate::metrics::{CommStats, Coverage, StepRecord, largest_component};
use crate::observer::{StepObserver, StepState};
use crate::params::Params;
use crate::react;
use crate::result::TrialResult;
use crate::robot::{Robot, Target, TargetKind};
use crate::strategies::Strategy;
use crate::strategy::StrategyHooks;
use crate::view::{Activity, TrialView};
use crate::windows::WindowRecord;
use crate::workspace::Workspace;
use mace_core::belief_bits::{TruthBits, sense_bits};
use mace_core::grid::{Belief, Cell, TruthGrid};
use mace_core::paths::astar;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// Why a trial could not be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The map has no free cell to start from.
    #[error("the map has no free cell")]
    NoFreeCell,
    /// The config is invalid.
    #[error(transparent)]
    Config(#[from] crate::config::ConfigError),
}

/// The team's start cell for `seed`: uniform over the largest connected free component, from
/// a ChaCha8 stream seeded with `seed` (the same for every strategy, so strategies are
/// compared pairwise).
pub fn start_cell(truth: &TruthGrid, seed: u64) -> Option<Cell> {
    let cells = largest_component(truth);
    start_cell_in(truth, &cells, seed)
}

/// [`start_cell`] with the largest component precomputed (it is the same for every trial of
/// a map).
pub fn start_cell_in(truth: &TruthGrid, component: &[u32], seed: u64) -> Option<Cell> {
    if component.is_empty() {
        return None;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let k = rng.random_range(0..component.len());
    Some(truth.geometry().cell(component[k] as usize))
}

/// The state of a running trial. Its strategy's hooks see it through a [`TrialView`].
pub struct Trial<'a> {
    truth: &'a TruthGrid,
    /// The truth's occupied cells as bit planes, for sensing.
    truth_bits: TruthBits,
    p: Params<'a>,
    strategy: Strategy,
    hooks: Box<dyn StrategyHooks>,
    map_name: String,
    seed: u64,
    start: Cell,
    t: u64,
    robots: Vec<Robot>,
    coverage: Coverage,
    links: Links,
    comm: CommStats,
    ws: Workspace,
    events: Vec<Event>,
    activity: Vec<Activity>,
    progress: Vec<StepRecord>,
    planner_s: f64,
    started: Instant,
    finished: bool,
}

impl std::fmt::Debug for Trial<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Trial")
            .field("map", &self.map_name)
            .field("strategy", &self.strategy)
            .field("seed", &self.seed)
            .field("step", &self.t)
            .finish_non_exhaustive()
    }
}

impl<'a> Trial<'a> {
    /// A trial of `strategy` on `truth` with the team starting together at `start`. The
    /// robots sense once before the first step.
    pub fn new(
        map_name: &str,
        truth: &'a TruthGrid,
        start: Cell,
        cfg: &'a SimConfig,
        strategy: Strategy,
        seed: u64,
    ) -> Result<Self, SimError> {
        cfg.validate()?;
        let hooks = strategy.build(cfg, truth.geometry());
        Self::with_hooks(map_name, truth, start, cfg, strategy, seed, hooks)
    }

    /// [`Trial::new`] with hooks made by the caller rather than by `strategy`'s registry
    /// entry (which still names the trial in its result): for a program that drives the
    /// hooks from outside, such as an environment whose agents choose the targets.
    pub fn with_hooks(
        map_name: &str,
        truth: &'a TruthGrid,
        start: Cell,
        cfg: &'a SimConfig,
        strategy: Strategy,
        seed: u64,
        hooks: Box<dyn StrategyHooks>,
    ) -> Result<Self, SimError> {
        cfg.validate()?;
        if !truth.is_free(start) {
            return Err(SimError::NoFreeCell);
        }
        let geom = *truth.geometry();
        let p = Params::new(cfg, &geom);
        let n = cfg.team_size;
        let robots = (0..n)
            .map(|i| {
                Robot::new(
                    i,
                    n,
                    start,
                    &geom,
                    cfg.windows.interval_steps,
                    p.gain_cells,
                    p.gain_factor,
                )
            })
            .collect();
        let mut trial = Trial {
            truth,
            truth_bits: TruthBits::new(truth),
            strategy,
            hooks,
            map_name: map_name.to_string(),
            seed,
            start,
            t: 0,
            robots,
            coverage: Coverage::new(truth, start, n),
            links: Links::none(n),
            comm: CommStats::default(),
            ws: Workspace::new(&geom, cfg.vop.max_sinks),
            events: Vec::new(),
            activity: vec![Activity::default(); n],
            progress: Vec::new(),
            planner_s: 0.0,
            started: Instant::now(),
            finished: false,
            p,
        };
        trial.sense_all();
        trial.record_progress();
        Ok(trial)
    }

    /// Steps taken so far.
    pub fn step_count(&self) -> u64 {
        self.t
    }

    /// The team's start cell.
    pub fn start(&self) -> Cell {
        self.start
    }

    /// The robots.
    pub fn robots(&self) -> &[Robot] {
        &self.robots
    }

    /// The true map.
    pub fn truth(&self) -> &TruthGrid {
        self.truth
    }

    /// Coverage counters.
    pub fn coverage(&self) -> &Coverage {
        &self.coverage
    }

    /// This step's links.
    pub fn links(&self) -> &Links {
        &self.links
    }

    /// The strategy.
    pub fn strategy(&self) -> Strategy {
        self.strategy
    }

    /// The config.
    pub fn config(&self) -> &SimConfig {
        self.p.cfg
    }

    /// The trial as an observer sees it now: read-only borrows of its state.
    pub fn state(&self) -> StepState<'_> {
        StepState {
            step: self.t,
            map_name: &self.map_name,
            strategy: self.strategy,
            seed: self.seed,
            start: self.start,
            config: self.p.cfg,
            truth: self.truth,
            robots: &self.robots,
            coverage: &self.coverage,
            links: &self.links,
        }
    }

    /// Communication counters so far.
    pub fn comm_stats(&self) -> &CommStats {
        &self.comm
    }

    /// Whether shared coverage has reached the target.
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// Whether the trial has ended (coverage target reached or `max_steps` taken).
    pub fn is_over(&self) -> bool {
        self.finished || self.t >= self.p.cfg.max_steps
    }

    /// Robot `i`'s reachable frontier cells (each group's representative) with their
    /// `U_front`, into `out`, highest first (ties in the order default exploration breaks
    /// them), as default exploration would rank them now with the region the robot holds.
    /// Looking changes nothing: no region update, no plan, so a trial that is ranked at
    /// every step runs exactly as one that is not.
    pub fn rank_frontiers(&mut self, i: usize, out: &mut Vec<(Cell, f64)>) {
        out.clear();
        let t = self.t;
        if crate::explore::rank(&mut self.robots[i], &self.p, &mut self.ws, t) {
            crate::explore::ranked_into(&self.ws, out);
        }
    }

    /// Runs the trial to its end and returns the result.
    pub fn run(mut self, observer: &mut impl StepObserver) -> TrialResult {
        observer.on_start(&self.state());
        while !self.is_over() {
            self.step(observer);
        }
        let result = self.result();
        observer.on_finish(&self.state(), &result);
        result
    }

    /// One step of the whole team. The phases, in order, with the strategy hook
    /// ([`StrategyHooks`]) each calls:
    ///
    /// 1. **Links**: who is in communication (on true positions and the true map), subteams
    ///    (components of the link graph, or direct links only without `multi_hop`).
    /// 2. **Exchange**: each subteam fuses maps (occupied > free > unknown, only the cells
    ///    new to the receiver) and merges plans (newest timestamp wins).
    /// 3. **React** (`wants_regions`, `on_contact`): a subteam whose fused map changed by
    ///    more than `Δm` since its last region update, or whose strategy asks for it,
    ///    re-auctions regions (Algorithm 2); then the strategy reacts (MACE pairs in contact
    ///    close their open windows and, on a changed map, get a new window `t + Δc` and
    ///    corridor, Algorithm 3; a full Rendezvous team holds its meeting and schedules the
    ///    next).
    /// 4. **Windows** (`after_contacts`): MACE windows that passed without contact are
    ///    missed and rescheduled; Rendezvous meetings that timed out are rescheduled.
    /// 5. **Plan** (`before_plan`, `plan`): frontier targets that receded are tracked; robots
    ///    without a target pick one through their strategy (MACE: orienteering detour when a
    ///    window is near; Rendezvous: leave for the meeting just in time; otherwise default
    ///    exploration).
    /// 6. **Move** (`on_arrival`): each robot drives `speed` along its path (remainders
    ///    carry over).
    /// 7. **Sense**: each robot updates its belief with the LiDAR at its new position.
    /// 8. **Record** (`end_of_step`): coverage, the step counter, observer callbacks.
    pub fn step(&mut self, observer: &mut impl StepObserver) {
        self.events.clear();
        self.update_links();
        let exchanged =
            exchange(&mut self.robots, &self.links, self.p.cfg.multi_hop, &mut self.coverage);
        for (members, changed) in exchanged {
            if changed > 0 {
                self.comm.exchanges += 1;
            }
            self.events.push(Event::Exchange { members, changed });
        }
        {
            let (hooks, mut view) = self.split();
            react::react(hooks, &mut view);
            hooks.after_contacts(&mut view);
        }
        let t0 = Instant::now();
        self.plan_all();
        self.planner_s += t0.elapsed().as_secs_f64();
        self.move_all();
        self.sense_all();
        {
            let (hooks, mut view) = self.split();
            hooks.end_of_step(&mut view);
        }
        self.t += 1;
        self.record_progress();
        if self.coverage.shared() >= self.p.cfg.coverage_target {
            self.finished = true;
        }
        observer.on_step(&self.state(), &self.events);
    }

    fn record_progress(&mut self) {
        self.progress.push(StepRecord {
            step: self.t,
            global: self.coverage.global() as f32,
            shared: self.coverage.shared() as f32,
        });
    }

    fn update_links(&mut self) {
        let rule = self.hooks.link_rule();
        let links = Links::for_step(rule, self.t, self.truth, &self.robots, &self.p.cfg.comm);
        let n = self.robots.len();
        for a in 0..n {
            for b in a + 1..n {
                match (self.links.linked(a, b), links.linked(a, b)) {
                    (false, true) => {
                        self.comm.link_ups += 1;
                        self.events.push(Event::LinkUp { a, b });
                    }
                    (true, false) => self.events.push(Event::LinkDown { a, b }),
                    _ => {}
                }
            }
        }
        self.links = links;
    }

    /// Senses for every robot; each robot's count of cells new to its belief goes to its
    /// activity, and a robot that drove towards a default-exploration frontier adds the step
    /// and those cells to the exploration counters.
    fn sense_all(&mut self) {
        let range = self.p.lidar_cells;
        for r in &mut self.robots {
            let before = r.journal.len();
            let journal = &mut r.journal;
            sense_bits(
                self.truth,
                &self.truth_bits,
                &mut r.belief,
                &r.unknown,
                r.pos,
                range,
                &mut self.ws.fov,
                |i, _| journal.push(i as u32),
            );
            let coverage = &mut self.coverage;
            let id = r.id;
            let mut redundant = 0;
            r.absorb_journal_tail(before, |i| {
                redundant += u64::from(coverage.on_known_free(id, i))
            });
            self.comm.redundant_cells += redundant;
            if r.done && !r.frontiers.is_empty() {
                r.done = false;
            }
            let activity = &mut self.activity[id];
            activity.new_cells = (r.journal.len() - before) as u32;
            if activity.wait.is_none()
                && activity.target.is_some_and(|x| x.kind == TargetKind::Frontier)
            {
                self.comm.explore_steps += 1;
                self.comm.explore_new_cells += u64::from(activity.new_cells);
            }
        }
    }

    /// The strategy's hooks and the view they work on, borrowed apart.
    pub(crate) fn split(&mut self) -> (&mut dyn StrategyHooks, TrialView<'_, 'a>) {
        let view = TrialView {
            t: self.t,
            p: &self.p,
            robots: &mut self.robots,
            links: &self.links,
            ws: &mut self.ws,
            events: &mut self.events,
            comm: &mut self.comm,
            activity: &self.activity,
        };
        (&mut *self.hooks, view)
    }

    fn plan_all(&mut self) {
        for i in 0..self.robots.len() {
            self.track_target(i);
            let (hooks, mut view) = self.split();
            hooks.before_plan(&mut view, i);
            let r = &view.robots[i];
            if r.target.is_some() || r.wait.is_some() {
                continue;
            }
            let planned = hooks.plan(&mut view, i);
            let r = &mut self.robots[i];
            r.stats.plans += 1;
            if let Some(route) = planned {
                let target = route.target();
                let path = &self.ws.path;
                debug_assert!(
                    path.first().is_some_and(|&c| c == r.pos) && path.last() == Some(&target.cell),
                    "robot {i}: a route's path must be the view's last one ({target:?})"
                );
                r.set_target(target, path);
            }
            self.share_plan(i);
        }
    }

    /// Robot `i`'s own plan, just decided, told at once to the teammates it is in
    /// communication with, so that a teammate planning later in the same step sees it.
    fn share_plan(&mut self, i: usize) {
        let Some(plan) = self.robots[i].plans.get(i).copied() else { return };
        for k in 0..self.robots.len() {
            let reach = if self.p.cfg.multi_hop {
                self.links.connected(i, k)
            } else {
                self.links.linked(i, k)
            };
            if k != i && reach {
                self.robots[k].plans.set(i, plan);
            }
        }
    }

    /// A frontier target whose cell stopped being a frontier cell moves to the nearest
    /// frontier cell within the tracking radius (the frontier receded as it was approached);
    /// with none left there, the target is dropped and the robot replans.
    fn track_target(&mut self, i: usize) {
        let rad = self.p.track_radius_cells;
        let r = &mut self.robots[i];
        let Some(target) = r.target else { return };
        if !target.kind.is_frontier() {
            return;
        }
        let geom = *r.belief.geometry();
        if r.frontiers.is_frontier(geom.idx(target.cell)) {
            return;
        }
        let mut best: Option<(i64, usize)> = None;
        for dy in -rad..=rad {
            for dx in -rad..=rad {
                let c = Cell::new(target.cell.x + dx, target.cell.y + dy);
                if let Some(idx) = geom.try_idx(c)
                    && r.frontiers.is_frontier(idx)
                {
                    let key = (c.dist2_cells(target.cell), idx);
                    if best.is_none_or(|b| key < b) {
                        best = Some(key);
                    }
                }
            }
        }
        let Some((_, idx)) = best else {
            r.clear_target();
            return;
        };
        let new_cell = geom.cell(idx);
        // Extend the path from its end (the old target) to the new one.
        let belief = &r.belief;
        let from = r.path.last().copied().unwrap_or(r.pos);
        let len = astar(
            &geom,
            |k| belief.at(k) == Belief::Free,
            from,
            new_cell,
            &mut self.ws.astar,
            &mut self.ws.path,
        );
        if len.is_none() {
            r.clear_target();
            return;
        }
        if r.path.is_empty() {
            r.path.push(r.pos);
            r.path_next = 1;
        }
        r.path.extend_from_slice(&self.ws.path[1..]);
        r.target = Some(Target { cell: new_cell, kind: target.kind });
    }

    fn move_all(&mut self) {
        let speed = self.p.speed_cells;
        let res = self.p.res_m;
        let t = self.t;
        for i in 0..self.robots.len() {
            let r = &mut self.robots[i];
            self.activity[i] = Activity { wait: r.wait, target: r.target, new_cells: 0 };
            if r.wait.is_some() {
                self.comm.wait_steps += 1;
            } else if r
                .target
                .is_some_and(|x| !matches!(x.kind, TargetKind::Frontier | TargetKind::Point))
            {
                self.comm.comm_travel_steps += 1;
            }
            if r.wait.is_some() || r.target.is_none() {
                r.carry_cells = 0.0;
                continue;
            }
            let mut budget = speed + r.carry_cells;
            let mut moved = false;
            while r.path_next < r.path.len() {
                let next = r.path[r.path_next];
                let cost = if next.x != r.pos.x && next.y != r.pos.y {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                };
                if budget + 1e-9 < cost {
                    break;
                }
                budget -= cost;
                r.stats.distance_m += cost * res;
                r.pos = next;
                r.path_next += 1;
                moved = true;
            }
            let target = r.target.expect("checked above");
            if r.pos == target.cell {
                r.carry_cells = 0.0;
                let (hooks, mut view) = self.split();
                hooks.on_arrival(&mut view, i, target);
                self.robots[i].clear_target();
            } else if r.path_next >= r.path.len() {
                // The path ended short of the target: no progress is possible.
                r.blacklist.push((target.cell, t + self.p.cfg.frontier.blacklist_steps));
                r.clear_target();
                r.carry_cells = 0.0;
            } else {
                r.carry_cells = if moved {
                    budget.min(std::f64::consts::SQRT_2)
                } else {
                    budget.min(speed + 1.5)
                };
            }
        }
    }

    /// The window and meeting records so far, in canonical order (closing step, then
    /// robots); those still scheduled close as `open_at_end` at the current step count.
    pub fn window_records(&self) -> Vec<WindowRecord> {
        let mut records = self.hooks.window_records(self.t);
        WindowRecord::sort(&mut records);
        records
    }

    /// The result so far.
    pub fn result(&self) -> TrialResult {
        TrialResult {
            map: self.map_name.clone(),
            strategy: self.strategy,
            seed: self.seed,
            start: self.start,
            finished: self.finished,
            steps: self.t,
            global_coverage: self.coverage.global(),
            shared_coverage: self.coverage.shared(),
            distance_m: self.robots.iter().map(|r| r.stats.distance_m).collect(),
            comm: self.comm.clone(),
            progress: self.progress.clone(),
            windows: self.window_records(),
            planner_s: self.planner_s,
            wall_s: self.started.elapsed().as_secs_f64(),
        }
    }
}
