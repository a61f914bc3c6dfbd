"""mace: multi-robot exploration under intermittent communication, from Python.

The engine is the same one the ``mace`` command runs (a Rust extension, ``mace._native``):

* :func:`run` runs maps x strategies x seeds like ``mace run`` and returns ``summary.csv``
  as a :class:`pandas.DataFrame`;
* :class:`Trial` steps one trial and shows its robots, links, beliefs and coverage;
* :class:`ExplorationEnv` is a PettingZoo ``ParallelEnv`` whose agents choose targets;
* :class:`Strategy` subclasses (any object with ``plan(view, robot)``) run inside the engine
  as strategies.

See ``docs/python.md``.
"""

from __future__ import annotations

import copy
import os
import re
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Any, Iterable, Sequence

import pandas as pd

from . import _native
from ._errors import BadInput, Error
from ._native import Map, View

__version__ = _native.__version__

__all__ = [
    "BadInput",
    "Error",
    "ExplorationEnv",
    "Map",
    "Strategy",
    "Trial",
    "View",
    "load_map",
    "maps",
    "run",
    "strategies",
]


def maps() -> list[str]:
    """The names of the shipped maps, as ``mace maps`` lists them."""
    return [m["name"] for m in _native.shipped_maps()]


def maps_table() -> pd.DataFrame:
    """The shipped maps with their size, resolution, description and config."""
    return pd.DataFrame(_native.shipped_maps())


def load_map(path: str | os.PathLike[str]) -> Map:
    """Reads a map: a shipped name, or a file in any format ``mace run --map`` reads
    (MovingAI ``.map``, ROS map_server ``.yaml`` with its image, ASCII ``.txt``).

    Raises :class:`BadInput` with the command line's message when it cannot.
    """
    return _native.load_map(os.fspath(path))


def strategies() -> list[str]:
    """Every strategy name ``run`` and ``Trial`` take now (built-in ones first, then the
    Python strategies registered so far)."""
    return list(_native.strategy_names())


class Strategy:
    """Base class for a strategy written in Python (any object with a ``plan`` method will
    do; this one documents the interface and plans like default exploration).

    ``plan(view, robot)`` is called at the planning phase of a step for each robot that has
    no target; it returns the cell ``(x, y)`` to drive to, or ``None`` to stand still this
    step. A frontier cell is followed like default exploration's targets (and claimed in
    the robot's plan, which teammates see); any other cell is driven to until reached.
    ``on_contact(view, group)``, when defined, is called after robots ``group`` exchanged
    maps and plans. Each trial works on its own deep copy of the object.

    ``name`` (lower case, digits, ``-``, ``_``) names it in results; by default the class
    name in kebab case (``MyStrategy`` -> ``my-strategy``).
    """

    name: str | None = None
    label: str | None = None

    def plan(self, view: View, robot: int) -> tuple[int, int] | None:
        return view.default_target


def _kebab(name: str) -> str:
    return re.sub(r"(?<!^)(?=[A-Z])", "-", name).lower()


def _strategy_name(s: Any) -> str:
    """The registered name of ``s``: a name as given, or a Python strategy (an object with
    ``plan``, or a class of such objects) registered under its name."""
    if isinstance(s, str):
        return s
    cls = s if isinstance(s, type) else type(s)
    if not callable(getattr(cls, "plan", None)):
        raise BadInput(f"strategy {s!r}: give a name or an object with a plan(view, robot) method")
    name = getattr(s, "name", None) or _kebab(cls.__name__)
    label = getattr(s, "label", None) or cls.__name__
    doc = (cls.__doc__ or "").strip().splitlines()
    description = doc[0] if doc else "a strategy written in Python"
    factory = s if isinstance(s, type) else (lambda obj=s: copy.deepcopy(obj))
    return _native.register_strategy(name, label, description, factory)


def _strategy_list(strategies: Any) -> str | None:
    if strategies is None:
        return None
    if isinstance(strategies, str) or not isinstance(strategies, Iterable):
        strategies = [strategies]
    names = [_strategy_name(s) for s in strategies]
    if not names:
        raise BadInput("strategies: empty list (give names, 'all', 'paper' or 'bounds')")
    return ",".join(names)


def _map_spec(m: Any) -> str:
    if isinstance(m, Map):
        return m.spec
    if isinstance(m, (str, os.PathLike)):
        return os.fspath(m)
    raise BadInput(f"map {m!r}: give a shipped name, a path or a mace.Map")


