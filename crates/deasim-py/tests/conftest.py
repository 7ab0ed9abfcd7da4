"""Shared fixtures: the deasim binary (for Python-equals-CLI tests) and scratch folders.

``DEASIM_BIN`` names the binary (``scripts/test`` sets it to target/release/deasim);
without it the repository's target/release/deasim is used if it exists, else the tests
that compare with the CLI are skipped with the reason.
"""

import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]


def _binary():
    env = os.environ.get("DEASIM_BIN")
    if env:
        return pathlib.Path(env)
    p = REPO / "target" / "release" / "deasim"
    return p if p.exists() else None


@pytest.fixture(scope="session")
def cli():
    """Runs the deasim binary; returns (exit code, stdout, stderr)."""
    exe = _binary()
    if exe is None or not exe.exists():
        pytest.skip("the deasim binary is not built (cargo build --release, or set DEASIM_BIN)")

    def run(*args, check=True, cwd=None):
        p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, cwd=cwd)
        if check and p.returncode != 0:
            raise AssertionError(f"deasim {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
        return p.returncode, p.stdout, p.stderr

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """Runs the deasim binary with --json and parses its output."""

    def run(*args):
        return json.loads(cli(*args, "--json")[1])

    return run


@pytest.fixture
def examples():
    return REPO / "examples"
