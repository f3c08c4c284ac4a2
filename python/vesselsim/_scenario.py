"""Scenario runs from Python."""

from __future__ import annotations

import json
import os
from typing import Optional, Union

from vesselsim import _native, env


def demo_scenario() -> str:
    """The built-in demo scenario's TOML text (100 Mariners, heading autopilot, current)."""
    return _native.demo_scenario()


def _encode(obj: object) -> object:
    # an env.Disturbance inside a scenario dict is written in its scenario-file form
    if isinstance(obj, env.Disturbance):
        return obj.to_dict()
    raise TypeError(f"{type(obj).__name__} is not a scenario value")


def run_scenario(
    scenario: Union[str, "os.PathLike[str]", dict],
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    overwrite: bool = False,
    threads: Optional[int] = None,
    seed: Optional[int] = None,
) -> dict:
    """Run a scenario and return its summary.

    Parameters
    ----------
    scenario : path or dict
        A TOML scenario file, or the same structure as a dict (``{"simulation": {...},
        "fleet": [{...}], "record": {...}}``); a fleet's ``disturbances`` list may hold
        :class:`vesselsim.env.Disturbance` objects.
    out : path, optional
        MCAP output (overrides ``[record] path``). The file appears only when the run finishes.
    overwrite : bool, default False
        Replace an existing output file (else FileExistsError).
    threads, seed : int, optional
        Overrides of ``[simulation]``.

    Returns
    -------
    dict
        ``vessels``, ``steps``, ``t_end``, ``wall_s``, ``vessel_steps_per_s``, ``diverged`` (list
        of (fleet, index, t, reason)), ``diverged_count``, ``output``, ``messages``.

    Raises
    ------
    ValueError
        Invalid scenario (the message names the file, line and key).
    FileExistsError
        ``out`` exists and ``overwrite`` is False.

    Examples
    --------
    >>> s = run_scenario({"simulation": {"dt": 0.1, "duration": 10.0},
    ...                   "fleet": [{"vessel": "mariner", "count": 3}]})
    >>> s["vessels"], s["steps"], s["diverged_count"]
    (3, 100, 0)
    """
    out_s = None if out is None else os.fspath(out)
    if isinstance(scenario, dict):
        text = _native.scenario_json_to_toml(json.dumps(scenario, default=_encode))
        return _native.run_scenario_text(text, "<dict>", out_s, overwrite, threads, seed)
    return _native.run_scenario_file(os.fspath(scenario), out_s, overwrite, threads, seed)
