//! Whole-trial invariants, checked step by step by an observer that recomputes what each
//! robot may know from first principles (its own line of sight, and teammates it was in
//! communication with), and batch determinism across thread counts.

use mace_core::comm::CommModel;
use mace_core::grid::{Belief, Cell, Truth, TruthGrid};
use mace_core::mapgen::maze::{self, MazeParams};
use mace_core::mapgen::urban::{self, UrbanParams};
use mace_core::visibility::{FovScratch, for_each_visible};
use mace_sim::batch::{BatchMap, run_batch, trial_specs};
use mace_sim::{
    Event, LinkRule, SimConfig, StepObserver, StepState, Strategy, Trial, TrialResult, WindowKind,
    WindowOutcome, start_cell,
};

fn small_maze(seed: u64) -> TruthGrid {
    maze::generate(&MazeParams { seed, width_m: 72, height_m: 64, ..MazeParams::default() })
        .unwrap()
}

fn small_urban(seed: u64) -> TruthGrid {
    urban::generate(&UrbanParams { seed, width_m: 140, height_m: 110, ..UrbanParams::default() })
        .unwrap()
}

fn config_for(truth: &TruthGrid) -> SimConfig {
    SimConfig::scaled_for(truth.geometry().extent_m(), truth.geometry().resolution_m())
}

/// Recomputes, independently of the engine, which cells each robot may know, and checks the
/// engine against it after every step.
struct Checker {
    /// `possible[i][cell]`: robot `i` saw the cell or was linked to someone who could know it.
    possible: Vec<Vec<bool>>,
    prev_pos: Vec<Cell>,
    fov: FovScratch,
    steps: u64,
    exchanges: u64,
    /// Exchanges after the first step.
    later_exchanges: u64,
    /// Who the strategy links: the config's model, or a reference condition.
    rule: LinkRule,
}

impl Checker {
    fn new() -> Self {
        Self {
            possible: Vec::new(),
            prev_pos: Vec::new(),
            fov: FovScratch::new(),
            steps: 0,
            exchanges: 0,
            later_exchanges: 0,
            rule: LinkRule::Model,
        }
    }

    fn see(&mut self, trial: &StepState<'_>) {
        let truth = trial.truth();
        let geom = *truth.geometry();
        let range = trial.config().lidar_range_m / geom.resolution_m();
        for (i, r) in trial.robots().iter().enumerate() {
            let possible = &mut self.possible[i];
            for_each_visible(
                r.pos,
                range,
                &geom,
                |c| truth.is_blocked(c),
                &mut self.fov,
                |c| {
                    possible[geom.idx(c)] = true;
                },
            );
        }
    }

    fn check(&self, trial: &StepState<'_>) {
        let truth = trial.truth();
        let t = trial.step_count();
        for (i, r) in trial.robots().iter().enumerate() {
            assert_eq!(truth.get(r.pos), Some(Truth::Free), "step {t}: robot {i} on {:?}", r.pos);
            for (k, &b) in r.belief.cells().iter().enumerate() {
                match (b, truth.at(k)) {
                    (Belief::Unknown, _) => continue,
                    (Belief::Free, Truth::Occupied) | (Belief::Occupied, Truth::Free) => {
                        panic!("step {t}: robot {i} contradicts truth at cell {k}")
                    }
                    _ => {}
                }
                assert!(
                    self.possible[i][k],
                    "step {t}: robot {i} knows cell {k} it could not know"
                );
            }
        }
    }
}

impl StepObserver for Checker {
    fn on_start(&mut self, trial: &StepState<'_>) {
        let n = trial.robots().len();
        self.rule = trial.strategy().build(trial.config(), trial.truth().geometry()).link_rule();
        self.possible = vec![vec![false; trial.truth().len()]; n];
        self.see(trial);
        self.prev_pos = trial.robots().iter().map(|r| r.pos).collect();
        self.check(trial);
    }

