"""``mace.run`` gives what ``mace run`` gives, and says what it says for bad input."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pandas as pd
import pytest

import mace

TIMING = ["planner_s", "wall_s"]


def cli_summary(mace_bin: str, out: Path, *args: str) -> pd.DataFrame:
    subprocess.run([mace_bin, "run", *args, "--out", str(out)], check=True, capture_output=True)
    return pd.read_csv(out / "summary.csv")


def test_run_matches_the_cli_row_by_row(mace_bin, tmp_path):
    py = mace.run(maps=["maze"], seeds=2)
    cli = cli_summary(mace_bin, tmp_path / "cli", "--map", "maze", "--seeds", "2", "--log", "none")
    assert list(py.columns) == list(cli.columns)
    assert len(py) == 10, "the paper's three and the two bounds, two seeds"
    pd.testing.assert_frame_equal(py.drop(columns=TIMING), cli.drop(columns=TIMING))


def test_run_with_arguments_matches_the_cli(mace_bin, tmp_path):
    kept = tmp_path / "py"
    py = mace.run(
        "tunnels",
        strategies=["opportunistic", "mace"],
        seeds=2,
        seed_base=7,
        set={"team_size": 2, "max_steps": 300},
        threads=1,
        out=kept,
    )
    cli = cli_summary(
        mace_bin, tmp_path / "cli", "--map", "tunnels", "--strategy", "opportunistic,mace",
        "--seeds", "2", "--seed-base", "7", "--set", "team_size=2", "--set", "max_steps=300",
        "--threads", "1", "--log", "none",
    )
    pd.testing.assert_frame_equal(py.drop(columns=TIMING), cli.drop(columns=TIMING))
    assert list(py["strategy"]) == ["mace", "opportunistic"] * 2, "canonical order"
    assert (kept / "run.yaml").is_file() and (kept / "aggregate.csv").is_file()
    assert py.attrs["out"] == str(kept)
    assert (py["team_size"] == 2).all()


def cli_error(mace_bin: str, *args: str) -> str:
    p = subprocess.run([mace_bin, "run", *args], capture_output=True, text=True)
    assert p.returncode == 2, p.stderr
    line = p.stderr.strip().splitlines()[-1]
    assert line.startswith("error: ")
    return line.removeprefix("error: ")


@pytest.mark.parametrize(
    "kwargs, argv",
    [
        ({"maps": ["no-such-map"]}, ["--map", "no-such-map"]),
        ({"strategies": ["greedy"]}, ["--strategy", "greedy"]),
        ({"set": ["windows.interval_steps=-3"]}, ["--set", "windows.interval_steps=-3"]),
        ({"set": ["no_such_field=1"]}, ["--set", "no_such_field=1"]),
    ],
)
def test_bad_input_raises_the_cli_message(mace_bin, tmp_path, kwargs, argv):
    args = {"maps": ["maze"], "seeds": 1, **kwargs}
    with pytest.raises(mace.BadInput) as raised:
        mace.run(**args)
    assert isinstance(raised.value, ValueError)
    full = ["--map", "maze", "--seeds", "1", "--out", str(tmp_path / "x"), *argv]
    if "--map" in argv:
        full = full[2:]
    expected = cli_error(mace_bin, *full)
    got = str(raised.value)
    if "registered: " in expected:
        # Strategies registered from Python in this process (other tests) follow the
        # command line's list.
        assert got.startswith(expected.removesuffix(")"))
    else:
        assert got == expected


def test_bad_file_raises_the_cli_message(mace_bin, tmp_path):
    bad = tmp_path / "broken.map"
    bad.write_text("type octile\nheight 2\nwidth 3\nmap\n...\n..\n")
    with pytest.raises(mace.BadInput) as raised:
        mace.load_map(bad)
    assert str(raised.value) == cli_error(mace_bin, "--map", str(bad), "--out", str(tmp_path / "o"))
    with pytest.raises(mace.BadInput):
        mace.run(maps=[bad], seeds=1)


def test_values_python_checks_itself():
    for kwargs in ({"seeds": 0}, {"seeds": -1}, {"seeds": 1.5}, {"threads": 0}, {"maps": []}):
        with pytest.raises(mace.BadInput):
            mace.run(**{"maps": ["maze"], **kwargs})
    with pytest.raises(mace.BadInput):
        mace.run(maps=["maze"], seeds=1, log="everything")


def test_out_must_be_free(tmp_path):
    (tmp_path / "something").write_text("x")
    with pytest.raises(mace.BadInput, match="not empty"):
        mace.run(maps=["maze"], seeds=1, out=tmp_path)
