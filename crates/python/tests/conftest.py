"""Shared fixtures: the repository root and the `spacearm` CLI the Python results are checked
against (built by `cargo test --workspace` before pytest runs; built here if missing)."""

import csv
import io
import math
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


def _binary():
    given = os.environ.get("SPACEARM_BIN")
    if given:
        return Path(given)
    for profile in ("debug", "release"):
        b = ROOT / "target" / profile / "spacearm"
        if b.exists():
            return b
    subprocess.run(["cargo", "build", "-q", "-p", "spacearm"], cwd=ROOT, check=True)
    return ROOT / "target" / "debug" / "spacearm"


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def cli_binary():
    """The path of the `spacearm` binary the tests run."""
    return _binary()


@pytest.fixture(scope="session")
def cli():
    """Run the CLI from the repository root: cli(*args, input=None) -> CompletedProcess."""
    binary = _binary()

    def run(*args, input=None, check=True):
        return subprocess.run(
            [str(binary), *map(str, args)],
            cwd=ROOT,
            input=input,
            capture_output=True,
            text=True,
            check=check,
        )

    return run


def parse_number(cell):
    """A CSV cell as the CLI wrote it: the shortest text that reads back to the same f64, so
    float() recovers the exact value; an empty cell is NaN."""
    return math.nan if cell == "" else float(cell)


def read_csv(text):
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], rows[1:]


def same_float(a, b):
    """Bit-for-bit equality, NaN equal to NaN."""
    return (math.isnan(a) and math.isnan(b)) or a == b