    fn on_step(&mut self, trial: &StepState<'_>, events: &[Event]) {
        // The exchange of this step used the links at the positions before the move.
        let cfg = trial.config();
        let truth = trial.truth();
        let res = truth.geometry().resolution_m();
        let n = self.prev_pos.len();
        let linked = |a: usize, b: usize| match self.rule {
            LinkRule::Model => {
                cfg.comm.in_comms(self.prev_pos[a], self.prev_pos[b], res, |c| truth.is_blocked(c))
            }
            LinkRule::Always => true,
            LinkRule::StartOnly => self.steps == 0,
        };
        // Components of the link graph (subteams).
        let mut comp: Vec<usize> = (0..n).collect();
        for _ in 0..n {
            for a in 0..n {
                for b in 0..n {
                    if a != b && linked(a, b) && comp[b] < comp[a] {
                        comp[a] = comp[b];
                    }
                }
            }
        }
        let before = self.possible.clone();
        for a in 0..n {
            for b in 0..n {
                // With relays a robot may learn from its whole subteam, otherwise only from
                // direct links, and only what the other knew before this step.
                let reach = if cfg.multi_hop { comp[a] == comp[b] } else { linked(a, b) };
                if a != b && reach {
                    for (p, &q) in self.possible[a].iter_mut().zip(&before[b]) {
                        *p |= q;
                    }
                }
            }
        }
        for e in events {
            if let Event::Exchange { members, .. } = e {
                self.exchanges += 1;
                self.later_exchanges += u64::from(self.steps > 0);
                assert!(
                    members.iter().all(|&m| comp[m] == comp[members[0]]),
                    "step {}: exchange among {members:?}, which are not in communication",
                    trial.step_count()
                );
            }
        }
        self.see(trial);
        self.prev_pos = trial.robots().iter().map(|r| r.pos).collect();
        self.check(trial);
        self.steps += 1;
    }
}

fn run_checked(
    truth: &TruthGrid,
    cfg: &SimConfig,
    strategy: Strategy,
    seed: u64,
) -> (TrialResult, Checker) {
    let start = start_cell(truth, seed).unwrap();
    let trial = Trial::new("test", truth, start, cfg, strategy, seed).unwrap();
    let mut checker = Checker::new();
    let result = trial.run(&mut checker);
    (result, checker)
}

#[test]
fn every_strategy_keeps_the_invariants_and_finishes() {
    for (name, truth) in [("maze", small_maze(7)), ("urban", small_urban(3))] {
        let cfg = config_for(&truth);
        for strategy in Strategy::ALL {
            for seed in 0..2 {
                let (r, checker) = run_checked(&truth, &cfg, strategy, seed);
                assert!(
                    r.finished,
                    "{name} {strategy} seed {seed}: not finished after {} steps",
                    r.steps
                );
                assert!(r.steps < cfg.max_steps);
                assert!(r.shared_coverage >= cfg.coverage_target);
                assert_eq!(checker.steps, r.steps);
                assert!(
                    checker.exchanges > 0,
                    "{name} {strategy} seed {seed}: the team never exchanged"
                );
            }
        }
    }
}

/// The reference conditions: with perfect communication every robot knows, after each
/// step's exchange, what any robot knew (shared coverage catches up with global coverage at
/// every step); with none, the team
/// exchanges at the first step only. Both keep the invariants and finish.
#[test]
fn reference_conditions_link_everyone_or_no_one() {
    let truth = small_maze(7);
    let cfg = config_for(&truth);
    let perfect = Strategy::by_name("perfect-comm").unwrap();
    let none = Strategy::by_name("no-comm").unwrap();
    for seed in 0..2 {
        let (r, checker) = run_checked(&truth, &cfg, perfect, seed);
        assert!(r.finished, "perfect-comm seed {seed}: {} steps", r.steps);
        // What anyone knew at the end of a step, everyone knows after the next exchange.
        let steps = r.progress.windows(2);
        assert!(steps.clone().all(|w| w[1].shared >= w[0].global), "perfect-comm seed {seed}");
        assert!(checker.later_exchanges > 0);
        let (r, checker) = run_checked(&truth, &cfg, none, seed);
        assert!(r.finished, "no-comm seed {seed}: {} steps", r.steps);
        assert_eq!(checker.later_exchanges, 0, "no-comm seed {seed} exchanged after the start");
        let pairs = (cfg.team_size * (cfg.team_size - 1) / 2) as u32;
        assert_eq!(r.comm.link_ups, pairs, "no-comm seed {seed}: every pair linked at the start");
    }
}

