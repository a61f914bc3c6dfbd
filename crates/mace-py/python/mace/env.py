"""``ExplorationEnv``: a PettingZoo ``ParallelEnv`` over the engine, whose agents choose
where their robots go next.

One environment step is one engine step of the whole team (links, map exchange, region
auction, planning, moving, sensing: all the engine's). An agent does not steer its robot;
its action picks the robot's next *target*:

===========  ==============================================================================
action       meaning
===========  ==============================================================================
0            keep going: keep the current target (default exploration picks one when the
             robot has none)
1            seek teammate: drive to where the teammate not heard from for longest was last
             heard (masked when every teammate was heard this step)
2 + k        candidate ``k``: the ``k``-th best frontier cell by the default frontier
             utility ``U_front``, as listed in the observation (masked past the last one)
===========  ==============================================================================

Observation of agent ``robot_i`` (a ``gymnasium.spaces.Dict``), with ``N`` robots,
``K = candidates`` and ``C = crop``:

* ``belief`` (C, C) uint8: the robot's belief around it, the robot at ``(C // 2, C // 2)``
  (0 unknown, 1 free, 2 occupied; outside the map 2);
* ``teammates`` (N, 2) float32: where the robot last heard each robot, as ``(dx, dy)``
  cells from itself (its own row is zero);
* ``last_heard`` (N,) float32: steps since it heard each robot;
* ``links`` (N,) int8: 1 for each robot it is in communication with now;
* ``candidates`` (K, 3) float32: each candidate's ``(dx, dy, U_front)``, zero rows past
  the last. Ranking every frontier costs a distance field and the information gains, so a
  robot's candidates are ranked anew every ``refresh`` steps (default 5) and whenever it
  has no target; in between, the offsets follow the robot and candidates that stopped
  being frontier cells are dropped (``refresh=1`` ranks at every step);
* ``action_mask`` (K + 2,) int8: the actions that do something now;
* ``step`` (1,) int64: the step count.

Reward (the same for every agent unless ``reward="own"``): ``"shared"`` (default) the
increase of shared coverage (the fraction of the explorable cells every robot knows; the
trial ends when it reaches the config's ``coverage_target``), ``"global"`` the increase of
global coverage (known to some robot), ``"own"`` the increase of the agent's own
robot's coverage. An episode terminates when shared coverage reaches its target and is
truncated at the config's ``max_steps``.
"""

from __future__ import annotations

import functools
import os
from typing import Any

import gymnasium
import numpy as np
from pettingzoo import ParallelEnv

from . import _native
from ._errors import BadInput

_REWARDS = ("shared", "global", "own")
_COMMS = {"model": "model", "line-of-sight": "model", "perfect": "perfect", "none": "none"}


