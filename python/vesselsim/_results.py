"""Campaign results: the table of one row per vessel as a pandas DataFrame, and its statistics."""

from __future__ import annotations

import os
from typing import Any, Optional, Union

import numpy as np

from vesselsim import _native


class RunSummary(dict):  # type: ignore[type-arg]
    """The summary of a run: a dict (``vessels``, ``steps``, ``wall_s``, ``diverged``, ...) with,
    for a campaign, :attr:`results` (the results table as a pandas DataFrame) and
    :attr:`statistics`."""

    @property
    def results(self) -> Any:
        """The results table (pandas DataFrame, one row per vessel; units in ``.attrs["units"]``,
        roles in ``.attrs["roles"]``), or None for a run without metrics, criteria or results."""
        table = self.get("table")
        if table is None:
            return None
        return _frame(table, self.get("units", {}), self.get("roles", {}))

    @property
    def statistics(self) -> Optional[dict[str, Any]]:
        """Per metric mean, std, p5, p50, p95, p99, min, max; per criterion the failures, their
        probability and its 95 % Clopper-Pearson interval ``ci95``."""
        return self.get("statistics")


def _frame(table: dict[str, Any], units: dict[str, str], roles: dict[str, str]) -> Any:
    import pandas as pd  # type: ignore[import-untyped]

    df = pd.DataFrame(table)
    df.attrs["units"] = dict(units)
    df.attrs["roles"] = dict(roles)
    return df


def read_results(path: Union[str, "os.PathLike[str]"]) -> Any:
    """Read a results table written by a campaign (``.parquet`` or ``.csv``) as a DataFrame.

    Parquet keeps each column's unit and role (``df.attrs["units"]``, ``df.attrs["roles"]``); a
    CSV has neither, so :func:`summarise` then treats float columns after the samples as
    metrics only if told by ``roles``.
    """
    import pandas as pd  # type: ignore[import-untyped]

    p = os.fspath(path)
    if p.endswith(".parquet"):
        import pyarrow.parquet as pq  # type: ignore[import-untyped]

        schema = pq.read_schema(p)
        df = pd.read_parquet(p)
        meta = {f.name: f.metadata or {} for f in schema}
        df.attrs["units"] = {k: v.get(b"unit", b"").decode() for k, v in meta.items()}
        df.attrs["roles"] = {k: v.get(b"role", b"").decode() for k, v in meta.items()}
        return df
    if p.endswith(".csv"):
        text = ["fleet", "status", "diverged_reason"]
        df = pd.read_csv(p, keep_default_na=False, na_values=[""], dtype={c: str for c in text})
        for c in text:
            df[c] = df[c].fillna("")
        return df
    raise ValueError(f"{p}: give a .parquet or .csv path")


def _quantile(s: "np.ndarray", p: float) -> float:
    # linear interpolation between order statistics, as the engine computes them
    return float(np.quantile(s, p)) if len(s) else float("nan")


def summarise(df: Any, roles: Optional[dict[str, str]] = None) -> dict[str, Any]:
    """Statistics of a results table, as a run's ``statistics``: per metric (columns with role
    ``metric``) n, mean, std, p5, p50, p95, p99, min, max; per criterion (role ``criterion``) the
    failures (a diverged vessel fails every criterion), their probability and the 95 %
    Clopper-Pearson interval.

    ``roles`` (column -> role) defaults to ``df.attrs["roles"]``.
    """
    roles = dict(roles if roles is not None else df.attrs.get("roles", {}))
    units = df.attrs.get("units", {})
    if not roles:
        raise ValueError("no column roles: pass roles= or a DataFrame from run_scenario/read_results (Parquet)")
    failed = (df["status"] != "ok").to_numpy() if "status" in df else np.zeros(len(df), dtype=bool)
    metrics = []
    for name, role in roles.items():
        if role != "metric":
            continue
        v = df[name].to_numpy(dtype=float)
        s = np.sort(v[~np.isnan(v)])
        n = len(s)
        metrics.append(
            {
                "name": name,
                "unit": units.get(name, ""),
                "n": n,
                "mean": float(s.mean()) if n else float("nan"),
                "std": float(s.std(ddof=1)) if n > 1 else float("nan"),
                "p5": _quantile(s, 0.05),
                "p50": _quantile(s, 0.5),
                "p95": _quantile(s, 0.95),
                "p99": _quantile(s, 0.99),
                "min": float(s[0]) if n else float("nan"),
                "max": float(s[-1]) if n else float("nan"),
            }
        )
    criteria = []
    for name, role in roles.items():
        if role != "criterion":
            continue
        passed = df[name].to_numpy(dtype=bool)
        n = len(passed)
        k = int((~passed | failed).sum())
        lo, hi = _native.clopper_pearson(k, n, 0.95)
        criteria.append(
            {"name": name, "n": n, "failures": k, "probability": k / n if n else float("nan"), "ci95": [lo, hi]}
        )
    return {"vessels": len(df), "diverged": int(failed.sum()), "metrics": metrics, "criteria": criteria}