#[test]
fn other_communication_models_keep_the_invariants() {
    let truth = small_maze(11);
    let base = config_for(&truth);
    let models = [
        CommModel::Disk { range_m: 30.0 },
        CommModel::attenuation_default(),
        CommModel::LineOfSight { range_m: 40.0 },
    ];
    for (k, model) in models.into_iter().enumerate() {
        // The last one also exchanges over direct links only.
        let cfg = SimConfig { comm: model, multi_hop: k != 2, ..base.clone() };
        for strategy in Strategy::ALL {
            let (r, _) = run_checked(&truth, &cfg, strategy, 5);
            assert!(r.finished, "{model:?} {strategy}: not finished after {} steps", r.steps);
        }
    }
}

/// The two robots of a pair hold the same window time, missed count and corridor after
/// every step, across encounters and misses.
#[test]
fn pair_schedules_stay_identical() {
    struct PairCheck {
        misses: u32,
        schedules: u32,
    }
    impl StepObserver for PairCheck {
        fn on_step(&mut self, trial: &StepState<'_>, events: &[Event]) {
            let robots = trial.robots();
            let t = trial.step_count();
            for a in 0..robots.len() {
                for b in a + 1..robots.len() {
                    let (wa, wb) = (&robots[a].windows[b], &robots[b].windows[a]);
                    assert_eq!(wa.t_c, wb.t_c, "step {t}: t_c of {a}-{b}");
                    assert_eq!(wa.missed, wb.missed, "step {t}: missed of {a}-{b}");
                    assert_eq!(wa.corridor, wb.corridor, "step {t}: corridor of {a}-{b}");
                }
            }
            for e in events {
                match e {
                    Event::WindowMissed { .. } => self.misses += 1,
                    Event::WindowScheduled { .. } => self.schedules += 1,
                    _ => {}
                }
            }
        }
    }
    let mut check = PairCheck { misses: 0, schedules: 0 };
    for (truth, seed) in [(small_maze(7), 1), (small_urban(3), 0), (small_urban(4), 2)] {
        let cfg = config_for(&truth);
        let start = start_cell(&truth, seed).unwrap();
        // The paper's MACE and every variant (mace-adaptive has all mechanisms on).
        let variants =
            ["mace-anchor", "mace-partner", "mace-frontier", "mace-cap", "mace-adaptive"];
        let variants = variants.map(|n| n.parse::<Strategy>().unwrap());
        for strategy in std::iter::once(Strategy::Mace).chain(variants) {
            let r = Trial::new("t", &truth, start, &cfg, strategy, seed).unwrap().run(&mut check);
            assert!(r.finished, "{strategy}");
        }
    }
    assert!(
        check.schedules > 0 && check.misses > 0,
        "the trials must exercise both encounters and misses"
    );
}

#[test]
fn batch_results_do_not_depend_on_thread_count() {
    let (maze, urban) = (small_maze(2), small_urban(1));
    let maps = vec![
        BatchMap { name: "maze".into(), config: config_for(&maze), truth: maze },
        BatchMap { name: "urban".into(), config: config_for(&urban), truth: urban },
    ];
    let specs = trial_specs(maps.len(), &Strategy::ALL, &[0, 1]);
    let run = |threads: usize| -> Vec<TrialResult> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| run_batch(&maps, &specs, |_, _| ()))
            .into_iter()
            .map(|r| r.unwrap().deterministic_part())
            .collect()
    };
    let one = run(1);
    let two = run(2);
    assert_eq!(one.len(), specs.len());
    assert_eq!(one, two);
    // Results come back in spec order.
    for (r, s) in one.iter().zip(&specs) {
        assert_eq!(
            (r.strategy, r.seed, r.map.as_str()),
            (s.strategy, s.seed, maps[s.map].name.as_str())
        );
    }
}

