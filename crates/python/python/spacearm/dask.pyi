from typing import Any, Dict, Optional

from . import ScenarioLike

def sweep(scenario: ScenarioLike, vary: Optional[Dict[str, Any]] = None, samples: Any = None, client: Any = None, batch_size: Optional[int] = None) -> Any: ...
