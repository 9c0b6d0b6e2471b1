"""spacearm: control of robot manipulators on the ground and in orbit, from Rust.

The Rust crates of the spacearm workspace do the work; this package hands them numpy arrays.

- :mod:`spacearm.fuzzy` -- fuzzy systems from ``.fis``, ``.fll`` or ``.fcl`` (:class:`spacearm.fuzzy.Engine`).
- :class:`spacearm.Model` -- planar arms (``Model.planar``) and URDF trees (``Model.urdf``):
  forward/inverse dynamics, mass matrix, bias, gravity, Jacobians, energies, momenta, on one
  state or batched over rows.
- :func:`spacearm.simulate` -- one closed-loop scenario (TOML path, TOML text or dict).
- :func:`spacearm.sweep` -- a scenario over a grid of key values (or rows of samples), here;
  :func:`spacearm.dask.sweep` does the same on a ``dask.distributed`` cluster.
- :func:`spacearm.reproduce` -- the paper's section 4: claims, verdicts and cases.

Errors are :class:`SpacearmError`, a ``ValueError``, with the ``spacearm`` CLI's message. A batch
whose copy or result does not fit in memory raises ``MemoryError`` (as numpy does); a scenario
value nested more than 32 levels deep, or holding itself, is a ``SpacearmError`` naming its key.
Long calls (``Engine.eval`` and ``Model`` batches, ``simulate``, sweeps) check for signals every
20 ms and stop at Ctrl-C with ``KeyboardInterrupt`` (within 0.5 s, tested); a run already started
(of ``simulate`` or a sweep) then ends in the background and is dropped.
"""

from . import _native
from ._native import Model, Scenario, SpacearmError, Sweep, __version__
from ._scenario import SimulationResult, load_scenario, reproduce, simulate
from ._sweep import sweep
from . import fuzzy

__all__ = [
    "Model",
    "Scenario",
    "SimulationResult",
    "SpacearmError",
    "Sweep",
    "__version__",
    "fuzzy",
    "load_scenario",
    "reproduce",
    "simulate",
    "sweep",
]
