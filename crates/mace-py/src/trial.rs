//! `mace.Trial`: one trial of the engine, stepped from Python. The trial is the
//! `mace_sim::Trial` that `mace run` runs for the same map, strategy, seed and config: the
//! map and its config are resolved by the command line's loaders, the start cell drawn the
//! same way, so stepping it to the end gives the row `mace run` writes.

use crate::{arrays, strategy, to_py_err};
use mace_cli::commands::run::{self, PlanMap, csv_out};
use mace_cli::configload;
use mace_core::TruthGrid;
use mace_core::grid::Cell;
use mace_sim::{SimConfig, Strategy, StrategyHooks, Trial};
use numpy::PyArray2;
use pyo3::exceptions::PyIndexError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Mutex;

/// What a trial borrows: the map, its config, and how outputs name the map.
pub(crate) struct Owner {
    pub(crate) name: String,
    pub(crate) truth: TruthGrid,
    pub(crate) config: SimConfig,
}

self_cell::self_cell!(
    /// A trial together with the map and config it borrows.
    pub(crate) struct TrialCell {
        owner: Owner,
        #[covariant]
        dependent: Trial,
    }
);

/// The map `spec` as `mace run` prepares it, with the config `mace run --config config
/// --set …` would give it.
pub(crate) fn plan_map(
    py: Python<'_>,
    spec: &str,
    config: Option<PathBuf>,
    sets: Vec<String>,
) -> PyResult<PlanMap> {
    let overrides = configload::Overrides { file: config, sets };
    let mut maps = py
        .detach(|| run::load_maps(&[spec.to_string()], |m| configload::resolve_with(m, &overrides)))
        .map_err(|e| to_py_err(py, &e))?;
    Ok(maps.remove(0))
}

/// A trial of `strategy` on `map` (as [`plan_map`] prepares it) for `seed`, with the hooks
/// `hooks` makes (the strategy's own when `None`).
pub(crate) fn new_trial(
    py: Python<'_>,
    map: PlanMap,
    strategy: Strategy,
    seed: u64,
    hooks: Option<Box<dyn StrategyHooks>>,
) -> PyResult<TrialCell> {
    let start =
        mace_sim::trial::start_cell_in(&map.truth, &map.component, seed).ok_or_else(|| {
            crate::bad_input(py, format!("map `{}` has no free cell", map.entry.name))
        })?;
    let owner = Owner { name: map.entry.name, truth: map.truth, config: map.entry.config };
    TrialCell::try_new(owner, |o| match hooks {
        None => Trial::new(&o.name, &o.truth, start, &o.config, strategy, seed),
        Some(h) => Trial::with_hooks(&o.name, &o.truth, start, &o.config, strategy, seed, h),
    })
    .map_err(|e| crate::bad_input(py, format!("{}: {e}", strategy.name())))
}

/// Steps `trial` once, turning a strategy's Python exception (raised inside a hook, which
/// unwinds the step) into that exception.
pub(crate) fn step_once(trial: &mut Trial<'_>) -> Result<(), String> {
    let stepped = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| trial.step(&mut ())));
    stepped.map_err(|panic| strategy::panic_message(&panic))
}

/// The summary row of a trial as a dict, with the values `pandas.read_csv` reads from
/// `summary.csv` (the same text, parsed the same way).
pub(crate) fn result_dict<'py>(py: Python<'py>, trial: &Trial<'_>) -> PyResult<Bound<'py, PyDict>> {
    let row = csv_out::TrialRow::from_result(&trial.result());
    let d = PyDict::new(py);
    for (name, text) in csv_out::SUMMARY_HEADER.iter().zip(row.to_record()) {
        match *name {
            "map" | "strategy" | "distance_m" => d.set_item(name, text)?,
            "finished" => d.set_item(name, text == "true")?,
            "shared_coverage" | "global_coverage" | "planner_s" | "wall_s" => {
                d.set_item(name, text.parse::<f64>().unwrap_or(f64::NAN))?
            }
            _ => d.set_item(name, text.parse::<i64>().unwrap_or_default())?,
        }
    }
    Ok(d)
}

/// One trial, stepped from Python: `mace.Trial(map, strategy, seed, config=None, set=None)`.
#[pyclass(module = "mace", name = "Trial", subclass)]
pub struct PyTrial {
    inner: Mutex<State>,
}

impl std::fmt::Debug for PyTrial {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Trial")
    }
}

struct State {
    cell: TrialCell,
    /// Set when a step raised: the trial cannot go on.
    broken: Option<String>,
}

