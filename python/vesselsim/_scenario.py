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
    results: Optional[Union[str, "os.PathLike[str]"]] = None,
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
    results : path, optional
        The results table of a campaign, ``.parquet`` or ``.csv`` (overrides ``[results] path``).

    Returns
    -------
    dict
        ``vessels``, ``steps``, ``t_end``, ``wall_s``, ``vessel_steps_per_s``, ``diverged`` (list
        of (fleet, index, t, reason)), ``diverged_count``, ``output``, ``messages``; for a
        campaign (``[[metrics]]``, ``[[criteria]]`` or a results table) also ``results`` (the
        path written or None), ``table`` (column name -> numpy array or list of str, one row per
        vessel: ``pandas.DataFrame(s["table"])``), ``units`` (column name -> unit) and
        ``statistics`` (per metric mean, std, p5, p50, p95, p99, min, max; per criterion failures,
        probability and its 95 % Clopper-Pearson interval ``ci95``).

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

    A campaign: dispersed parameters, a metric and a criterion per vessel.

    >>> s = run_scenario({"simulation": {"dt": 0.1, "duration": 20.0, "seed": 1},
    ...     "fleet": [{"vessel": "mariner", "count": 50,
    ...                "controller": {"type": "heading_pid", "heading_deg": 10.0},
    ...                "disperse": {"params.Nr": {"normal_relative": 0.1}}}],
    ...     "metrics": [{"name": "peak_r_deg", "signal": "r_deg", "reduce": "max_abs"}],
    ...     "criteria": [{"name": "gentle", "expr": "peak_r_deg < 5.0"}]})
    >>> len(s["table"]["params.Nr"]), s["units"]["peak_r_deg"], s["statistics"]["criteria"][0]["failures"]
    (50, 'deg', 0)
    """
    out_s = None if out is None else os.fspath(out)
    res_s = None if results is None else os.fspath(results)
    if isinstance(scenario, dict):
        text = _native.scenario_json_to_toml(json.dumps(scenario, default=_encode))
        summary = _native.run_scenario_text(text, "<dict>", out_s, overwrite, threads, seed, res_s)
    else:
        summary = _native.run_scenario_file(os.fspath(scenario), out_s, overwrite, threads, seed, res_s)
    stats = summary.pop("statistics_json", None)
    if stats is not None:
        summary["statistics"] = json.loads(stats)
    if summary.get("table") is None:
        summary.pop("table", None)
    return summary
