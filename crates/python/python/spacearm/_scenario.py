"""Scenarios: loading from a path, TOML text or a dict; one run; the paper's reproduction."""

import json
import os
from pathlib import Path

from ._native import Scenario, SpacearmError
from ._native import reproduce as _reproduce


def load_scenario(scenario):
    """A :class:`spacearm.Scenario` from a path (``str`` or ``Path``), TOML text (a ``str``
    holding a newline or ``=``) or a dict with the keys of a scenario file; a ``Scenario`` is
    returned as it is. Files the scenario names are relative to its file (to the working
    directory for text and dicts)."""
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, dict):
        return Scenario.from_dict(scenario)
    if isinstance(scenario, os.PathLike):
        return Scenario.from_path(os.fspath(scenario))
    if isinstance(scenario, str):
        if "\n" in scenario or "=" in scenario:
            return Scenario.from_text(scenario)
        return Scenario.from_path(scenario)
    raise SpacearmError(
        "scenario: expected a path, TOML text, a dict or a spacearm.Scenario, got "
        + type(scenario).__name__
    )


class SimulationResult:
    """The result of :func:`simulate`.

    Attributes:
        name: the scenario's name.
        columns: the record's column names (those of ``spacearm simulate``'s CSV).
        data: samples x columns float64 array, the CSV's numbers.
        record: dict column name -> 1-D array (views into ``data``).
        metrics: dict of the run's metrics (as in ``summary.json``).
        scenario: the resolved scenario (every default filled in) as a dict.
        scenario_toml: the same as TOML text (``scenario.toml`` beside the CLI's results).
    """

    def __init__(self, raw):
        self.name = raw["name"]
        self.columns = list(raw["columns"])
        self.data = raw["data"]
        self.record = {c: self.data[:, i] for i, c in enumerate(self.columns)}
        self.metrics = raw["metrics"]
        self.scenario = raw["resolved"]
        self.scenario_toml = raw["resolved_toml"]

    def __getitem__(self, column):
        return self.record[column]

    def __repr__(self):
        return "SimulationResult(name={!r}, samples={}, columns={})".format(
            self.name, self.data.shape[0], len(self.columns)
        )

    def to_pandas(self):
        """The record as a ``pandas.DataFrame`` (one row per sample); needs pandas."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame(self.data, columns=self.columns)


def simulate(scenario):
    """Run one scenario (a path, TOML text, a dict or a :class:`spacearm.Scenario`) and return a
    :class:`SimulationResult`. The numbers are those of ``spacearm simulate``; a bad scenario
    raises :class:`spacearm.SpacearmError` with the CLI's message (file, line, key path)."""
    return SimulationResult(load_scenario(scenario).simulate())


def reproduce(out=None):
    """Run the paper's section 4 (six cases, the claims C1-C6, the ablation, the runs beyond
    the paper) and return a dict: ``claims`` (a list of dicts: id, statement, holds,
    evidence), ``cases`` (name -> dict of columns, data, metrics, resolved_toml) and
    ``gravity_load``.

    With ``out`` (a folder), also writes ``claims.json`` and, per case, a folder with
    ``<name>.csv`` (the record) and ``scenario.toml``. The folder is replaced whole only if an
    earlier ``spacearm.reproduce`` wrote it: a folder holding anything else, or inside another
    command's results, is refused with a :class:`spacearm.SpacearmError` before any work, and a
    failed write leaves the earlier folder as it was. The full report with figures is
    ``spacearm reproduce``'s."""
    dest = None if out is None else _claim(Path(out))
    rep = _reproduce()
    if dest is not None:
        _replace(dest, lambda d: _write_reproduction(d, rep))
    return rep


# The marker the CLI's output folders carry (crates/cli/src/out_dir.rs): its first line names
# the command that owns the folder, so neither writes into the other's results.
_MARKER = ".spacearm-output"
_COMMAND = "python-reproduce"


def _owner(folder):
    try:
        first = (folder / _MARKER).read_text().splitlines()[:1]
    except OSError:
        return None
    return first[0].removeprefix("spacearm ") if first and first[0].startswith("spacearm ") else "?"


def _claim(dest):
    """``dest`` resolved, after checking that this command may replace it."""
    dest = dest.resolve()
    for folder in dest.parents:
        owner = _owner(folder)
        # A folder of the first release (a marker naming no command) owned all under it.
        if owner not in (None, "?"):
            raise SpacearmError(
                "refusing to write {} inside {}, the results of `spacearm {}`; choose an output "
                "folder outside it".format(dest, folder, owner)
            )
    if dest.exists() and not dest.is_dir():
        raise SpacearmError("output {} exists and is not a folder".format(dest))
    if dest.is_dir() and any(dest.iterdir()) and _owner(dest) != _COMMAND:
        raise SpacearmError(
            "refusing to replace {}: it holds files spacearm.reproduce did not write; choose "
            "another output folder".format(dest)
        )
    return dest


def _replace(dest, fill):
    """Fill a hidden folder beside ``dest``, then put it in ``dest``'s place (the earlier
    result moved aside and removed only once the new one is there)."""
    import shutil

    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = dest.parent / ".{}.partial-{}".format(dest.name, os.getpid())
    old = dest.parent / ".{}.previous-{}".format(dest.name, os.getpid())
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir()
    try:
        fill(tmp)
        (tmp / _MARKER).write_text(
            "spacearm {0}\nWritten by `spacearm.reproduce`; the next one into this folder "
            "replaces it whole.\n".format(_COMMAND)
        )
        if dest.exists():
            dest.rename(old)
            try:
                tmp.rename(dest)
            except OSError:
                old.rename(dest)
                raise
            shutil.rmtree(old, ignore_errors=True)
        else:
            tmp.rename(dest)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _write_reproduction(folder, rep):
    import csv

    (folder / "claims.json").write_text(json.dumps(rep["claims"], indent=2) + "\n")
    for name, case in rep["cases"].items():
        sub = folder / name
        sub.mkdir()
        (sub / "scenario.toml").write_text(case["resolved_toml"])
        with open(sub / (name + ".csv"), "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(case["columns"])
            w.writerows([repr(float(v)) for v in row] for row in case["data"])
