"""Sweeps on a ``dask.distributed`` cluster (``pip install "spacearm[dask]"``).

The runs are cut into batches, each a Dask task that runs its batch in Rust (GIL released) on
a worker; the scenario travels with each task as its text and the files it names, with the
values of that batch's runs only, so workers need no shared file system and a task's size does
not grow with the sweep. A task lost with its worker is run again elsewhere by Dask, and the
table is the same: each run's numbers depend only on the scenario and its values.
"""

import uuid

from . import _sweep


def sweep(scenario, vary=None, samples=None, client=None, batch_size=None):
    """Run ``scenario`` over ``vary`` (dict key -> list of values: every combination, first key
    slowest, as ``spacearm sweep --vary KEY=V1,V2``) or ``samples`` (a ``pandas.DataFrame``:
    one run per row, its columns dotted scenario keys) on ``client`` (default: the current
    ``dask.distributed`` client), in batches of ``batch_size`` runs (default: about four
    batches per worker thread, at most 250 runs).

    Returns a ``pandas.DataFrame`` with the columns of ``sweep.csv``: the varied keys, the
    headline metrics (worst joint), per joint RMS and peak torque, the final gravity estimate
    and the error of a failed run; equal, bit for bit, to ``spacearm sweep`` on the same grid.
    """
    try:
        from distributed import get_client
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError('spacearm.dask needs dask.distributed: pip install "spacearm[dask]"') from e
    plan = _sweep.plan(scenario, vary=vary, samples=samples)
    client = client or get_client()
    if batch_size is None:
        workers = client.scheduler_info().get("workers", {})
        threads = sum(w.get("nthreads", 1) for w in workers.values()) or 1
        batch_size = max(1, min(250, -(-plan.runs // (4 * threads))))
    token = uuid.uuid4().hex
    # Each task carries its batch's runs only (a sub-plan and their indices in the sweep), not
    # the whole plan: its pickle does not grow with the sweep.
    futures = [
        client.submit(
            _sweep.run_batch, plan.subset(list(b)), b, key="spacearm-sweep-{}-{}".format(token, b.start)
        )
        for b in _sweep.batches(plan.runs, int(batch_size))
    ]
    results = [r for batch in client.gather(futures) for r in batch]
    return _sweep.table(plan, results)
