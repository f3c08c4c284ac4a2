"""vesselsim's exceptions (raised by the native module).

One tree: ``ScenarioError`` and ``ParameterError`` derive from ``VesselsimError`` and from
:class:`ValueError` (``except ValueError`` still catches bad input). An existing output file raises
:class:`FileExistsError`; an interrupted run raises :class:`KeyboardInterrupt`; a failed allocation
:class:`MemoryError`.

>>> import vesselsim
>>> issubclass(vesselsim.ParameterError, vesselsim.VesselsimError), issubclass(vesselsim.ScenarioError, ValueError)
(True, True)
"""

from vesselsim._native import ParameterError, ScenarioError, VesselsimError

__all__ = ["ParameterError", "ScenarioError", "VesselsimError"]