def _whole(name: str, value: Any, least: int = 0) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise BadInput(f"{name}: {value!r} is not a whole number")
    if value < least:
        raise BadInput(f"{name} must be at least {least}")
    return value


def _sets(set: Any) -> list[str]:
    if set is None:
        return []
    if isinstance(set, str):
        return [set]
    if isinstance(set, dict):
        return [f"{k}={v}" for k, v in set.items()]
    return [str(s) for s in set]


def run(
    maps: str | os.PathLike[str] | Map | Sequence[str | os.PathLike[str] | Map] = ("maze",),
    strategies: Any = None,
    seeds: int = 20,
    seed_base: int = 0,
    config: str | os.PathLike[str] | None = None,
    set: Any = None,
    threads: int | None = None,
    *,
    out: str | os.PathLike[str] | None = None,
    log: str = "none",
    cell_size: float | None = None,
    exact: bool = False,
    quiet: bool = True,
) -> pd.DataFrame:
    """Runs the trials ``mace run`` runs for the same arguments and returns its
    ``summary.csv`` (one row per trial, canonical order: map, seed, strategy).

    ``maps``: shipped names, files or :class:`Map` objects. ``strategies``: ``None`` (what
    ``mace run`` runs by default: the paper's three and the two bounds), names, the sets
    ``"all"``, ``"paper"``, ``"bounds"``, or Python strategies (see :class:`Strategy`).
    ``config``: a YAML file laid over each map's own config; ``set``: ``"key.path=value"``
    strings or a dict, laid over that (``--set``). ``threads``: worker threads (all cores by
    default; results do not depend on it). ``out``: keep the whole run directory there
    (CSVs, plots, ``run.yaml``; MCAP logs with ``log="summary"`` or ``"full"``); by default
    it is written to a temporary directory and removed. ``cell_size`` and ``exact`` are
    ``--cell-size`` and ``--exact``. ``quiet=False`` prints the finish tables ``mace run``
    prints. Progress is shown on stderr as by ``mace run``.

    Raises :class:`BadInput` with the command line's message for bad input.
    """
    if isinstance(maps, (str, os.PathLike, Map)):
        maps = [maps]
    specs = [_map_spec(m) for m in maps]
    if not specs:
        raise BadInput("maps: give at least one map")
    seeds = _whole("seeds", seeds, 1)
    seed_base = _whole("seed_base", seed_base)
    if threads is not None:
        threads = _whole("threads", threads, 1)
    names = _strategy_list(strategies)
    keep = out is not None
    run_dir = Path(out) if keep else Path(tempfile.mkdtemp(prefix="mace-run-"))
    try:
        tables = _native.run(
            specs,
            names,
            seeds,
            seed_base,
            os.fspath(run_dir),
            config=None if config is None else os.fspath(config),
            sets=_sets(set),
            threads=threads,
            log=log,
            cell_size=cell_size,
            exact=bool(exact),
        )
        summary = pd.read_csv(run_dir / "summary.csv")
    finally:
        if not keep:
            shutil.rmtree(run_dir, ignore_errors=True)
    if not quiet:
        sys.stdout.write(tables)
    summary.attrs["tables"] = tables
    if keep:
        summary.attrs["out"] = os.fspath(run_dir)
    return summary


class Trial(_native.Trial):
    """One trial, stepped from Python: ``Trial(map, strategy, seed=0, config=None,
    set=None)``.

    The same trial ``mace run`` runs for that map, strategy, seed and config: stepping it
    to the end gives the row ``mace run`` writes. ``strategy`` is a name or a Python
    strategy. Methods: ``step(n=1)``, ``run()``, ``positions()`` (N x 2 cells),
    ``links()`` (N x N bool), ``belief(i)`` (H x W uint8: 0 unknown, 1 free, 2 occupied),
    ``coverage()`` (``(global, shared)``), ``result()`` (the summary row as a dict);
    properties ``done``, ``t``, ``team_size``, ``map``, ``strategy``, ``start``.
    """

    def __new__(
        cls,
        map: str | os.PathLike[str] | Map,
        strategy: Any = "mace",
        seed: int = 0,
        config: str | os.PathLike[str] | None = None,
        set: Any = None,
    ) -> "Trial":
        return super().__new__(
            cls,
            _map_spec(map),
            _strategy_name(strategy),
            _whole("seed", seed),
            None if config is None else os.fspath(config),
            _sets(set),
        )


from .env import ExplorationEnv  # noqa: E402  (imports Trial's module-level helpers)
