"""Campaigns on a Dask cluster: contiguous shards of a campaign's rows run as tasks.

Every draw of a campaign depends only on (seed, fleet group, vessel index, target), so shard
``k`` of ``n`` (``vesselsim run --shard k/n``) simulates its rows exactly as the whole campaign
does, and the shards' tables concatenated are the single-process table bit for bit. This module
schedules those shards on a ``dask.distributed`` client; a worker lost mid-campaign is Dask's to
handle (the scheduler reruns its shard elsewhere, and the table is unchanged). The engine
releases the GIL while it steps, so a worker thread stays responsive to its scheduler.

Install with ``pip install "vesselsim[dask]"``.

Example (a cluster is not started in doctests; ``tests/python/test_distributed.py`` runs this on a
2-worker ``LocalCluster``)::

    from dask.distributed import Client, LocalCluster
    import vesselsim

    client = Client(LocalCluster(n_workers=2, threads_per_worker=1))
    df = vesselsim.distributed.run_campaign("robustness.toml", client, shards=8)
    vesselsim.summarise(df)["criteria"]
"""

from __future__ import annotations

import hashlib
import os
import sys
from typing import Any, Callable, Optional, Union

from vesselsim import _native
from vesselsim._scenario import run_scenario_source, scenario_source

__all__ = ["run_campaign", "write_results"]

Progress = Union[bool, Callable[[int, int], None]]


def _shard_table(text: str, origin: str, k: int, n: int, seed: Optional[int], threads: Optional[int]) -> Any:
    """The results DataFrame of shard ``k`` of ``n`` (runs on a worker; no MCAP log)."""
    summary = run_scenario_source(text, origin, threads=threads, seed=seed, shard=(k, n), record=False)
    df = summary.results
    if df is None:
        raise ValueError(f"{origin}: not a campaign: give [[metrics]], [[criteria]] or [results]")
    return df


def run_campaign(
    scenario: Union[str, "os.PathLike[str]", dict],  # type: ignore[type-arg]
    client: Any,
    shards: Optional[int] = None,
    *,
    seed: Optional[int] = None,
    threads: Optional[int] = 1,
    results: Optional[Union[str, "os.PathLike[str]"]] = None,
    overwrite: bool = False,
    progress: Progress = True,
) -> Any:
    """Run a campaign as ``shards`` tasks on a Dask client and return its results table.

    Parameters
    ----------
    scenario : path or dict
        A campaign scenario (as for :func:`vesselsim.run_scenario`). It is read and validated
        here, and its text is sent to the workers, which need no shared file system. Its
        ``[record]`` log is not written (a shard returns only its table); rerun a case with
        ``vesselsim run --only I -o case.mcap`` to record it.
    client : dask.distributed.Client
        Where the shards run.
    shards : int, optional
        Number of contiguous parts of the rows, 1..rows (default: the client's worker threads).
    seed : int, optional
        Override of ``[simulation] seed``.
    threads : int or None, default 1
        Engine threads per shard. Dask runs one shard per worker thread, so 1 avoids
        oversubscription; None uses the scenario's ``threads`` (or all cores).
    results : path, optional
        Also write the table here (``.parquet`` or ``.csv``, atomically, as the CLI does).
    overwrite : bool, default False
        Replace an existing ``results`` file (else FileExistsError, before anything runs).
    progress : bool or callable, default True
        True: a line on stderr per completed shard; a callable gets (shards done, shards).

    Returns
    -------
    pandas.DataFrame
        One row per vessel, equal to ``vesselsim.run_scenario(scenario).results`` bit for bit
        (units and roles in ``.attrs``); :func:`vesselsim.summarise` gives its statistics.

    Raises
    ------
    ValueError
        An invalid scenario (file, line and key named), or ``shards`` outside 1..rows.
    """
    import pandas as pd  # type: ignore[import-untyped]
    from distributed import as_completed  # type: ignore[import-untyped]

    text, origin = scenario_source(scenario)
    rows = _native.scenario_rows(text, origin)
    if shards is None:
        shards = max(1, sum(client.nthreads().values()))
    if isinstance(shards, bool) or not isinstance(shards, int):
        raise TypeError(f"shards must be a whole number, not {type(shards).__name__}")
    if not 1 <= shards <= rows:
        raise ValueError(f"shards = {shards} out of range 1..{rows} (the campaign's rows)")
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int) or threads < 1):
        raise ValueError(f"threads = {threads!r}: give a whole number >= 1 or None")
    if results is not None:
        _check_results_path(os.fspath(results), overwrite)
    digest = hashlib.sha256(f"{text}\0{origin}\0{seed}\0{threads}".encode()).hexdigest()[:16]
    futures = [
        client.submit(_shard_table, text, origin, k, shards, seed, threads, key=f"vesselsim-shard-{k}-of-{shards}-{digest}")
        for k in range(1, shards + 1)
    ]
    try:
        done = 0
        for _ in as_completed(futures):
            done += 1
            if callable(progress):
                progress(done, shards)
            elif progress:
                print(f"vesselsim.distributed: {done}/{shards} shards done", file=sys.stderr, flush=True)
        frames = client.gather(futures)
    except BaseException:
        client.cancel(futures)
        raise
    df = pd.concat(frames, ignore_index=True)
    df.attrs["units"] = dict(frames[0].attrs.get("units", {}))
    df.attrs["roles"] = dict(frames[0].attrs.get("roles", {}))
    if results is not None:
        write_results(df, results, overwrite=overwrite)
    return df


def _check_results_path(path: str, overwrite: bool) -> None:
    if not (path.endswith(".parquet") or path.endswith(".csv")):
        raise ValueError(f"results: '{path}': give a .parquet or .csv path")
    if os.path.exists(path) and not overwrite:
        raise FileExistsError(f"{path} exists (give overwrite=True to replace it)")


def write_results(df: Any, path: Union[str, "os.PathLike[str]"], overwrite: bool = False) -> None:
    """Write a results table as the engine does: Parquet with each column's unit and role in its
    field metadata (read back by :func:`vesselsim.read_results`), or CSV; written to a temporary
    file and renamed into place, so a killed writer leaves nothing under ``path``."""
    p = os.fspath(path)
    _check_results_path(p, overwrite)
    tmp = f"{p}.tmp-{os.getpid()}"
    try:
        if p.endswith(".parquet"):
            import pyarrow as pa  # type: ignore[import-untyped]
            import pyarrow.parquet as pq  # type: ignore[import-untyped]

            table = pa.Table.from_pandas(df, preserve_index=False)
            units, roles = df.attrs.get("units", {}), df.attrs.get("roles", {})
            fields = [
                f.with_metadata({b"unit": units.get(f.name, "").encode(), b"role": roles.get(f.name, "").encode()})
                for f in table.schema
            ]
            table = pa.Table.from_arrays(table.columns, schema=pa.schema(fields))
            pq.write_table(table, tmp)
        else:
            out = df.copy()
            for c in out.columns:
                if out[c].dtype == bool:  # as the engine writes them
                    out[c] = out[c].map({True: "true", False: "false"})
            out.to_csv(tmp, index=False)
        os.replace(tmp, p)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