#[test]
fn the_same_seed_starts_every_strategy_in_the_same_cell() {
    let truth = small_urban(5);
    let cfg = config_for(&truth);
    let starts: Vec<Cell> = Strategy::ALL
        .iter()
        .map(|&s| {
            let start = start_cell(&truth, 9).unwrap();
            Trial::new("t", &truth, start, &cfg, s, 9).unwrap().result().start
        })
        .collect();
    assert!(starts.windows(2).all(|w| w[0] == w[1]));
    assert_ne!(start_cell(&truth, 9), start_cell(&truth, 10));
}

/// Every counter of windows and meetings is a count over the trial's window records, and
/// the records account for every robot-step of waiting and of travel towards a teammate.
#[test]
fn window_records_reconcile_with_the_counters() {
    let mut seen: Vec<WindowOutcome> = Vec::new();
    let mut measured = 0;
    for (truth, seed) in [(small_maze(7), 1), (small_urban(3), 0), (small_urban(4), 2)] {
        let cfg = config_for(&truth);
        let start = start_cell(&truth, seed).unwrap();
        for strategy in Strategy::ALL {
            let r = Trial::new("t", &truth, start, &cfg, strategy, seed).unwrap().run(&mut ());
            let w = &r.windows;
            let c = &r.comm;
            let what = format!("{strategy} seed {seed}");
            assert!(c.explore_steps > 0 && c.explore_new_cells > 0, "{what}: {c:?}");
            assert_eq!(w.is_empty(), strategy == Strategy::Opportunistic, "{what}");
            let count = |f: &dyn Fn(&mace_sim::WindowRecord) -> bool| {
                w.iter().filter(|x| f(x)).count() as u32
            };
            let window = |x: &mace_sim::WindowRecord| x.kind == WindowKind::Window;
            let due = |x: &mace_sim::WindowRecord| window(x) && x.outcome.came_due();
            assert_eq!(c.windows_scheduled, count(&due), "{what}");
            assert_eq!(c.windows_successful, count(&|x| window(x) && x.outcome.met()), "{what}");
            assert_eq!(c.windows_missed, count(&|x| x.outcome == WindowOutcome::Missed), "{what}");
            assert_eq!(c.forced_rendezvous, count(&|x| due(x) && x.forced), "{what}");
            let attended: usize = w
                .iter()
                .filter(|x| due(x))
                .map(|x| x.robots.iter().filter(|q| q.arrived_step.is_some()).count())
                .sum();
            assert_eq!(c.windows_attended as usize, attended, "{what}");
            assert_eq!(c.meetings, count(&|x| x.outcome == WindowOutcome::Met), "{what}");
            let sum = |f: &dyn Fn(&mace_sim::RobotWindow) -> u64| -> u64 {
                w.iter().flat_map(|x| &x.robots).map(f).sum()
            };
            assert_eq!(c.wait_steps, sum(&|q| q.waited_steps), "{what}");
            assert_eq!(c.comm_travel_steps, sum(&|q| q.travel_steps), "{what}");
            for (k, x) in w.iter().enumerate() {
                let ids: Vec<usize> = x.robot_ids().collect();
                match x.kind {
                    WindowKind::Window => assert!(ids.len() == 2 && ids[0] < ids[1], "{x:?}"),
                    WindowKind::Meeting => assert_eq!(ids, (0..cfg.team_size).collect::<Vec<_>>()),
                }
                assert!(x.scheduled_step < x.t_c && x.scheduled_step <= x.closed_step, "{x:?}");
                assert!(x.closed_step <= r.steps);
                assert_eq!(x.outcome == WindowOutcome::OpenAtEnd, x.closed_step == r.steps);
                if k > 0 {
                    let prev = &w[k - 1];
                    assert!(
                        (prev.closed_step, prev.robot_ids().collect::<Vec<_>>())
                            < (x.closed_step, ids)
                    );
                }
                for q in &x.robots {
                    assert_eq!(q.pursued, q.why_not.is_none(), "{x:?}");
                    assert!(q.arrived_step.is_none_or(|s| q.pursued && s <= x.closed_step));
                    measured += usize::from(q.dist_at_open_m.is_some());
                }
                seen.push(x.outcome);
            }
        }
    }
    for want in [WindowOutcome::Missed, WindowOutcome::Met, WindowOutcome::OpenAtEnd] {
        assert!(seen.contains(&want), "the trials must exercise {want:?}");
    }
    assert!(seen.iter().any(|o| o.met() && *o != WindowOutcome::Met), "a MACE window met");
    assert!(measured > 0, "distances at opening are measured");
}

