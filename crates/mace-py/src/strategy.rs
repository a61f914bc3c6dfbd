//! Strategies written in Python: an object with `plan(view, robot)` (and optionally
//! `on_contact(view, group)`) registered as a strategy of the engine, so `mace run`'s
//! trials, `mace.Trial` and every report treat it like a built-in one.
//!
//! The object's hooks run inside the step loop: at the planning phase, for each robot
//! without a target, `plan` gets a [`PyView`] (a read-only snapshot of what the strategy
//! may see) and returns a cell or `None`. An exception in a hook stops the trial: the step
//! unwinds and the exception is raised again from `Trial.step` or `mace.run`.

use crate::arrays;
use mace_core::grid::{Cell, GridGeometry};
use mace_sim::DynamicBuild;
use mace_sim::robot::TargetKind;
use mace_sim::{Contact, Route, SimConfig, Strategy, StrategyHooks, TrialView};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyList;
use std::sync::{Arc, Mutex};

/// Marks the panics that carry a Python exception out of a step, so the panic hook stays
/// quiet about them (the exception itself is raised in Python).
const PANIC_MARK: &str = "a Python strategy raised: ";

/// The first exception a hook raised (on any worker thread) until the caller raises it
/// again.
static RAISED: Mutex<Option<PyErr>> = Mutex::new(None);

fn raised() -> std::sync::MutexGuard<'static, Option<PyErr>> {
    RAISED.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Keeps `err` for the caller and unwinds the step.
fn fail(err: PyErr) -> ! {
    let text = err.to_string();
    raised().get_or_insert(err);
    std::panic::panic_any(format!("{PANIC_MARK}{text}"))
}

/// The exception to raise for a step (or run) that unwound with `why`: the strategy's own
/// exception when one raised, else `mace.Error(why)`.
pub(crate) fn take_error(py: Python<'_>, why: String) -> PyErr {
    raised().take().unwrap_or_else(|| {
        crate::raise(py, "Error", why.trim_start_matches(PANIC_MARK).to_string())
    })
}

/// The text of a panic payload.
pub(crate) fn panic_message(panic: &Box<dyn std::any::Any + Send>) -> String {
    panic
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_string()))
        .unwrap_or_else(|| "the trial panicked".to_string())
}

/// Installs (once) a panic hook that says nothing for [`PANIC_MARK`] panics and leaves the
/// others to the previous hook.
pub(crate) fn quiet_python_panics() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let ours =
                info.payload().downcast_ref::<String>().is_some_and(|s| s.starts_with(PANIC_MARK));
            if !ours {
                previous(info);
            }
        }));
    });
}

/// What a Python strategy sees when it decides: a snapshot of the trial at that moment,
/// as robot `robot` knows it (its belief and frontiers) plus what the radios say (links)
/// and where the robots are.
#[pyclass(module = "mace", name = "View", frozen)]
#[derive(Debug)]
pub struct PyView {
    /// The current step (0 during the first).
    #[pyo3(get)]
    step: u64,
    /// The robot deciding (in `on_contact`, the subteam's first robot).
    #[pyo3(get)]
    robot: usize,
    /// Robots in the team.
    #[pyo3(get)]
    team_size: usize,
    /// Distance a robot drives per step, cells.
    #[pyo3(get)]
    speed_cells: f64,
    geometry: GridGeometry,
    positions: Vec<Cell>,
    links: Vec<bool>,
    belief: Vec<u8>,
    frontiers: Vec<(Cell, f64)>,
}

impl PyView {
    fn snapshot(view: &TrialView<'_, '_>, robot: usize, frontiers: Vec<(Cell, f64)>) -> Self {
        let robots = view.robots();
        let n = robots.len();
        let links = view.links();
        Self {
            step: view.step(),
            robot,
            team_size: n,
            speed_cells: view.speed_cells(),
            geometry: view.geometry(),
            positions: robots.iter().map(|r| r.pos).collect(),
            links: (0..n * n).map(|k| k / n != k % n && links.linked(k / n, k % n)).collect(),
            belief: robots[robot].belief.cells().iter().map(|&b| arrays::belief_code(b)).collect(),
            frontiers,
        }
    }
}

#[pymethods]
impl PyView {
    /// Columns of the map.
    #[getter]
    fn width(&self) -> u32 {
        self.geometry.width()
    }

    /// Rows of the map.
    #[getter]
    fn height(&self) -> u32 {
        self.geometry.height()
    }

    /// Cell size, metres.
    #[getter]
    fn resolution_m(&self) -> f64 {
        self.geometry.resolution_m()
    }

    /// The deciding robot's cell `(x, y)`.
    #[getter]
    fn position(&self) -> (i32, i32) {
        let c = self.positions[self.robot];
        (c.x, c.y)
    }

