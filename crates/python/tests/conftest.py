"""Fixtures: the repository root, and the `synctrack` CLI binary to compare against.

The CLI is taken from $SYNCTRACK_CLI, else built with `cargo build -p synctrack-cli` (the
dev profile computes the same floats as release: no fast-math, the same code)."""

import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT


@pytest.fixture(scope="session")
def cli() -> str:
    env = os.environ.get("SYNCTRACK_CLI")
    if env:
        return env
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.skip("no cargo to build the synctrack CLI (set SYNCTRACK_CLI)")
    subprocess.run([cargo, "build", "--quiet", "--locked", "-p", "synctrack-cli"], cwd=ROOT,
                   check=True)
    meta = subprocess.run([cargo, "metadata", "--format-version", "1", "--no-deps"], cwd=ROOT,
                          check=True, capture_output=True, text=True).stdout
    import json
    target = json.loads(meta)["target_directory"]
    return str(pathlib.Path(target) / "debug" / "synctrack")


def short_paper(root: pathlib.Path, horizon: float = 2.0) -> dict:
    import json
    scenario = json.loads((root / "scenarios" / "paper.json").read_text())
    scenario["horizon"] = horizon
    return scenario
