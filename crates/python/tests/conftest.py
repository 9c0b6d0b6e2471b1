"""Shared fixtures: the repository root and the `spacearm` CLI the Python results are checked
against (built by `cargo test --workspace` before pytest runs; built here if missing)."""

import csv
import io
import json
import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


def _target_dir():
    """Where cargo puts what it builds (CARGO_TARGET_DIR, a configured target-dir, else
    <checkout>/target), as cargo itself says."""
    try:
        meta = subprocess.run(
            ["cargo", "metadata", "--format-version", "1", "--no-deps"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        return Path(json.loads(meta)["target_directory"])
    except (OSError, subprocess.CalledProcessError, ValueError, KeyError):
        return Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))


def _binary():
    given = os.environ.get("SPACEARM_BIN")
    if given:
        return Path(given)
    target = _target_dir()
    for profile in ("debug", "release"):
        b = target / profile / "spacearm"
        if b.exists():
            return b
    subprocess.run(["cargo", "build", "-q", "-p", "spacearm"], cwd=ROOT, check=True)
    return target / "debug" / "spacearm"


def isolated(code, timeout=120):
    """Run `code` in a Python process of its own (the test's interpreter, cwd the repository
    root) and return what it printed: a crash there (a signal, an abort) fails the test with
    its output instead of killing pytest. `code` may call `limit_memory(extra)`, which caps the
    process's address space at what it uses then plus `extra` bytes (Linux)."""
    prelude = textwrap.dedent(
        """
        import resource
        def limit_memory(extra):
            with open("/proc/self/status") as f:
                size = next(int(l.split()[1]) * 1024 for l in f if l.startswith("VmSize:"))
            resource.setrlimit(resource.RLIMIT_AS, (size + extra, size + extra))
        """
    )
    code = textwrap.dedent(code)
    p = subprocess.run(
        [sys.executable, "-c", prelude + code],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    assert p.returncode == 0, "the interpreter died (exit {}):\n{}\n{}".format(
        p.returncode, p.stdout[-2000:], p.stderr[-2000:]
    )
    return p.stdout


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
