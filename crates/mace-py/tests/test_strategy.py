"""Strategies written in Python run inside the engine; the guide's examples run as written."""

from __future__ import annotations

import os
import re

import numpy as np
import pytest

import mace
from conftest import REPO

TIMING = ("planner_s", "wall_s")


class Default(mace.Strategy):
    """Plans like default exploration."""


def test_the_base_class_is_default_exploration():
    for seed in (0, 1):
        mine = mace.Trial("maze", Default(), seed).run()
        opp = mace.Trial("maze", "opportunistic", seed).run()
        assert mine.pop("strategy") == "default" and opp.pop("strategy") == "opportunistic"
        for k in TIMING:
            mine.pop(k), opp.pop(k)
        assert mine == opp


class Counting:
    """Counts its plans and contacts; goes to the second-best frontier when there is one."""

    name = "counting"
    plans: list = []

    def __init__(self):
        self.calls = 0
        self.contacts = 0

    def plan(self, view, robot):
        self.calls += 1
        Counting.plans.append((view.step, robot, self.calls))
        f = view.frontiers()
        assert f.dtype == np.int32 and f.shape[1] == 2
        u = view.utilities()
        assert len(u) == len(f) and (np.diff(u) <= 0).all()
        b = view.belief()
        x, y = view.position
        assert b[y, x] == 1 and b.shape == (view.height, view.width)
        assert view.links().shape == (view.team_size, view.team_size)
        if len(f) == 0:
            return None
        return tuple(int(v) for v in f[min(1, len(f) - 1)])

    def on_contact(self, view, group):
        self.contacts += 1
        assert len(group) >= 2 and view.robot == group[0]


def test_each_trial_has_its_own_copy_and_runs_like_any_strategy():
    Counting.plans = []
    prototype = Counting()
    df = mace.run(maps=["tunnels"], strategies=[prototype], seeds=2, threads=2,
                  set={"max_steps": 500})
    assert list(df["strategy"]) == ["counting", "counting"]
    assert prototype.calls == 0, "trials work on copies"
    per_trial_restarts = [c for (_, _, c) in Counting.plans if c == 1]
    assert len(per_trial_restarts) == 2, "one fresh copy per trial"
    again = mace.Trial("tunnels", Counting(), 1, set={"max_steps": 500}).run()
    row = df[df.seed == 1].iloc[0]
    assert again["steps"] == row["steps"] and again["distance_m"] == row["distance_m"]
    assert "counting" in mace.strategies()


def test_exceptions_and_bad_answers_stop_the_trial():
    class Broken(mace.Strategy):
        name = "broken"

        def plan(self, view, robot):
            raise KeyError("no plan")

    trial = mace.Trial("maze", Broken(), 0)
    with pytest.raises(KeyError, match="no plan"):
        trial.step(3)
    with pytest.raises(mace.Error):
        trial.step()
    with pytest.raises(KeyError, match="no plan"):
        mace.run(maps=["maze"], strategies=[Broken()], seeds=2)

    class Outside(mace.Strategy):
        name = "outside"

        def plan(self, view, robot):
            return (view.width, 0)

    with pytest.raises(mace.BadInput, match="not a cell"):
        mace.Trial("maze", Outside(), 0).step()

    class Word(mace.Strategy):
        name = "word"

        def plan(self, view, robot):
            return "north"

    with pytest.raises(mace.BadInput, match="must return a cell"):
        mace.Trial("maze", Word(), 0).step()


def test_names_are_checked():
    class Opportunistic(mace.Strategy):
        pass

    with pytest.raises(mace.BadInput, match="already registered"):
        mace.Trial("maze", Opportunistic(), 0)

    class Bad(mace.Strategy):
        name = "Has Space"

    with pytest.raises(mace.BadInput, match="not a strategy name"):
        mace.Trial("maze", Bad(), 0)
    with pytest.raises(mace.BadInput, match="plan"):
        mace.run(maps=["maze"], strategies=[object()], seeds=1)


def python_blocks(path):
    text = path.read_text()
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_the_guide_runs_as_written(tmp_path, monkeypatch):
    guide = REPO / "docs" / "python.md"
    blocks = python_blocks(guide)
    assert len(blocks) >= 6, "runs, errors, trials, strategies, environment, plot"
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    for k, block in enumerate(blocks):
        exec(compile(block, f"{guide}:block{k}", "exec"), namespace)
    png = tmp_path / "coverage.png"
    assert png.is_file() and png.stat().st_size > 10_000
    assert set(namespace["curves"]) == {"opportunistic", "nearest-frontier"}
    for steps, shared in namespace["curves"].values():
        assert shared[-1] >= 0.99 and steps == sorted(steps)
