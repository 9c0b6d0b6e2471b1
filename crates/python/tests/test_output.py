"""One output library for both front ends: `spacearm.reproduce(out=D)` and `spacearm reproduce
--out D` write the same folder byte for byte, refuse the same folders with the same message,
and share one lock, so that two runs into one folder, whichever front end each is, end with
one complete result."""

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

import spacearm


def files(folder):
    """Every file under ``folder`` (relative path -> bytes), hidden ones included; a symbolic
    link as the path it holds."""
    out = {}
    for dirpath, dirnames, filenames in os.walk(folder):
        for name in filenames:
            p = Path(dirpath) / name
            key = str(p.relative_to(folder))
            out[key] = os.readlink(p).encode() if p.is_symlink() else p.read_bytes()
    return out


def assert_same_folder(a, b):
    fa, fb = files(a), files(b)
    assert sorted(fa) == sorted(fb), "the same files"
    differ = [name for name in fa if fa[name] != fb[name]]
    assert not differ, "files differing: {}".format(differ)


@pytest.mark.parametrize("plots", [False, True])
def test_python_and_cli_write_the_same_reproduction_byte_for_byte(cli, tmp_path, plots):
    def cli_into(out):
        cli("reproduce", "--quiet", "--out", out, *([] if plots else ["--no-plots"]))

    cli_into(tmp_path / "cli")
    spacearm.reproduce(out=tmp_path / "py", plots=plots)
    assert_same_folder(tmp_path / "cli", tmp_path / "py")
    marker = (tmp_path / "py" / ".spacearm-output").read_text()
    assert marker.splitlines()[0] == "spacearm reproduce"
    # The figures are there only when asked for, in both.
    pngs = [f for f in files(tmp_path / "py") if f.endswith(".png")]
    assert bool(pngs) == plots
    # Either replaces the other's result (one command, `reproduce`), leaving nothing beside.
    cli_into(tmp_path / "py")
    spacearm.reproduce(out=tmp_path / "cli", plots=plots)
    assert_same_folder(tmp_path / "cli", tmp_path / "py")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cli", "py"]


def refusals(tmp_path):
    """Folders neither front end may write, each made under ``tmp_path``: (name, path)."""
    other = tmp_path / "sweep-results"
    other.mkdir()
    (other / ".spacearm-output").write_text("spacearm sweep\nWritten by `spacearm sweep`.\n")
    (other / "sweep.csv").write_text("plant.g\n1.0\n")
    notes = tmp_path / "notes"
    notes.mkdir()
    (notes / "thesis.txt").write_text("keep me")
    (tmp_path / "a-file").write_text("not a folder")
    os.symlink("nowhere", tmp_path / "dangling")
    return [
        ("another command's results", other),
        ("inside another command's results", other / "inner"),
        ("a folder holding anything else", notes),
        ("a file", tmp_path / "a-file"),
        ("a link to nothing", tmp_path / "dangling"),
    ]


def test_both_refuse_the_same_folders_with_the_same_message(cli, tmp_path):
    cases = refusals(tmp_path)
    before = files(tmp_path)
    for what, dest in cases:
        run = cli("reproduce", "--no-plots", "--out", dest, check=False)
        assert run.returncode == 2, what
        assert run.stderr.count("\n") == 1, (what, run.stderr)
        with pytest.raises(spacearm.SpacearmError) as e:
            spacearm.reproduce(out=dest, plots=False)
        assert run.stderr == "error: {}\n".format(e.value), what
    assert files(tmp_path) == before, "nothing written, nothing removed"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-file", "dangling", "notes", "sweep-results"]


PYTHON_RUN = "import sys, spacearm; spacearm.reproduce(out=sys.argv[1], plots=False)"


def start_python(dest):
    return subprocess.Popen(
        [sys.executable, "-c", PYTHON_RUN, str(dest)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )


def start_cli(binary, dest):
    return subprocess.Popen(
        [str(binary), "reproduce", "--quiet", "--no-plots", "--out", str(dest)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )


BUSY = "is being written by another spacearm run"


@pytest.mark.parametrize("delay", [0.0, 0.5])
def test_python_and_cli_into_one_folder_at_once_leave_one_complete_result(
    cli, cli_binary, tmp_path, delay
):
    reference = tmp_path / "reference"
    cli("reproduce", "--quiet", "--no-plots", "--out", reference)
    expected = files(reference)
    work = tmp_path / "race"
    work.mkdir()
    dest = work / "rep"
    for trial in range(10):
        # Python first in even trials, the CLI first in odd ones; the second `delay` s later.
        starters = [lambda: start_python(dest), lambda: start_cli(cli_binary, dest)]
        if trial % 2:
            starters.reverse()
        first = starters[0]()
        time.sleep(delay)
        second = starters[1]()
        outcomes = []
        for p in (first, second):
            _, err = p.communicate(timeout=600)
            outcomes.append((p.returncode, err))
        assert any(code == 0 for code, _ in outcomes), outcomes
        for code, err in outcomes:
            if code != 0:
                # Refused at its claim, in one clear line (the Python traceback ends with it).
                last = err.strip().splitlines()[-1]
                assert BUSY in last, (trial, err)
                assert "SpacearmError" in last or err.count("\n") == 1, (trial, err)
        # One complete result, of either (they are the same bytes), and nothing beside it.
        assert files(dest) == expected, "trial {}: the folder is one whole result".format(trial)
        assert sorted(p.name for p in work.iterdir()) == ["rep"], trial