    /// Every robot's cell, N x 2 int32 `(x, y)` (the true positions, as the engine's own
    /// strategies see them; `links()` says which teammates the robot hears now).
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        arrays::cells(py, self.positions.iter().copied())
    }

    /// This step's links, N x N bool.
    fn links<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<bool>> {
        let n = self.team_size;
        arrays::square_bool(py, n, |a, b| self.links[a * n + b])
    }

    /// The deciding robot's belief, H x W uint8: 0 unknown, 1 free, 2 occupied.
    fn belief<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<u8>> {
        let g = &self.geometry;
        arrays::matrix(py, self.belief.clone(), [g.height() as usize, g.width() as usize])
    }

    /// The robot's reachable frontier cells (one per frontier group), M x 2 int32 `(x, y)`,
    /// best first by the default frontier utility `U_front` (empty in `on_contact`).
    fn frontiers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        arrays::cells(py, self.frontiers.iter().map(|f| f.0))
    }

    /// `U_front` of each of `frontiers()`, float64, descending.
    fn utilities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.frontiers.iter().map(|f| f.1).collect())
    }

    /// What default exploration would choose: the frontier cell of highest `U_front`, or
    /// `None` when the robot knows no reachable frontier.
    #[getter]
    fn default_target(&self) -> Option<(i32, i32)> {
        self.frontiers.first().map(|f| (f.0.x, f.0.y))
    }

    fn __repr__(&self) -> String {
        format!(
            "View(step={}, robot={}, team_size={}, {} frontiers)",
            self.step,
            self.robot,
            self.team_size,
            self.frontiers.len()
        )
    }
}

/// The hooks of one trial of a Python strategy: its own copy of the object.
struct PyHooks {
    obj: Py<PyAny>,
    has_on_contact: bool,
}

impl PyHooks {
    /// `plan`'s answer as a cell, checked against the map.
    fn target_cell(
        py: Python<'_>,
        answer: &Bound<'_, PyAny>,
        g: &GridGeometry,
        robot: usize,
    ) -> PyResult<Option<Cell>> {
        if answer.is_none() {
            return Ok(None);
        }
        let xy: Vec<i64> = answer.extract().map_err(|_| {
            crate::bad_input(
                py,
                format!("robot {robot}: plan must return a cell (x, y) or None, got {answer}"),
            )
        })?;
        let cell = match xy.as_slice() {
            [x, y] => {
                i32::try_from(*x).ok().zip(i32::try_from(*y).ok()).map(|(x, y)| Cell::new(x, y))
            }
            _ => None,
        };
        match cell {
            Some(c) if g.contains(c) => Ok(Some(c)),
            _ => Err(crate::bad_input(
                py,
                format!(
                    "robot {robot}: plan returned {answer}, not a cell (x, y) of the {} x {} map",
                    g.width(),
                    g.height()
                ),
            )),
        }
    }
}

impl StrategyHooks for PyHooks {
    fn plan(&mut self, view: &mut TrialView<'_, '_>, robot: usize) -> Option<Route> {
        let geom = view.geometry();
        let mut ranked = Vec::new();
        view.rank_frontiers(robot, &mut ranked);
        let snapshot = PyView::snapshot(view, robot, ranked);
        let cell = Python::attach(|py| {
            let answer = self.obj.bind(py).call_method1("plan", (snapshot, robot));
            match answer.and_then(|a| Self::target_cell(py, &a, &geom, robot)) {
                Ok(cell) => cell,
                Err(e) => fail(e),
            }
        })?;
        let idx = geom.idx(cell);
        if view.robots()[robot].frontiers.is_frontier(idx) {
            view.frontier_route(robot, cell)
        } else {
            view.route_to(robot, cell, TargetKind::Point)
        }
    }

    fn on_contact(&mut self, view: &mut TrialView<'_, '_>, group: &[usize], _contact: Contact) {
        if !self.has_on_contact {
            return;
        }
        let snapshot = PyView::snapshot(view, group[0], Vec::new());
        Python::attach(|py| {
            let members = PyList::new(py, group).expect("a list of ints");
            if let Err(e) = self.obj.bind(py).call_method1("on_contact", (snapshot, members)) {
                fail(e);
            }
        });
    }
}

/// Registers a Python strategy under `name`: `factory()` makes the object of each trial
/// (the package passes a deep copy of the user's object, so trials share no state).
/// Registering a name again replaces its factory. Returns the name.
#[pyfunction]
pub(crate) fn register_strategy(
    py: Python<'_>,
    name: &str,
    label: &str,
    description: &str,
    factory: Py<PyAny>,
) -> PyResult<String> {
    quiet_python_panics();
    let build: DynamicBuild = Arc::new(move |_: &SimConfig, _: &GridGeometry| {
        Python::attach(|py| {
            let made = factory.bind(py).call0().and_then(|obj| {
                if !obj.hasattr("plan")? {
                    return Err(crate::bad_input(
                        py,
                        format!("{obj}: a strategy needs a plan(view, robot) method"),
                    ));
                }
                let has_on_contact = obj.hasattr("on_contact")?;
                Ok(PyHooks { obj: obj.unbind(), has_on_contact })
            });
            match made {
                Ok(hooks) => Box::new(hooks) as Box<dyn StrategyHooks>,
                Err(e) => fail(e),
            }
        })
    });
    Strategy::register_dynamic(name, label, description, build)
        .map_err(|e| crate::bad_input(py, e.to_string()))?;
    Ok(name.to_string())
}