class ExplorationEnv(ParallelEnv):
    """The engine as a PettingZoo parallel environment (see the module documentation).

    ``map``: a shipped name or a file; ``team_size``: robots; ``seed``: the seed of the
    first ``reset()`` (the start cell ``mace run`` draws for that seed; a later ``reset()``
    without a seed takes the next seed); ``comm``: ``"model"`` (the config's communication
    model, line of sight by default), ``"perfect"`` (always linked) or ``"none"`` (linked
    only at the start); ``config``/``set``: laid over the map's own config as in
    ``mace run``; ``candidates``: frontier candidates per action; ``crop``: side of the
    belief window; ``refresh``: steps between two rankings of a robot's candidates (see the
    module documentation); ``reward``: ``"shared"``, ``"global"`` or ``"own"``.
    """

    metadata = {"name": "mace_exploration_v0", "render_modes": ["rgb_array"]}

    def __init__(
        self,
        map: str | os.PathLike[str] = "maze",
        team_size: int = 3,
        seed: int = 0,
        comm: str = "model",
        config: str | os.PathLike[str] | None = None,
        set: Any = None,
        candidates: int = 8,
        crop: int = 32,
        refresh: int = 5,
        reward: str = "shared",
        render_mode: str | None = None,
    ) -> None:
        from . import _map_spec, _sets, _whole

        if comm not in _COMMS:
            raise BadInput(f"comm: {comm!r} is not one of model, perfect, none")
        if reward not in _REWARDS:
            raise BadInput(f"reward: {reward!r} is not one of shared, global, own")
        if render_mode not in (None, "rgb_array"):
            raise BadInput(f"render_mode: {render_mode!r} is not None or 'rgb_array'")
        self._core = _native.EnvCore(
            _map_spec(map),
            _whole("team_size", team_size, 1),
            comm=_COMMS[comm],
            config=None if config is None else os.fspath(config),
            set=_sets(set),
            candidates=_whole("candidates", candidates, 1),
            crop=_whole("crop", crop, 1),
            refresh=_whole("refresh", refresh, 1),
        )
        self._next_seed = _whole("seed", seed)
        self.reward_kind = reward
        self.render_mode = render_mode
        n = self._core.team_size
        self.possible_agents = [f"robot_{i}" for i in range(n)]
        self.agents: list[str] = []
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self._coverage = None
        self._space = self._make_space()

    def _make_space(self) -> gymnasium.spaces.Dict:
        n, k, c = self._core.team_size, self._core.candidates, self._core.crop
        inf = np.float32(np.inf)
        return gymnasium.spaces.Dict(
            {
                "belief": gymnasium.spaces.Box(0, 2, (c, c), np.uint8),
                "teammates": gymnasium.spaces.Box(-inf, inf, (n, 2), np.float32),
                "last_heard": gymnasium.spaces.Box(0, inf, (n,), np.float32),
                "links": gymnasium.spaces.MultiBinary(n),
                "candidates": gymnasium.spaces.Box(-inf, inf, (k, 3), np.float32),
                "action_mask": gymnasium.spaces.MultiBinary(k + 2),
                "step": gymnasium.spaces.Box(0, np.iinfo(np.int64).max, (1,), np.int64),
            }
        )

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> gymnasium.spaces.Dict:
        return self._space if agent in self._index else None

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> gymnasium.spaces.Discrete:
        return gymnasium.spaces.Discrete(self._core.candidates + 2)

    @property
    def core(self) -> _native.EnvCore:
        """The engine side: ``positions()``, ``belief(i)``, ``truth()``, ``coverage()``,
        ``result()`` (the trial's summary row)."""
        return self._core

    def _observations(self) -> dict[str, dict[str, np.ndarray]]:
        windows, mates, heard, links, cands, masks, t = self._core.observe()
        step = np.array([t], dtype=np.int64)
        return {
            agent: {
                "belief": windows[i],
                "teammates": mates[i],
                "last_heard": heard[i],
                "links": links[i],
                "candidates": cands[i],
                "action_mask": masks[i],
                "step": step,
            }
            for agent, i in self._index.items()
            if agent in self.agents
        }

    def reset(
        self, seed: int | None = None, options: dict | None = None
    ) -> tuple[dict[str, dict[str, np.ndarray]], dict[str, dict]]:
        if seed is None:
            seed = self._next_seed
        self._next_seed = seed + 1
        self._core.reset(seed)
        self.agents = list(self.possible_agents)
        self._coverage = self._core.coverage()
        return self._observations(), {a: {} for a in self.agents}

    def step(self, actions: dict[str, int]):
        if not self.agents:
            raise BadInput("step: the episode is over; call reset()")
        order = [int(actions.get(a, 0)) for a in self.possible_agents]
        terminated, truncated = self._core.step(order)
        before, after = self._coverage, self._core.coverage()
        self._coverage = after
        gain = after - before
        n = len(self.possible_agents)
        if self.reward_kind == "shared":
            rewards = {a: float(gain[1]) for a in self.agents}
        elif self.reward_kind == "global":
            rewards = {a: float(gain[0]) for a in self.agents}
        else:
            rewards = {a: float(gain[2 + self._index[a]]) for a in self.agents}
        observations = self._observations()
        terminations = {a: bool(terminated) for a in self.agents}
        truncations = {a: bool(truncated) for a in self.agents}
        infos = {a: {} for a in self.agents}
        if terminated or truncated:
            self.agents = []
        assert n == len(order)
        return observations, rewards, terminations, truncations, infos

    def render(self) -> np.ndarray | None:
        """An H x W x 3 uint8 picture: walls black, cells some robot knows free white,
        the rest grey, robots red."""
        if self.render_mode != "rgb_array":
            return None
        truth = self._core.truth()
        known = self._core.known_free()
        img = np.full(truth.shape + (3,), 128, dtype=np.uint8)
        img[known] = 255
        img[truth == 2] = 0
        for x, y in self._core.positions():
            img[y, x] = (220, 30, 30)
        return img

    def close(self) -> None:
        pass
