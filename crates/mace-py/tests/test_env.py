"""``mace.ExplorationEnv`` passes PettingZoo's own tests and does what its docs say."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test, parallel_seed_test

import mace

SHORT = ["max_steps=300"]


def test_pettingzoo_api():
    parallel_api_test(mace.ExplorationEnv(map="maze", set=SHORT), num_cycles=400)


def test_pettingzoo_seeding():
    parallel_seed_test(lambda: mace.ExplorationEnv(map="maze", set=["max_steps=120"]), num_cycles=120)


def test_observations_fit_the_documented_space():
    env = mace.ExplorationEnv(map="tunnels", team_size=4, seed=2, candidates=5, crop=16, set=SHORT)
    assert env.possible_agents == [f"robot_{i}" for i in range(4)]
    obs, infos = env.reset()
    space = env.observation_space("robot_0")
    assert env.action_space("robot_3").n == 7
    for agent in env.agents:
        assert space.contains(obs[agent]), agent
    o = obs["robot_1"]
    assert o["belief"].shape == (16, 16) and o["belief"][8, 8] == 1, "the robot is at the centre"
    assert (o["teammates"] == 0).all(), "the team starts together"
    assert o["action_mask"][0] == 1 and o["action_mask"][1] == 0, "everyone heard: no one to seek"
    k = int(o["action_mask"][2:].sum())
    assert k > 0 and (o["candidates"][k:] == 0).all()
    assert (np.diff(o["candidates"][:k, 2]) <= 0).all(), "best first"
    total = 0.0
    start = env.core.coverage()[1]
    while env.agents:
        actions = {a: env.action_space(a).sample(mask=obs[a]["action_mask"]) for a in env.agents}
        obs, rewards, term, trunc, infos = env.step(actions)
        total += rewards.get("robot_0", 0.0)
        for agent in obs:
            assert space.contains(obs[agent])
    assert total == pytest.approx(env.core.coverage()[1] - start), "rewards add up to shared coverage"
    row = env.core.result()
    assert row["strategy"] == "exploration-env" and row["steps"] == 300
    with pytest.raises(mace.BadInput, match="reset"):
        env.step({})


def test_keep_going_is_opportunistic():
    """Agents that always keep going give Opportunistic's trial, step for step: same start,
    same engine, and ranking the candidates changes nothing the robots do."""
    for refresh in (1, 5):
        env = mace.ExplorationEnv(map="maze", seed=4, refresh=refresh)
        env.reset()
        trial = mace.Trial("maze", "opportunistic", 4)
        while env.agents:
            env.step({a: 0 for a in env.agents})
            trial.step()
            assert (env.core.positions() == trial.positions()).all(), trial.t
        assert trial.done
        mine, opp = env.core.result(), trial.result()
        for k in ("strategy", "planner_s", "wall_s"):
            mine.pop(k), opp.pop(k)
        assert mine == opp


def test_candidate_actions_set_targets():
    env = mace.ExplorationEnv(map="maze", seed=1, set=SHORT, refresh=1)
    obs, _ = env.reset()
    last = None
    for _ in range(40):
        obs, *_ = env.step({a: 2 + int(obs[a]["action_mask"][2:].sum()) - 1 for a in env.agents})
        pos = env.core.positions()
        if last is not None:
            assert (np.abs(pos - last) <= 2).all(), "at most a step's drive"
        last = pos


def test_perfect_and_no_comm():
    perfect = mace.ExplorationEnv(map="maze", comm="perfect", set=SHORT)
    obs, _ = perfect.reset(seed=5)
    for _ in range(80):
        obs, *_ = perfect.step({a: 0 for a in perfect.agents})
    assert all(o["links"].sum() == 2 for o in obs.values())
    none = mace.ExplorationEnv(map="maze", comm="none", set=SHORT)
    obs, _ = none.reset(seed=5)
    for _ in range(80):
        obs, *_ = none.step({a: 0 for a in none.agents})
    assert all(o["links"].sum() == 0 for o in obs.values())
    # Linked in the first step only (the links of step 0, recorded at step count 1).
    assert obs["robot_0"]["last_heard"][1] == 79


def test_rewards_and_rendering():
    env = mace.ExplorationEnv(map="maze", reward="own", set=SHORT, render_mode="rgb_array")
    env.reset(seed=0)
    before = env.core.coverage()
    _, rewards, *_ = env.step({a: 0 for a in env.agents})
    after = env.core.coverage()
    for i in range(3):
        assert rewards[f"robot_{i}"] == pytest.approx(after[2 + i] - before[2 + i])
    assert rewards["robot_0"] != rewards["robot_1"] or after[2] == after[3]
    img = env.render()
    assert img.shape == (250, 250, 3) and img.dtype == np.uint8
    with pytest.raises(mace.BadInput):
        mace.ExplorationEnv(reward="fun")
    with pytest.raises(mace.BadInput):
        mace.ExplorationEnv(comm="radio")
