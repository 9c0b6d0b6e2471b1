from ._native import Engine as Engine
