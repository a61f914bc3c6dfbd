"""Shared fixtures: the repository, ``../shared/`` beside it, and the ``mace`` binary the
comparisons run (``MACE_BIN``, else ``target/{release,debug}/mace`` of the repository)."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
SHARED = REPO.parent / "shared"


def _require(what: str, why: str):
    """Skips with a printed reason, or fails when the environment asks for ``what``."""
    flag = {"shared": "MACE_REQUIRE_SHARED", "cli": "MACE_REQUIRE_CLI"}[what]
    if os.environ.get(flag) == "1":
        pytest.fail(f"{why} (and {flag}=1)")
    print(f"skipped: {why}")
    pytest.skip(why)


@pytest.fixture(scope="session")
def shared() -> Path:
    """``../shared/`` beside the repository (public benchmark maps)."""
    if not (SHARED / "maps").is_dir():
        _require("shared", f"{SHARED} is absent: the public benchmark maps are not here")
    return SHARED


@pytest.fixture(scope="session")
def mace_bin() -> str:
    """The ``mace`` command-line binary built from this repository."""
    given = os.environ.get("MACE_BIN")
    if given:
        return given
    for profile in ("release", "debug"):
        p = REPO / "target" / profile / "mace"
        if p.is_file():
            return str(p)
    found = shutil.which("mace")
    if found:
        return found
    _require("cli", "no mace binary: build it with `cargo build` or set MACE_BIN")
    return ""
