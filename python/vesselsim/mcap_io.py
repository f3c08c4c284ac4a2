"""Read vesselsim MCAP logs into numpy arrays and pandas DataFrames."""

from __future__ import annotations

import os
from typing import Optional, Sequence, Union

import numpy as np

from vesselsim import _native

PathLike = Union[str, "os.PathLike[str]"]


def read_mcap(path: PathLike, topics: Optional[Sequence[str]] = None) -> dict[str, dict[str, np.ndarray]]:
    """Read a log's messages into arrays per topic and field (decoded in Rust, GIL released).

    Protobuf messages (vesselsim's default, Foxglove's well-known schemas and
    ``vesselsim.<model>.State``) are decoded with the schemas the file carries; JSON logs read
    the same way. Nested fields are flattened with dots (``pose.position.x``,
    ``heading_pid.psi_d``); a repeated field gives its length as ``n_<name>`` (``/tf``:
    ``n_transforms``); strings are skipped; booleans read as 0/1. Each topic also gets
    ``log_time`` (s since the Unix epoch: the scenario's ``start_time`` + t).

    Parameters
    ----------
    path : path
        The MCAP file.
    topics : sequence of str, optional
        Only these topics (the others are not decoded); a topic with no messages maps to ``{}``.

    Returns
    -------
    dict
        ``{topic: {field: np.ndarray}}``, e.g. ``data["/mariner/vessel_0/state"]["psi"]``.
    """
    if isinstance(topics, str):
        raise TypeError("topics: give a list of topic names, not one string")
    return _native.read_mcap(os.fspath(path), None if topics is None else list(topics))


def mcap_topics(path: PathLike) -> list[str]:
    """The topics of a log, from its summary (no message is read)."""
    from mcap.reader import make_reader

    with open(os.fspath(path), "rb") as f:
        summary = make_reader(f).get_summary()
    if summary is None:
        return []
    topics = set()
    for c in summary.channels.values():
        topics.add(c.topic)
        # a group's `states` channel reads as one `state` topic per vessel (the Rust reader's
        # `grouped_topics` rule)
        schema = summary.schemas.get(c.schema_id)
        name = schema.name if schema is not None else ""
        if (c.topic.endswith("/states") and name.startswith("vesselsim.") and name.endswith(".States")
                and "vessels" in c.metadata):
            prefix = c.topic[: -len("/states")]
            topics.update(f"{prefix}/vessel_{label}/state" for label in c.metadata["vessels"].split())
    return sorted(topics)


def read_mcap_metadata(path: PathLike) -> dict[str, dict[str, str]]:
    """The MCAP metadata records of a log, by name (vesselsim writes ``vesselsim``: scenario,
    seed, version, dt, integrator, ...)."""
    from mcap.reader import make_reader

    with open(os.fspath(path), "rb") as f:
        reader = make_reader(f)
        return {m.name: dict(m.metadata) for m in reader.iter_metadata()}


def to_dataframe(path: PathLike, topic: str):
    """One topic of a log as a pandas DataFrame indexed by time ``t`` (s); only that topic's
    messages are decoded."""
    import pandas as pd  # type: ignore[import-untyped]

    data = read_mcap(path, topics=[topic])
    if not data.get(topic):
        raise ValueError(f"topic {topic!r} not in {os.fspath(path)}; topics: {mcap_topics(path)}")
    df = pd.DataFrame(data[topic])
    if "t" in df:
        df = df.set_index("t")
    return df
