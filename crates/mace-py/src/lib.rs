//! `mace._native`: the engine as a Python extension module. The Python package `mace`
//! (`python/mace/`) wraps it; nothing here simulates anything itself. Runs go through the
//! command line's own `mace run` (`mace_cli::commands::run::run_with`), maps and configs
//! through its loaders, trials are `mace_sim::Trial`s, so a result from Python is the result
//! the command line gives for the same arguments.
//!
//! | module        | what                                                            |
//! |---------------|-----------------------------------------------------------------|
//! | this file     | the module, errors, `maps`, `load_map`, `run`                   |
//! | `trial.rs`    | `Trial`: one trial stepped from Python                          |
//! | `strategy.rs` | strategies written in Python, run inside the engine             |
//! | `env.rs`      | `EnvCore`, the engine side of `mace.ExplorationEnv`             |
//! | `arrays.rs`   | grids and cells as numpy arrays                                 |

mod arrays;
mod env;
mod strategy;
mod trial;

use mace_cli::commands::run::{self as cli_run, Caller, manifest::LogDetail};
use mace_cli::{configload, mapload, shipped};
use numpy::PyArray2;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::path::PathBuf;

/// The Python exception for a failure of the engine or the command line: `mace.BadInput`
/// (a `ValueError`) for bad input, with the command line's one-line message, `mace.Error`
/// otherwise.
pub(crate) fn to_py_err(py: Python<'_>, err: &anyhow::Error) -> PyErr {
    let class = if mace_cli::error::is_bad_input(err) { "BadInput" } else { "Error" };
    raise(py, class, mace_cli::error::one_line(err))
}

/// An exception of class `class` (`Error` or `BadInput`, defined in `mace/_errors.py`)
/// carrying `message`.
pub(crate) fn raise(py: Python<'_>, class: &str, message: String) -> PyErr {
    match py.import("mace._errors").and_then(|m| m.getattr(class)) {
        Ok(cls) => PyErr::from_type(cls.cast_into().expect("an exception class"), message),
        Err(e) => e,
    }
}

/// Bad input, raised as `mace.BadInput`.
pub(crate) fn bad_input(py: Python<'_>, message: impl Into<String>) -> PyErr {
    raise(py, "BadInput", message.into())
}

/// A map loaded from a shipped name or a file, with what `mace run` would use for it.
#[pyclass(module = "mace", name = "Map", frozen)]
#[derive(Debug)]
pub struct PyMap {
    /// How it was named (a shipped name or a path): what `mace run --map` takes.
    #[pyo3(get)]
    spec: String,
    /// Its name in outputs (the shipped name or the file stem).
    #[pyo3(get)]
    name: String,
    /// Where it came from.
    #[pyo3(get)]
    source: String,
    /// Columns.
    #[pyo3(get)]
    width: u32,
    /// Rows.
    #[pyo3(get)]
    height: u32,
    /// Cell size, metres.
    #[pyo3(get)]
    resolution_m: f64,
    truth: mace_core::TruthGrid,
}

#[pymethods]
impl PyMap {
    /// The true map as an H x W `numpy.uint8` array (row 0 the top row): 1 free,
    /// 2 occupied (the codes `Trial.belief` uses; 0, unknown, does not occur).
    fn grid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<u8>> {
        arrays::truth(py, &self.truth)
    }

    /// Cells that are free.
    fn free_cells(&self) -> usize {
        self.truth.free_count()
    }

    fn __repr__(&self) -> String {
        format!(
            "Map({:?}, {} x {} cells of {} m, from {})",
            self.name, self.width, self.height, self.resolution_m, self.source
        )
    }
}

/// Reads a map: a shipped name (`mace.maps()`) or a file of any format the command line
/// reads (MovingAI `.map`, ROS map_server `.yaml` with its image, ASCII `.txt`).
#[pyfunction]
fn load_map(py: Python<'_>, spec: &str) -> PyResult<PyMap> {
    let loaded = py.detach(|| mapload::load(spec)).map_err(|e| to_py_err(py, &e))?;
    let g = *loaded.truth.geometry();
    Ok(PyMap {
        spec: spec.to_string(),
        name: loaded.name.clone(),
        source: loaded.source.describe(),
        width: g.width(),
        height: g.height(),
        resolution_m: g.resolution_m(),
        truth: loaded.truth,
    })
}

