#!/usr/bin/env python3
"""What the Python side costs, as ratios against the command line measured in the same run.

1. `mace.run` against `mace run` for the same trials (wall time of the whole call; the
   order alternates over the repetitions, the median of each is reported).
2. An `ExplorationEnv` step of 3 robots on `maze`, including the Python side and the
   observation arrays, against the engine's own per-step cost of the same trial (the
   Opportunistic trial of the same seed in `mace run`'s summary.csv: wall_s / steps).
   Agents that keep going drive exactly as Opportunistic does, so the two runs do the same
   work apart from the environment's.

Run from the repository root with a release build of both (the figures of a debug build
mean nothing):

    cargo build --release
    pip install ./crates/mace-py            # or: maturin develop --release -m crates/mace-py/Cargo.toml
    python scripts/python-bench.py [--bin target/release/mace] [--reps 3]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

import mace


def cli_run(binary: str, out: Path, args: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run([binary, "run", *args, "--out", str(out)], check=True, capture_output=True)
    return time.perf_counter() - t0


def py_run(out: Path, kwargs: dict) -> float:
    t0 = time.perf_counter()
    mace.run(out=out, **kwargs)
    return time.perf_counter() - t0


def env_episode(seed: int, policy: str, refresh: int) -> tuple[float, int]:
    env = mace.ExplorationEnv(map="maze", team_size=3, seed=seed, refresh=refresh)
    obs, _ = env.reset()
    rng = np.random.default_rng(seed)
    steps = 0
    t0 = time.perf_counter()
    while env.agents:
        if policy == "keep":
            actions = {a: 0 for a in env.agents}
        else:
            actions = {
                a: int(rng.choice(np.flatnonzero(obs[a]["action_mask"]))) for a in env.agents
            }
        obs, *_ = env.step(actions)
        steps += 1
    return time.perf_counter() - t0, steps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default="target/release/mace")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--seeds", type=int, default=4)
    args = ap.parse_args()

    seeds = args.seeds
    cli_args = ["--map", "maze", "--strategy", "mace,opportunistic", "--seeds", str(seeds),
                "--threads", "2", "--log", "none"]
    py_kwargs = dict(maps=["maze"], strategies=["mace", "opportunistic"], seeds=seeds, threads=2)
    cli_times, py_times = [], []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for rep in range(args.reps):
            order = ["cli", "py"] if rep % 2 == 0 else ["py", "cli"]
            for who in order:
                out = tmp / f"{who}{rep}"
                if who == "cli":
                    cli_times.append(cli_run(args.bin, out, cli_args))
                else:
                    py_times.append(py_run(out, py_kwargs))
        cli_summary = pd.read_csv(tmp / "cli0" / "summary.csv")
        py_summary = pd.read_csv(tmp / "py0" / "summary.csv")
    timing = ["planner_s", "wall_s"]
    same = cli_summary.drop(columns=timing).equals(py_summary.drop(columns=timing))
    c, p = statistics.median(cli_times), statistics.median(py_times)
    print(f"## mace.run against mace run ({2 * seeds} trials on maze, 2 threads, "
          f"median of {args.reps})")
    print(f"mace run: {c:.2f} s; mace.run: {p:.2f} s; ratio {p / c:.3f}; "
          f"summary identical: {same}")

    opp = cli_summary[cli_summary.strategy == "opportunistic"].set_index("seed")
    print("\n## ExplorationEnv step, 3 robots on maze, whole episodes")
    print("| agents | refresh | seed | steps | ms per env step | ms per engine step (CLI) "
          "| ratio |")
    print("|---|---|---|---|---|---|---|")
    for policy, refresh in (("keep", 5), ("random", 5), ("keep", 1)):
        for seed in range(min(seeds, 2)):
            wall, steps = env_episode(seed, policy, refresh)
            engine_ms = opp.loc[seed, "wall_s"] / opp.loc[seed, "steps"] * 1e3
            ms = wall / steps * 1e3
            label = {"keep": "keep going", "random": "random, masked"}[policy]
            print(f"| {label} | {refresh} | {seed} | {steps} | {ms:.3f} | {engine_ms:.3f} "
                  f"| {ms / engine_ms:.2f} |")


if __name__ == "__main__":
    main()
