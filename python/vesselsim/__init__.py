"""vesselsim: guidance and control simulation of marine craft (Fossen).

The engine is Rust (``vesselsim._native``); this package wraps it with documented, typed Python.

Examples
--------
>>> import vesselsim
>>> "mariner" in vesselsim.vessels()
True
>>> fleet = vesselsim.Fleet("mariner", n=4, dt=0.1)
>>> fleet.state.shape
(4, 7)
>>> fleet.step(u=[0.1], steps=10)
>>> round(fleet.t, 6)
1.0
"""

from __future__ import annotations

from vesselsim import _native, distributed, env, plot
from vesselsim._fleet import Fleet
from vesselsim._history import History
from vesselsim._results import RunSummary, read_results, summarise
from vesselsim._scenario import demo_scenario, run_scenario
from vesselsim._trial import identify_nomoto, trial
from vesselsim.exceptions import ParameterError, ScenarioError, VesselsimError
from vesselsim.mcap_io import mcap_topics, read_mcap, read_mcap_metadata, to_dataframe

__version__: str = _native.__version__

__all__ = [
    "Fleet",
    "History",
    "ParameterError",
    "RunSummary",
    "ScenarioError",
    "VesselsimError",
    "bench",
    "catalogue",
    "demo_scenario",
    "describe",
    "distributed",
    "env",
    "identify_nomoto",
    "plot",
    "mcap_topics",
    "read_mcap",
    "read_mcap_metadata",
    "read_results",
    "run_scenario",
    "summarise",
    "to_dataframe",
    "trial",
    "vessels",
]


def vessels() -> list[str]:
    """Names of the models in the library.

    Examples
    --------
    >>> "mariner" in vessels()
    True
    """
    return _native.vessels()


def describe(name: str, **params: float) -> dict:
    """Describe model ``name``: states, inputs (names, units, limits), typed roles, nominal state
    and commands, and every parameter (value, unit, range, shape, description).

    Parameters
    ----------
    name : str
        Model name, one of :func:`vessels`.
    **params
        Model parameters (e.g. ``u0=8.0`` for the Mariner's nominal speed, m/s).

    Returns
    -------
    dict
        Keys ``name``, ``description``, ``states``, ``inputs`` (lists of dicts with ``name``,
        ``unit``, ``description``, ``limits``), ``state_names``, ``input_names``,
        ``nominal_state``, ``nominal_input`` (the commands a new fleet holds), ``rudder``,
        ``shaft`` and ``stern_plane`` (``{"command": input, "state": state or None}`` or None),
        ``cushion`` (an SES's vent and pressure), ``dynamics`` (for a model that states them,
        e.g. ``rigid_body``: ``mass``, ``damping``, ``quadratic_damping``, ``coriolis``,
        ``actuators`` (6 x m), ``inputs`` and ``restoring``, what ``pid6``, ``joystick`` and the
        model-based laws design on), ``length`` (m),
        ``nominal_speed`` (m/s) and ``parameters`` (``{name: {"value", "unit", "range",
        "shape", "optional", "description"}}``; a vector or matrix value is an array).

    Raises
    ------
    ValueError
        Unknown model or invalid parameter.

    Examples
    --------
    >>> d = describe("mariner")
    >>> d["state_names"]
    ['u', 'v', 'r', 'x', 'y', 'psi', 'delta']
    >>> d["inputs"][0]["unit"]
    'rad'
    >>> d["rudder"], d["length"]
    ({'command': 'delta_c', 'state': 'delta'}, 160.93)
    >>> d["parameters"]["Nr"]["value"], d["parameters"]["Nr"]["unit"]
    (-0.00166, '-')
    >>> describe("rigid_body")["parameters"]["added_mass"]["shape"]
    [6, 6]
    """
    return _native.describe(name, params or None)


def catalogue() -> dict:
    """Every model, controller and disturbance with its parameters (as ``vesselsim list --json``)."""
    import json

    return json.loads(_native.catalogue_json())


def bench(
    vessel: str = "mariner",
    vessels: int = 10_000,
    steps: int = 1_000,
    threads: int | None = None,
    integrator: str = "rk4",
    dt: float = 0.1,
) -> dict:
    """Measure stepping throughput, as ``vesselsim bench --json``.

    Returns
    -------
    dict
        ``vessel_steps_per_s``, ``ns_per_vessel_step``, ``wall_s``, ``threads`` and the inputs.
    """
    import json

    return json.loads(_native.bench(vessel, vessels, steps, threads, integrator, dt))