/// The shipped maps, as `mace maps` lists them: one dict per map (`name`, `width`,
/// `height`, `resolution_m`, `description`, and `config`, the config it comes with).
#[pyfunction]
fn shipped_maps(py: Python<'_>) -> PyResult<Vec<Bound<'_, pyo3::types::PyDict>>> {
    use pyo3::types::PyDictMethods as _;
    let mut out = Vec::new();
    for m in shipped::SHIPPED {
        let truth = m.parse().map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        let g = truth.geometry();
        let d = pyo3::types::PyDict::new(py);
        d.set_item("name", m.name)?;
        d.set_item("width", g.width())?;
        d.set_item("height", g.height())?;
        d.set_item("resolution_m", g.resolution_m())?;
        d.set_item("description", m.description)?;
        let config = configload::SHIPPED_CONFIGS.iter().find(|(n, _)| *n == m.name);
        d.set_item("config", config.map(|(n, _)| format!("configs/{n}.yaml")))?;
        out.push(d);
    }
    Ok(out)
}

/// `mace run` in this process: the arguments as the command line takes them, the run
/// directory written to `out` (which must be absent or empty), progress on stderr. Returns
/// the finish tables `mace run` prints. Python objects given as strategies must be
/// registered first (`register_strategy`).
#[pyfunction]
#[pyo3(signature = (maps, strategies, seeds, seed_base, out, config=None, sets=Vec::new(), threads=None, log="none", cell_size=None, exact=false))]
#[allow(clippy::too_many_arguments)]
fn run(
    py: Python<'_>,
    maps: Vec<String>,
    strategies: Option<String>,
    seeds: u64,
    seed_base: u64,
    out: PathBuf,
    config: Option<PathBuf>,
    sets: Vec<String>,
    threads: Option<usize>,
    log: &str,
    cell_size: Option<f64>,
    exact: bool,
) -> PyResult<String> {
    use clap::ValueEnum as _;
    let log = LogDetail::from_str(log, true)
        .map_err(|_| bad_input(py, format!("log: `{log}` is not one of none, summary, full")))?;
    let args = cli_run::Args {
        map: maps,
        seeds: Some(seeds),
        strategy: strategies,
        config,
        set: sets,
        cell_size,
        exact,
        out: Some(out),
        threads,
        seed_base: Some(seed_base),
        log: Some(log),
        shard: None,
        resume: false,
    };
    let caller = Caller { command: equivalent_command(&args), handle_interrupts: false };
    let mut tables = Vec::new();
    let ran = py.detach(|| {
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            cli_run::run_with(&args, &mut tables, &caller)
        }))
    });
    match ran {
        Ok(outcome) => outcome.map_err(|e| to_py_err(py, &e))?,
        Err(panic) => return Err(strategy::take_error(py, strategy::panic_message(&panic))),
    };
    Ok(String::from_utf8_lossy(&tables).into_owned())
}

/// The `mace run` command line that gives the same run as `args` (recorded in `run.yaml`).
fn equivalent_command(args: &cli_run::Args) -> String {
    let mut words = vec!["mace run".to_string(), format!("--map {}", args.map.join(","))];
    if let Some(s) = &args.strategy {
        words.push(format!("--strategy {s}"));
    }
    if let Some(n) = args.seeds {
        words.push(format!("--seeds {n}"));
    }
    if let Some(b) = args.seed_base {
        words.push(format!("--seed-base {b}"));
    }
    if let Some(c) = &args.config {
        words.push(format!("--config {}", c.display()));
    }
    for s in &args.set {
        words.push(format!("--set {s}"));
    }
    if let Some(c) = args.cell_size {
        words.push(format!("--cell-size {c}"));
    }
    if args.exact {
        words.push("--exact".to_string());
    }
    if let Some(l) = args.log {
        words.push(format!("--log {}", format!("{l:?}").to_lowercase()));
    }
    if let Some(o) = &args.out {
        words.push(format!("--out {}", o.display()));
    }
    words.join(" ") + " (from Python)"
}

/// The names `mace run --strategy` takes: every registered strategy, in report order.
#[pyfunction]
fn strategy_names() -> Vec<&'static str> {
    mace_sim::Strategy::registered().iter().map(|s| s.name()).collect()
}

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<PyMap>()?;
    m.add_class::<trial::PyTrial>()?;
    m.add_class::<strategy::PyView>()?;
    m.add_class::<env::EnvCore>()?;
    m.add_function(wrap_pyfunction!(load_map, m)?)?;
    m.add_function(wrap_pyfunction!(shipped_maps, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(strategy_names, m)?)?;
    m.add_function(wrap_pyfunction!(strategy::register_strategy, m)?)?;
    Ok(())
}
