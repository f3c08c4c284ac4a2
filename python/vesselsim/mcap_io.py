"""Read vesselsim MCAP logs into numpy arrays and pandas DataFrames."""

from __future__ import annotations

import json
import os
from collections import defaultdict
from typing import Union

import numpy as np

PathLike = Union[str, "os.PathLike[str]"]


def _flatten(prefix: str, value, out: dict) -> None:
    if isinstance(value, dict):
        for k, v in value.items():
            _flatten(f"{prefix}.{k}" if prefix else k, v, out)
    elif isinstance(value, (int, float, bool)):
        out[prefix] = value


def read_mcap(path: PathLike) -> dict[str, dict[str, np.ndarray]]:
    """Read every JSON message of a vesselsim log into arrays per topic and field.

    Nested fields are flattened with dots (``pose.position.x``); each topic also gets
    ``log_time`` (s). ``/tf`` holds arrays of transforms and is returned with its per-message
    transform count only (``n_transforms``).

    Parameters
    ----------
    path : path
        The MCAP file.

    Returns
    -------
    dict
        ``{topic: {field: np.ndarray}}``, e.g. ``data["/mariner/vessel_0/state"]["psi"]``.
    """
    from mcap.reader import make_reader

    columns: dict[str, dict[str, list]] = defaultdict(lambda: defaultdict(list))
    with open(os.fspath(path), "rb") as f:
        reader = make_reader(f)
        for _schema, channel, message in reader.iter_messages(log_time_order=True):
            if channel.message_encoding != "json":
                continue
            obj = json.loads(message.data)
            cols = columns[channel.topic]
            cols["log_time"].append(message.log_time * 1e-9)
            if channel.topic == "/tf":
                cols["n_transforms"].append(len(obj.get("transforms", [])))
                continue
            flat: dict = {}
            _flatten("", obj, flat)
            for k, v in flat.items():
                cols[k].append(v)
    return {topic: {k: np.asarray(v) for k, v in cols.items()} for topic, cols in columns.items()}


def read_mcap_metadata(path: PathLike) -> dict[str, dict[str, str]]:
    """The MCAP metadata records of a log, by name (vesselsim writes ``vesselsim``: scenario,
    seed, version, dt, integrator, ...)."""
    from mcap.reader import make_reader

    with open(os.fspath(path), "rb") as f:
        reader = make_reader(f)
        return {m.name: dict(m.metadata) for m in reader.iter_metadata()}


def to_dataframe(path: PathLike, topic: str):
    """One topic of a log as a pandas DataFrame indexed by time ``t`` (s)."""
    import pandas as pd  # type: ignore[import-untyped]

    data = read_mcap(path)
    if topic not in data:
        raise ValueError(f"topic {topic!r} not in {os.fspath(path)}; topics: {sorted(data)}")
    df = pd.DataFrame(data[topic])
    if "t" in df:
        df = df.set_index("t")
    return df
