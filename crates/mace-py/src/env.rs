//! `EnvCore`: the engine side of `mace.ExplorationEnv` (the PettingZoo environment in
//! `python/mace/env.py`). One environment step is one engine step of the whole team.
//!
//! Each robot's action picks its next target among the `K` best frontier cells by the
//! default frontier utility `U_front` (the candidates the last observation listed), or is
//! "keep going" (the current target; default exploration when it has none) or "seek
//! teammate" (drive to where the teammate it has not heard from for longest was last
//! heard). The trial is a `mace_sim::Trial` whose hooks read those orders, named
//! `exploration-env` in results; everything else (links, exchange, regions, moving, sensing,
//! coverage) is the engine's.

use crate::trial::{TrialCell, new_trial, plan_map, result_dict, step_once};
use crate::{arrays, strategy};
use mace_cli::commands::run::PlanMap;
use mace_core::grid::{Belief, Cell};
use mace_sim::DynamicBuild;
use mace_sim::robot::TargetKind;
use mace_sim::{LinkRule, Route, Strategy, StrategyHooks, Trial, TrialView};
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, OnceLock};

/// Action 0: keep the current target (default exploration when there is none).
pub const KEEP_GOING: usize = 0;
/// Action 1: drive to the last known position of the teammate not heard from for longest.
pub const SEEK_TEAMMATE: usize = 1;
/// Actions `FIRST_CANDIDATE + k`: the observation's candidate `k`.
pub const FIRST_CANDIDATE: usize = 2;

/// What a robot was told to do at the next planning phase.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Order {
    Keep,
    Frontier(Cell),
    Seek { cell: Cell, teammate: usize },
}

type Orders = Arc<Mutex<Vec<Order>>>;

fn lock(orders: &Orders) -> std::sync::MutexGuard<'_, Vec<Order>> {
    orders.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// The hooks of an environment's trial: the orders of the last actions, then default
/// exploration.
struct EnvHooks {
    orders: Orders,
    rule: LinkRule,
}

impl StrategyHooks for EnvHooks {
    fn link_rule(&self) -> LinkRule {
        self.rule
    }

    fn before_plan(&mut self, view: &mut TrialView<'_, '_>, robot: usize) {
        if lock(&self.orders)[robot] != Order::Keep {
            view.robot_mut(robot).clear_target();
        }
    }

    fn plan(&mut self, view: &mut TrialView<'_, '_>, robot: usize) -> Option<Route> {
        let order = std::mem::replace(&mut lock(&self.orders)[robot], Order::Keep);
        let chosen = match order {
            Order::Keep => None,
            Order::Frontier(cell) => view.frontier_route(robot, cell),
            Order::Seek { cell, teammate } => {
                view.route_to(robot, cell, TargetKind::CommPoint { teammate })
            }
        };
        chosen.or_else(|| view.explore(robot))
    }
}

/// The registered name of environment trials (their hooks are made by the environment;
/// built from the registry, they are default exploration).
fn policy_strategy() -> Strategy {
    static POLICY: OnceLock<Strategy> = OnceLock::new();
    *POLICY.get_or_init(|| {
        let build: DynamicBuild = Arc::new(|_, _| {
            Box::new(EnvHooks { orders: Arc::new(Mutex::new(Vec::new())), rule: LinkRule::Model })
        });
        Strategy::register_dynamic(
            "exploration-env",
            "ExplorationEnv",
            "targets chosen by the agents of a Python ExplorationEnv",
            build,
        )
        .expect("the name `exploration-env` is free")
    })
}

/// The engine side of `mace.ExplorationEnv`.
#[pyclass(module = "mace", name = "EnvCore")]
pub struct EnvCore {
    inner: Mutex<EnvState>,
}

impl std::fmt::Debug for EnvCore {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("EnvCore")
    }
}

struct EnvState {
    map: PlanMap,
    rule: LinkRule,
    k: usize,
    crop: usize,
    n: usize,
    cell: Option<TrialCell>,
    orders: Orders,
    /// Steps between two rankings of a robot's candidates (sooner when it has no target).
    refresh: u64,
    /// Per robot, its candidates (cell, `U_front`), best first, at most `k`, and the step
    /// they were ranked at.
    candidates: Vec<Vec<(Cell, f64)>>,
    ranked_at: Vec<u64>,
    /// `[i * n + j]`: where robot `i` last heard robot `j`, and when.
    last_known: Vec<Cell>,
    last_heard: Vec<u64>,
    /// Coverage after the last step: global, shared, then each robot's own.
    coverage: Vec<f64>,
    scratch: Vec<(Cell, f64)>,
    broken: Option<String>,
}

