from os import PathLike
from typing import Any, Dict, Optional, Union

import numpy as np

from . import fuzzy as fuzzy
from ._native import Model as Model, Scenario as Scenario, SpacearmError as SpacearmError, Sweep as Sweep
from ._native import __version__ as __version__

ScenarioLike = Union[str, "PathLike[str]", Dict[str, Any], Scenario]

class SimulationResult:
    name: str
    columns: list
    data: np.ndarray
    record: Dict[str, np.ndarray]
    metrics: Dict[str, Any]
    scenario: Dict[str, Any]
    scenario_toml: str
    def __getitem__(self, column: str) -> np.ndarray: ...
    def to_pandas(self) -> Any: ...

def load_scenario(scenario: ScenarioLike) -> Scenario: ...
def simulate(scenario: ScenarioLike) -> SimulationResult: ...
def reproduce(out: Optional[Union[str, "PathLike[str]"]] = None, plots: bool = True) -> Dict[str, Any]: ...
def sweep(scenario: ScenarioLike, vary: Optional[Dict[str, Any]] = None, samples: Any = None, threads: Optional[int] = None) -> Any: ...
