"""Sweeps: the plan (grid or samples), running batches of it, and the table of results."""

import math

from ._native import SpacearmError, Sweep
from ._scenario import load_scenario


def plan(scenario, vary=None, samples=None):
    """The :class:`spacearm.Sweep` of ``scenario`` over ``vary`` (dict key -> list of values:
    every combination, first key slowest, as ``spacearm sweep --vary``) or ``samples`` (a
    ``pandas.DataFrame`` or dict key -> column of values: one run per row)."""
    s = load_scenario(scenario)
    if (vary is None) == (samples is None):
        raise SpacearmError("give either vary={key: [values]} or samples=DataFrame, not both or neither")
    if vary is not None:
        if not isinstance(vary, dict) or not vary:
            raise SpacearmError("vary: expected a dict of dotted scenario keys to lists of values")
        keys = list(vary)
        return Sweep.grid(s, keys, [list(_values(vary[k])) for k in keys])
    keys = [str(k) for k in samples.keys()]
    if not keys:
        raise SpacearmError("samples: no columns")
    columns = [list(_values(samples[k])) for k in samples.keys()]
    n = len(columns[0])
    if any(len(c) != n for c in columns):
        raise SpacearmError("samples: every column must have the same length")
    return Sweep.samples(s, keys, [[c[i] for c in columns] for i in range(n)])


def _values(column):
    """Plain Python values of a list, tuple, numpy array or pandas Series."""
    if hasattr(column, "tolist"):
        return column.tolist()
    if isinstance(column, (str, bytes)) or not hasattr(column, "__iter__"):
        raise SpacearmError("expected a list of values, got {!r}".format(column))
    return column


def run_batch(plan, indices):
    """Run a batch (a Dask task): ``plan`` holds the batch's runs only (``Sweep.subset`` of the
    whole sweep at ``indices``), run i of it being run ``indices[i]`` of the sweep. A list of
    (index in the sweep, labels, numbers, error)."""
    indices = list(indices)
    if plan.runs != len(indices):
        raise SpacearmError("sweep batch: {} runs for {} indices".format(plan.runs, len(indices)))
    return [(k,) + tuple(r[1:]) for k, r in zip(indices, plan.run(list(range(plan.runs))))]


def batches(runs, batch_size):
    """Consecutive index ranges of at most ``batch_size`` runs."""
    return [range(i, min(i + batch_size, runs)) for i in range(0, runs, batch_size)]


def table(plan, results):
    """The sweep's table from every run's result: the columns of ``sweep.csv`` (the varied
    keys, the headline metrics, the error of a failed run), one row per run in run order. A key
    column holds numbers as numbers and any other value (a list such as ``initial.q``, a bool,
    text) as the text ``sweep.csv`` has for it. A
    ``pandas.DataFrame`` when pandas is installed, else a dict of columns."""
    results = sorted(results, key=lambda r: r[0])
    if [r[0] for r in results] != list(range(plan.runs)):
        raise SpacearmError("sweep: results missing or duplicated")
    if results and all(r[2] is None for r in results):
        raise SpacearmError("every run of the sweep failed; the first: " + results[0][3])
    joints = next(((len(r[2]) - 4) // 2 for r in results if r[2] is not None), 0)
    columns = plan.columns(joints)
    keys = plan.keys
    width = 3 + 2 * joints + 1
    data = {c: [] for c in columns}
    for k, labels, numbers, error in results:
        for key, value, label in zip(keys, plan.values(k), labels):
            data[key].append(_key_cell(value, label))
        numbers = numbers if numbers is not None else [math.nan] * width
        for c, v in zip(columns[len(keys):-1], numbers):
            data[c].append(v)
        data["error"].append(error)
    try:
        import pandas as pd
    except ImportError:  # pragma: no cover - depends on the environment
        return data
    return pd.DataFrame(data, columns=columns)


def _key_cell(value, label):
    """A key column's cell: a number as itself, anything else (a list, a table, a bool, text) as
    its label, the text of that cell in ``sweep.csv``."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return value
    return label


def sweep(scenario, vary=None, samples=None, threads=None):
    """Run a sweep here, on ``threads`` threads (default: every core), and return its table
    (see :func:`spacearm.dask.sweep` for the same on a cluster; both give the numbers of
    ``spacearm sweep``, bit for bit)."""
    import os

    p = plan(scenario, vary=vary, samples=samples)
    threads = threads or os.cpu_count() or 1
    return table(p, p.run(list(range(p.runs)), threads=threads))