impl EnvState {
    fn trial(&self) -> &Trial<'_> {
        self.cell.as_ref().expect("reset before use").borrow_dependent()
    }

    /// Reads the trial after a reset or a step: who heard whom, the candidates, coverage.
    fn observe(&mut self) {
        let n = self.n;
        let cell = self.cell.as_mut().expect("reset before use");
        let k = self.k;
        let refresh = self.refresh;
        let (candidates, ranked_at, scratch, last_known, last_heard, coverage) = (
            &mut self.candidates,
            &mut self.ranked_at,
            &mut self.scratch,
            &mut self.last_known,
            &mut self.last_heard,
            &mut self.coverage,
        );
        cell.with_dependent_mut(|_, trial| {
            let t = trial.step_count();
            let multi_hop = trial.config().multi_hop;
            for i in 0..n {
                for j in 0..n {
                    let l = trial.links();
                    let heard =
                        i == j || if multi_hop { l.connected(i, j) } else { l.linked(i, j) };
                    if heard {
                        last_known[i * n + j] = trial.robots()[j].pos;
                        last_heard[i * n + j] = t;
                    }
                }
            }
            for (i, out) in candidates.iter_mut().enumerate() {
                let due =
                    t >= ranked_at[i] + refresh || t == 0 || trial.robots()[i].target.is_none();
                if due {
                    trial.rank_frontiers(i, scratch);
                    out.clear();
                    out.extend(scratch.iter().take(k).copied());
                    ranked_at[i] = t;
                } else {
                    // Between rankings, a candidate that stopped being a frontier goes.
                    let r = &trial.robots()[i];
                    let g = *r.belief.geometry();
                    out.retain(|&(c, _)| r.frontiers.is_frontier(g.idx(c)));
                }
            }
            coverage.clear();
            coverage.push(trial.coverage().global());
            coverage.push(trial.coverage().shared());
            coverage.extend((0..n).map(|i| trial.coverage().robot(i)));
        });
    }

    /// The order that `action` of robot `i` gives.
    fn order(&self, i: usize, action: usize) -> Order {
        let n = self.n;
        match action {
            SEEK_TEAMMATE => {
                let trial = self.trial();
                let t = trial.step_count();
                let me = trial.robots()[i].pos;
                let longest = (0..n)
                    .filter(|&j| j != i && self.last_heard[i * n + j] < t)
                    .max_by_key(|&j| (t - self.last_heard[i * n + j], std::cmp::Reverse(j)));
                match longest {
                    Some(j) if self.last_known[i * n + j] != me => {
                        Order::Seek { cell: self.last_known[i * n + j], teammate: j }
                    }
                    _ => Order::Keep,
                }
            }
            a if a >= FIRST_CANDIDATE => match self.candidates[i].get(a - FIRST_CANDIDATE) {
                Some(&(cell, _)) => Order::Frontier(cell),
                None => Order::Keep,
            },
            _ => Order::Keep,
        }
    }

    fn reset(&mut self, py: Python<'_>, seed: u64) -> PyResult<()> {
        let hooks = EnvHooks { orders: self.orders.clone(), rule: self.rule };
        lock(&self.orders).iter_mut().for_each(|o| *o = Order::Keep);
        self.cell =
            Some(new_trial(py, self.map.clone(), policy_strategy(), seed, Some(Box::new(hooks)))?);
        self.broken = None;
        let n = self.n;
        let start = self.trial().robots()[0].pos;
        self.last_known = vec![start; n * n];
        self.last_heard = vec![0; n * n];
        self.ranked_at = vec![0; n];
        self.observe();
        Ok(())
    }
}

/// The observation arrays of every robot, stacked on a first axis of length N.
type Observation<'py> = (
    Bound<'py, PyArray3<u8>>,
    Bound<'py, PyArray3<f32>>,
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray2<i8>>,
    Bound<'py, PyArray3<f32>>,
    Bound<'py, PyArray2<i8>>,
    u64,
);

impl EnvCore {
    fn with<R>(&self, f: impl FnOnce(&mut EnvState) -> R) -> R {
        let mut s = self.inner.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        f(&mut s)
    }
}

