"""Fuzzy inference systems read from MATLAB ``.fis``, fuzzylite ``.fll`` or IEC 61131-7 ``.fcl``
files.

>>> from spacearm.fuzzy import Engine
>>> e = Engine.from_fis("presets/fuzzy_pid.fis")          # doctest: +SKIP
>>> e.eval([[0.5, -1.2]], resolution="matlab:101")         # doctest: +SKIP
"""

from ._native import Engine

__all__ = ["Engine"]