impl PyTrial {
    fn with<R>(&self, f: impl FnOnce(&mut State) -> R) -> R {
        let mut state = self.inner.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        f(&mut state)
    }

    fn read<R>(&self, f: impl FnOnce(&Trial<'_>) -> R) -> R {
        self.with(|s| f(s.cell.borrow_dependent()))
    }
}

#[pymethods]
impl PyTrial {
    /// A trial of the registered strategy `strategy` on `map` (a shipped name or a file) for
    /// `seed`, with the config `mace run --config config --set …` gives the map.
    #[new]
    #[pyo3(signature = (map, strategy, seed=0, config=None, set=Vec::new()))]
    fn new(
        py: Python<'_>,
        map: &str,
        strategy: &str,
        seed: u64,
        config: Option<PathBuf>,
        set: Vec<String>,
    ) -> PyResult<Self> {
        let strategy: Strategy = strategy
            .parse()
            .map_err(|e: mace_sim::UnknownStrategy| crate::bad_input(py, e.to_string()))?;
        let map = plan_map(py, map, config, set)?;
        let cell = new_trial(py, map, strategy, seed, None)?;
        Ok(Self { inner: Mutex::new(State { cell, broken: None }) })
    }

    /// Takes up to `n` steps of the whole team (fewer when the trial ends); returns whether
    /// it has ended.
    #[pyo3(signature = (n=1))]
    fn step(&self, py: Python<'_>, n: u64) -> PyResult<bool> {
        let outcome = py.detach(|| {
            self.with(|s| {
                if let Some(why) = &s.broken {
                    return Err(why.clone());
                }
                let why: Result<bool, String> = s.cell.with_dependent_mut(|_, trial| {
                    for _ in 0..n {
                        if trial.is_over() {
                            break;
                        }
                        step_once(trial)?;
                    }
                    Ok(trial.is_over())
                });
                if let Err(w) = &why {
                    s.broken = Some(w.clone());
                }
                why
            })
        });
        outcome.map_err(|why| strategy::take_error(py, why))
    }

    /// Steps to the end and returns the summary row (`result()`).
    fn run<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.step(py, u64::MAX)?;
        self.result(py)
    }

    /// Whether the trial has ended (coverage target reached, or `max_steps` taken).
    #[getter]
    fn done(&self) -> bool {
        self.read(|t| t.is_over())
    }

    /// Steps taken so far.
    #[getter]
    fn t(&self) -> u64 {
        self.read(|t| t.step_count())
    }

    /// Robots in the team.
    #[getter]
    fn team_size(&self) -> usize {
        self.read(|t| t.robots().len())
    }

    /// The strategy's name.
    #[getter]
    fn strategy(&self) -> &'static str {
        self.read(|t| t.strategy().name())
    }

    /// The map's name in outputs.
    #[getter]
    fn map(&self) -> String {
        self.with(|s| s.cell.borrow_owner().name.clone())
    }

    /// The team's start cell `(x, y)`.
    #[getter]
    fn start(&self) -> (i32, i32) {
        self.read(|t| (t.start().x, t.start().y))
    }

    /// The robots' cells, an N x 2 int32 array of `(x, y)` = (column, row).
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        let cells: Vec<Cell> = self.read(|t| t.robots().iter().map(|r| r.pos).collect());
        arrays::cells(py, cells.into_iter())
    }

    /// This step's links, an N x N bool array (`links()[a, b]`: a and b in communication;
    /// the diagonal is false).
    fn links<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<bool>> {
        self.read(|t| {
            let l = t.links();
            arrays::square_bool(py, t.robots().len(), |a, b| a != b && l.linked(a, b))
        })
    }

    /// Robot `i`'s belief, an H x W uint8 array: 0 unknown, 1 free, 2 occupied.
    fn belief<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyArray2<u8>>> {
        let n = self.team_size();
        if i >= n {
            return Err(PyIndexError::new_err(format!("robot {i}: the team has {n} robots")));
        }
        Ok(self.read(|t| arrays::belief(py, &t.robots()[i].belief)))
    }

    /// Coverage now, as `(global, shared)` fractions of the explorable cells: known to some
    /// robot, known to every robot (the trial ends when shared coverage reaches its target).
    fn coverage(&self) -> (f64, f64) {
        self.read(|t| (t.coverage().global(), t.coverage().shared()))
    }

    /// The summary row so far (the `summary.csv` columns), as a dict.
    fn result<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.read(|t| result_dict(py, t))
    }

    fn __repr__(&self) -> String {
        self.read(|t| format!("{t:?}"))
    }
}
