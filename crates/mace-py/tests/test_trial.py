"""``mace.Trial`` is the trial ``mace run`` runs; maps load from every format."""

from __future__ import annotations

import numpy as np
import pytest

import mace

TIMING = ("planner_s", "wall_s")


def without_timing(row: dict) -> dict:
    return {k: v for k, v in row.items() if k not in TIMING}


@pytest.fixture(scope="module")
def summary():
    return mace.run(maps=["tunnels"], strategies="paper", seeds=2, set=["max_steps=600"])


@pytest.mark.parametrize("strategy", ["mace", "rendezvous", "opportunistic"])
def test_stepping_gives_the_run_row(summary, strategy):
    for seed in (0, 1):
        trial = mace.Trial("tunnels", strategy, seed, set=["max_steps=600"])
        while not trial.done:
            trial.step(37)
        row = summary[(summary.strategy == strategy) & (summary.seed == seed)].iloc[0]
        expected = {k: row[k].item() if hasattr(row[k], "item") else row[k] for k in row.index}
        assert without_timing(trial.result()) == without_timing(expected)


def test_the_state_of_a_trial():
    trial = mace.Trial("maze", "opportunistic", seed=3)
    assert (trial.t, trial.done, trial.team_size) == (0, False, 3)
    assert trial.map == "maze" and trial.strategy == "opportunistic"
    before = trial.coverage()
    assert trial.step(25) is False
    assert trial.t == 25
    pos = trial.positions()
    assert pos.shape == (3, 2) and pos.dtype == np.int32
    links = trial.links()
    assert links.shape == (3, 3) and links.dtype == np.bool_
    assert (links == links.T).all() and not links.diagonal().any()
    belief = trial.belief(1)
    assert belief.shape == (250, 250) and belief.dtype == np.uint8
    assert set(np.unique(belief)) <= {0, 1, 2}
    x, y = pos[1]
    assert belief[y, x] == 1, "a robot stands on a cell it knows free"
    truth = mace.load_map("maze").grid()
    known = belief > 0
    assert (belief[known] == truth[known]).all(), "what a robot knows is true"
    glob, shared = trial.coverage()
    assert 0 < shared <= glob <= 1 and glob > before[0]
    with pytest.raises(IndexError):
        trial.belief(3)
    row = trial.run()
    assert trial.done and row["finished"] and row["steps"] == trial.t
    assert trial.step() is True, "stepping an ended trial does nothing"


def test_bad_trials():
    with pytest.raises(mace.BadInput, match="unknown strategy"):
        mace.Trial("maze", "greedy", 0)
    with pytest.raises(mace.BadInput, match="unknown map"):
        mace.Trial("mazee", "mace", 0)
    with pytest.raises(mace.BadInput):
        mace.Trial("maze", "mace", 0, set=["lidar_range_m=-1"])
    with pytest.raises(mace.BadInput):
        mace.Trial("maze", "mace", -1)


def test_shipped_maps():
    assert mace.maps() == ["maze", "tunnels", "tunnels_modified", "urban"]
    m = mace.load_map("urban")
    assert (m.name, m.spec) == ("urban", "urban")
    grid = m.grid()
    assert grid.shape == (m.height, m.width) and set(np.unique(grid)) == {1, 2}
    assert m.free_cells() == int((grid == 1).sum())
    table = mace.maps_table()
    assert list(table["name"]) == mace.maps()


def test_public_maps_in_every_format(shared):
    movingai = mace.load_map(shared / "maps" / "movingai" / "maze-32-32-2.map")
    assert (movingai.width, movingai.height, movingai.name) == (32, 32, "maze-32-32-2")
    ros = mace.load_map(shared / "maps" / "ros" / "tb3_sandbox.yaml")
    assert ros.resolution_m == pytest.approx(0.05)
    assert ros.grid().shape == (ros.height, ros.width)
    trial = mace.Trial(shared / "maps" / "movingai" / "maze-32-32-2.map", "mace", 0)
    assert trial.run()["map"] == "maze-32-32-2"