#[pymethods]
impl EnvCore {
    /// An environment on `map` (a shipped name or a file) with the config `mace run
    /// --config config --set …` gives it, `team_size` robots, links by `comm` (`model`:
    /// the config's communication model; `perfect`; `none`), `candidates` targets per
    /// action, ranked anew every `refresh` steps (and whenever a robot has no target; in
    /// between, candidates that stopped being frontier cells are dropped), and a `crop` x
    /// `crop` belief window. Call `reset` before stepping.
    #[new]
    #[pyo3(signature = (map, team_size, comm="model", config=None, set=Vec::new(), candidates=8, crop=32, refresh=5))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        map: &str,
        team_size: usize,
        comm: &str,
        config: Option<PathBuf>,
        mut set: Vec<String>,
        candidates: usize,
        crop: usize,
        refresh: u64,
    ) -> PyResult<Self> {
        let rule = match comm {
            "model" => LinkRule::Model,
            "perfect" => LinkRule::Always,
            "none" => LinkRule::StartOnly,
            other => {
                return Err(crate::bad_input(
                    py,
                    format!("comm: `{other}` is not one of model, perfect, none"),
                ));
            }
        };
        if candidates == 0 || crop == 0 || refresh == 0 {
            return Err(crate::bad_input(py, "candidates, crop and refresh must be at least 1"));
        }
        set.push(format!("team_size={team_size}"));
        let map = plan_map(py, map, config, set)?;
        let n = map.entry.config.team_size;
        Ok(Self {
            inner: Mutex::new(EnvState {
                map,
                rule,
                k: candidates,
                crop,
                n,
                cell: None,
                orders: Arc::new(Mutex::new(vec![Order::Keep; n])),
                refresh,
                candidates: vec![Vec::new(); n],
                ranked_at: vec![0; n],
                last_known: Vec::new(),
                last_heard: Vec::new(),
                coverage: Vec::new(),
                scratch: Vec::new(),
                broken: None,
            }),
        })
    }

    /// Robots in the team.
    #[getter]
    fn team_size(&self) -> usize {
        self.with(|s| s.n)
    }

    /// Candidates per action.
    #[getter]
    fn candidates(&self) -> usize {
        self.with(|s| s.k)
    }

    /// Side of the belief window, cells.
    #[getter]
    fn crop(&self) -> usize {
        self.with(|s| s.crop)
    }

    /// The config's step limit.
    #[getter]
    fn max_steps(&self) -> u64 {
        self.with(|s| s.map.entry.config.max_steps)
    }

    /// The map's name.
    #[getter]
    fn map_name(&self) -> String {
        self.with(|s| s.map.entry.name.clone())
    }

    /// Starts a new trial for `seed` (the start cell is the one `mace run` draws for it).
    fn reset(&self, py: Python<'_>, seed: u64) -> PyResult<()> {
        self.with(|s| s.reset(py, seed))
    }

    /// Gives each robot its action (`actions[i]`, see the module constants) and takes one
    /// engine step. Returns `(terminated, truncated)`: shared coverage reached its target,
    /// or the step limit came first.
    fn step(&self, py: Python<'_>, actions: Vec<usize>) -> PyResult<(bool, bool)> {
        let outcome = py.detach(|| {
            self.with(|s| {
                if let Some(why) = &s.broken {
                    return Err(why.clone());
                }
                if actions.len() != s.n {
                    return Err(format!("{} actions for {} robots", actions.len(), s.n));
                }
                let orders: Vec<Order> =
                    actions.iter().enumerate().map(|(i, &a)| s.order(i, a)).collect();
                lock(&s.orders).copy_from_slice(&orders);
                let cell = s.cell.as_mut().ok_or("reset before step")?;
                let stepped = cell.with_dependent_mut(|_, trial| {
                    if !trial.is_over() {
                        step_once(trial)?;
                    }
                    Ok::<_, String>(())
                });
                if let Err(why) = stepped {
                    s.broken = Some(why.clone());
                    return Err(why);
                }
                s.observe();
                let t = s.trial();
                let finished = t.is_finished();
                Ok((finished, t.is_over() && !finished))
            })
        });
        outcome.map_err(|why| strategy::take_error(py, why))
    }

    /// Every robot's observation arrays, stacked: belief windows (N, C, C) uint8 (0 unknown,
    /// 1 free, 2 occupied, outside the map 2), teammates (N, N, 2) float32 (each robot's
    /// last known cell of every robot, as an offset from its own), steps since heard (N, N)
    /// float32, links (N, N) int8, candidates (N, K, 3) float32 (offset x, offset y,
    /// `U_front`; zero rows past the last), action masks (N, K + 2) int8, and the step.
    fn observe<'py>(&self, py: Python<'py>) -> Observation<'py> {
        self.with(|s| {
            let (n, k, c) = (s.n, s.k, s.crop);
            let trial = s.trial();
            let robots = trial.robots();
            let t = trial.step_count();
            let mut windows = vec![2u8; n * c * c];
            for (i, r) in robots.iter().enumerate() {
                let g = r.belief.geometry();
                let half = (c / 2) as i32;
                let out = &mut windows[i * c * c..(i + 1) * c * c];
                for (row, line) in out.chunks_mut(c).enumerate() {
                    let y = r.pos.y - half + row as i32;
                    for (col, v) in line.iter_mut().enumerate() {
                        let x = r.pos.x - half + col as i32;
                        if let Some(idx) = g.try_idx(Cell::new(x, y)) {
                            *v = arrays::belief_code(r.belief.at(idx));
                        }
                    }
                }
            }
            let mut mates = Vec::with_capacity(n * n * 2);
            let mut ages = Vec::with_capacity(n * n);
            for (i, r) in robots.iter().enumerate() {
                let me = r.pos;
                for j in 0..n {
                    let at = s.last_known[i * n + j];
                    mates.push((at.x - me.x) as f32);
                    mates.push((at.y - me.y) as f32);
                    ages.push((t - s.last_heard[i * n + j]) as f32);
                }
            }
            let links = trial.links();
            let link: Vec<i8> = (0..n * n)
                .map(|q| i8::from(q / n != q % n && links.linked(q / n, q % n)))
                .collect();
            let mut cand = vec![0f32; n * k * 3];
            let mut mask = vec![0i8; n * (k + FIRST_CANDIDATE)];
            for i in 0..n {
                let me = robots[i].pos;
                let m = &mut mask[i * (k + FIRST_CANDIDATE)..(i + 1) * (k + FIRST_CANDIDATE)];
                m[KEEP_GOING] = 1;
                m[SEEK_TEAMMATE] = i8::from(s.order(i, SEEK_TEAMMATE) != Order::Keep);
                for (q, &(cell, u)) in s.candidates[i].iter().enumerate() {
                    let row = &mut cand[(i * k + q) * 3..(i * k + q) * 3 + 3];
                    row.copy_from_slice(&[
                        (cell.x - me.x) as f32,
                        (cell.y - me.y) as f32,
                        u as f32,
                    ]);
                    m[FIRST_CANDIDATE + q] = 1;
                }
            }
            (
                arrays::cube(py, windows, [n, c, c]),
                arrays::cube(py, mates, [n, n, 2]),
                arrays::matrix(py, ages, [n, n]),
                arrays::matrix(py, link, [n, n]),
                arrays::cube(py, cand, [n, k, 3]),
                arrays::matrix(py, mask, [n, k + FIRST_CANDIDATE]),
                t,
            )
        })
    }

    /// Coverage after the last step: `[global, shared, robot 0, …, robot N-1]`, fractions
    /// of the explorable cells (the rewards are their increments).
    fn coverage<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.with(|s| PyArray1::from_vec(py, s.coverage.clone()))
    }

    /// The robots' cells, N x 2 int32 `(x, y)`.
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        self.with(|s| arrays::cells(py, s.trial().robots().iter().map(|r| r.pos)))
    }

    /// Robot `i`'s whole belief, H x W uint8.
    fn belief<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyArray2<u8>>> {
        self.with(|s| match s.trial().robots().get(i) {
            Some(r) => Ok(arrays::belief(py, &r.belief)),
            None => Err(pyo3::exceptions::PyIndexError::new_err(format!("robot {i}"))),
        })
    }

    /// Cells known free to some robot, as an H x W bool array (for rendering).
    fn known_free<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<bool>> {
        self.with(|s| {
            let robots = s.trial().robots();
            let g = *robots[0].belief.geometry();
            let flat: Vec<bool> = (0..g.len())
                .map(|i| robots.iter().any(|r| r.belief.at(i) == Belief::Free))
                .collect();
            arrays::matrix(py, flat, [g.height() as usize, g.width() as usize])
        })
    }

    /// The true map, H x W uint8 (1 free, 2 occupied).
    fn truth<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<u8>> {
        self.with(|s| arrays::truth(py, &s.map.truth))
    }

    /// The trial's summary row so far (the `summary.csv` columns).
    fn result<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.with(|s| result_dict(py, s.trial()))
    }
}
