"""Scenario runs from Python."""

from __future__ import annotations

import json
import math
import os
from typing import Optional, Union

from vesselsim import _native, env
from vesselsim._results import RunSummary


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
    only: Optional[list[int]] = None,
    shard: Optional[tuple[int, int]] = None,
    record: bool = True,
) -> RunSummary:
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
    only : list of int, optional
        Run only these rows of the campaign (fleets in order, then index; for one fleet the
        vessel index), each bit-identical to its row in the full campaign.
    shard : (k, n), optional
        Run the k-th (1-based) of n contiguous parts of the rows; the parts' tables concatenated
        equal the whole campaign's table.
    record : bool, default True
        False: write no MCAP log, even where ``[record] path`` asks for one.

    Returns
    -------
    RunSummary
        A dict: ``vessels``, ``steps``, ``t_end``, ``wall_s``, ``vessel_steps_per_s``,
        ``diverged`` (list of (fleet, index, t, reason)), ``diverged_count``, ``output``,
        ``messages``; for a campaign (``[[metrics]]``, ``[[criteria]]`` or a results table) also
        ``results_path`` (the table written, or None), ``table`` (column name -> numpy array or
        list of str), ``units``, ``roles`` and ``statistics`` (per metric mean, std, p5, p50,
        p95, p99, min, max; per criterion failures, probability and its 95 % Clopper-Pearson
        interval ``ci95``). ``.results`` is the table as a pandas DataFrame.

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
    >>> df = s.results
    >>> len(df), df.attrs["units"]["peak_r_deg"], s.statistics["criteria"][0]["failures"]
    (50, 'deg', 0)
    """
    out_s = None if out is None else os.fspath(out)
    res_s = None if results is None else os.fspath(results)
    sel = (None if only is None else [int(i) for i in only], None if shard is None else (int(shard[0]), int(shard[1])))
    if isinstance(scenario, dict):
        text, origin = scenario_source(scenario)
        summary = _native.run_scenario_text(text, origin, out_s, overwrite, threads, seed, res_s, *sel, record)
    else:
        summary = _native.run_scenario_file(os.fspath(scenario), out_s, overwrite, threads, seed, res_s, *sel, record)
    return _summary(summary)


def _check_values(obj: object, path: str) -> None:
    """Reject what TOML cannot hold, naming the key path in the user's dict: None, NaN/inf,
    integers beyond 64 bits, non-string keys."""
    from vesselsim.exceptions import ScenarioError

    where = path or "<dict>"
    if obj is None:
        raise ScenarioError(f"<dict>: {where}: None is not a scenario value (leave the key out for its default)")
    if isinstance(obj, bool) or isinstance(obj, (str, env.Disturbance)):
        return
    if isinstance(obj, float):
        if not math.isfinite(obj):
            raise ScenarioError(f"<dict>: {where}: {obj} is not a finite number")
        return
    if isinstance(obj, int):
        if not -(2**63) <= obj < 2**63:
            raise ScenarioError(f"<dict>: {where}: {obj} is beyond the 64-bit integer range")
        return
    if isinstance(obj, dict):
        for k, v in obj.items():
            if not isinstance(k, str):
                raise ScenarioError(f"<dict>: {where}: key {k!r} is not a string")
            _check_values(v, f"{path}.{k}" if path else k)
        return
    if isinstance(obj, (list, tuple)):
        for i, v in enumerate(obj):
            _check_values(v, f"{path}[{i}]")
        return
    raise ScenarioError(f"<dict>: {where}: a {type(obj).__name__} is not a scenario value "
                        "(numbers, strings, booleans, lists and dicts)")


def scenario_source(scenario: Union[str, "os.PathLike[str]", dict]) -> tuple[str, str]:
    """The TOML text of a scenario (a file path or a dict) and the name its errors give."""
    if isinstance(scenario, dict):
        _check_values(scenario, "")
        return _native.scenario_json_to_toml(json.dumps(scenario, default=_encode)), "<dict>"
    path = os.fspath(scenario)
    try:
        with open(path, encoding="utf-8") as f:
            return f.read(), path
    except OSError as e:
        from vesselsim.exceptions import ScenarioError

        raise ScenarioError(f"{path}: cannot read: {e}") from e


def run_scenario_source(text: str, origin: str, **kwargs: object) -> RunSummary:
    """Run a scenario given as TOML text (``origin`` names it in errors); the keywords of
    :func:`run_scenario`."""
    return _summary(_native.run_scenario_text(text, origin, **kwargs))  # type: ignore[arg-type]


def _summary(summary: dict) -> RunSummary:  # type: ignore[type-arg]
    stats = summary.pop("statistics_json", None)
    if stats is not None:
        summary["statistics"] = json.loads(stats)
    if summary.get("table") is None:
        summary.pop("table", None)
    return RunSummary(summary)