/// `exploration.plan_radius_m`: a radius beyond the map changes nothing (every frontier lies
/// within it, so the limited field decides as the full one does), and a short one still
/// keeps the invariants and finishes, every strategy.
#[test]
fn a_planning_radius_keeps_the_invariants_and_beyond_the_map_changes_nothing() {
    let truth = small_maze(7);
    let exact = config_for(&truth);
    assert_eq!(exact.exploration.plan_radius_m, 0.0);
    let mut far = exact.clone();
    far.exploration.plan_radius_m = 1000.0;
    let mut near = exact.clone();
    near.exploration.plan_radius_m = 8.0;
    for strategy in Strategy::ALL {
        let (a, _) = run_checked(&truth, &exact, strategy, 0);
        let (b, _) = run_checked(&truth, &far, strategy, 0);
        assert_eq!(a.deterministic_part(), b.deterministic_part(), "{strategy}");
        let (c, checker) = run_checked(&truth, &near, strategy, 0);
        assert!(c.finished, "{strategy}: not finished after {} steps", c.steps);
        assert_eq!(checker.steps, c.steps);
    }
}

/// A plan is told to the teammates in communication as soon as it is decided: with perfect
/// communication every robot holds every teammate's own current plan after every step, so
/// a robot planning later in a step never picks without knowing what an earlier one chose.
#[test]
fn plans_reach_linked_teammates_in_the_step_they_are_made() {
    let truth = small_urban(3);
    let cfg = config_for(&truth);
    let perfect = Strategy::by_name("perfect-comm").unwrap();
    let start = start_cell(&truth, 1).unwrap();
    let mut trial = Trial::new("t", &truth, start, &cfg, perfect, 1).unwrap();
    for _ in 0..300 {
        trial.step(&mut ());
        let robots = trial.robots();
        for r in robots {
            for other in robots {
                assert_eq!(
                    r.plans.get(other.id),
                    other.plans.get(other.id),
                    "step {}: robot {} holds an old plan of robot {}",
                    trial.step_count(),
                    r.id,
                    other.id
                );
            }
        }
    }
}

/// The generated maze on which MACE once never finished (`mace map generate --generator maze
/// --width-m 120 --height-m 160 --seed 1380`, trial seed 0): the team met at window after
/// window without exchanging anything. Every MACE-named strategy finishes it, with the
/// windows it had then (`Δc` 85, `δ` 34, the sizes scaled by the map) and with the defaults.
#[test]
fn every_mace_strategy_finishes_the_map_that_once_locked_it_up() {
    let truth = mace_core::mapgen::generate_scaled("maze", 120, 160, Some(1380)).unwrap().unwrap();
    let defaults = config_for(&truth);
    let mut then = defaults.clone();
    (then.windows.interval_steps, then.windows.lookahead_steps, then.windows.missed_limit) =
        (85, 34, 2);
    let start = start_cell(&truth, 0).unwrap();
    for cfg in [&then, &defaults] {
        for strategy in Strategy::registered().into_iter().filter(|s| s.name().starts_with("mace"))
        {
            let trial = Trial::new("maze-1380", &truth, start, cfg, strategy, 0).unwrap();
            let result = trial.run(&mut ());
            let w = &cfg.windows;
            let name = strategy.name();
            assert!(result.finished, "{name}, Δc {}: did not finish: {result:?}", w.interval_steps);
        }
    }
}
