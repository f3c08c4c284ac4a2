"""vesselsim's exceptions (raised by the native module).

``ScenarioError`` and ``ParameterError`` derive from :class:`ValueError`; an existing output file
raises :class:`FileExistsError`; an interrupted run raises :class:`KeyboardInterrupt`.
"""

from vesselsim._native import ParameterError, ScenarioError, VesselsimError

__all__ = ["ParameterError", "ScenarioError", "VesselsimError"]
