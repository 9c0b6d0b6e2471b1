"""Scenarios: loading from a path, TOML text or a dict; one run; the paper's reproduction."""

import os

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


def reproduce(out=None, plots=True):
    """Run the paper's section 4 (six cases, the claims C1-C6, the ablation, the runs beyond
    the paper, the controller study) and return a dict: ``claims`` (a list of dicts: id,
    statement, holds, evidence), ``cases`` (name -> dict of columns, data, metrics,
    resolved_toml) and ``gravity_load``.

    With ``out`` (a folder), also writes what ``spacearm reproduce --out`` writes, by the same
    library, byte for byte: a folder per case (CSV, resolved scenario, figures), the cross-case
    figures, the study, ``summary.json``, ``report.md`` and ``report.html``; ``plots=False``
    leaves out the PNG/SVG figures, as ``--no-plots`` does. The folder is checked and locked
    before any work, exactly as the CLI does: it is replaced whole only if a reproduction (from
    Python or the CLI) wrote it; a folder holding anything else, another command's results, a
    path inside them, or a folder another run is writing is refused with a
    :class:`spacearm.SpacearmError`; a failed write leaves the earlier folder as it was."""
    return _reproduce(None if out is None else os.fspath(out), bool(plots))
