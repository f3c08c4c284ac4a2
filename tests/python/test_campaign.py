"""Monte Carlo campaigns from Python: dispersions, metrics, criteria, the results table."""

import math

import numpy as np
import pandas as pd
import pytest

import vesselsim


def campaign(count=40, **extra):
    sc = {
        "simulation": {"dt": 0.1, "duration": 30.0, "seed": 5},
        "fleet": [
            {
                "vessel": "mariner",
                "count": count,
                "controller": {"type": "heading_pid", "heading_deg": 20.0},
                "disperse": {
                    "params.Nr": {"normal_relative": 0.1},
                    "initial.psi_deg": {"uniform": [-5.0, 5.0]},
                },
            }
        ],
        "metrics": [
            {"name": "peak_r_deg", "signal": "r_deg", "reduce": "max_abs"},
            {"name": "err_end_deg", "signal": "heading_error_deg", "reduce": "final"},
        ],
        "criteria": [{"name": "gentle", "expr": "peak_r_deg < 0.3"}],
    }
    sc.update(extra)
    return sc


def test_table_has_a_row_per_vessel_with_samples_metrics_and_criteria():
    s = vesselsim.run_scenario(campaign())
    df = s.results
    assert isinstance(df, pd.DataFrame)
    assert len(df) == 40
    assert list(df.columns[:4]) == ["fleet", "index", "initial.psi_deg", "params.Nr"]
    assert df["initial.psi_deg"].between(-5.0, 5.0).all()
    assert (df["status"] == "ok").all()
    assert df.attrs["units"]["peak_r_deg"] == "deg" and df.attrs["units"]["initial.psi_deg"] == "deg"
    assert df.attrs["roles"]["gentle"] == "criterion" and df.attrs["roles"]["params.Nr"] == "sample"
    # the criterion column is the expression evaluated on the metric columns
    assert (df["gentle"] == (df["peak_r_deg"] < 0.3)).all()
    crit = s.statistics["criteria"][0]
    assert crit["failures"] == int((~df["gentle"]).sum())
    lo, hi = crit["ci95"]
    assert lo <= crit["probability"] <= hi
    m = {x["name"]: x for x in s.statistics["metrics"]}
    assert math.isclose(m["peak_r_deg"]["mean"], df["peak_r_deg"].mean(), rel_tol=1e-12)
    assert math.isclose(m["peak_r_deg"]["p50"], df["peak_r_deg"].median(), rel_tol=1e-12)
    # summarise() on the DataFrame gives the engine's statistics
    mine = vesselsim.summarise(df)
    for a, b in zip(mine["metrics"], s.statistics["metrics"]):
        assert a["name"] == b["name"] and a["n"] == b["n"]
        for k in ["mean", "std", "p5", "p50", "p95", "p99", "min", "max"]:
            assert math.isclose(a[k], b[k], rel_tol=1e-12, abs_tol=1e-15), (a["name"], k)
    assert mine["criteria"][0]["failures"] == crit["failures"]
    assert mine["criteria"][0]["ci95"] == pytest.approx(crit["ci95"], rel=1e-12)


def test_same_seed_same_table_other_seed_other_draws():
    a = vesselsim.run_scenario(campaign(count=10))["table"]
    b = vesselsim.run_scenario(campaign(count=10))["table"]
    c = vesselsim.run_scenario(campaign(count=10), seed=6)["table"]
    # a rerun of rows 3 and 8 alone is bit-identical to their campaign rows
    d = vesselsim.run_scenario(campaign(count=10), only=[3, 8]).results
    for col in ["params.Nr", "initial.psi_deg", "peak_r_deg", "err_end_deg"]:
        np.testing.assert_array_equal(d[col].to_numpy(), a[col][[3, 8]])
    assert list(d["index"]) == [3, 8]
    parts = [vesselsim.run_scenario(campaign(count=10), shard=(k, 3)).results for k in (1, 2, 3)]
    np.testing.assert_array_equal(pd.concat(parts)["peak_r_deg"].to_numpy(), a["peak_r_deg"])
    np.testing.assert_array_equal(a["params.Nr"], b["params.Nr"])
    np.testing.assert_array_equal(a["peak_r_deg"], b["peak_r_deg"])
    assert not np.array_equal(a["params.Nr"], c["params.Nr"])


def test_results_file_parquet_and_csv(tmp_path):
    pq = tmp_path / "r.parquet"
    s = vesselsim.run_scenario(campaign(count=12), results=pq)
    assert s["results_path"] == str(pq)
    df = vesselsim.read_results(pq)
    assert df.attrs["units"]["peak_r_deg"] == "deg"
    assert len(df) == 12
    np.testing.assert_array_equal(df["peak_r_deg"].to_numpy(), s["table"]["peak_r_deg"])
    import pyarrow.parquet as pyq

    field = pyq.read_schema(pq).field("peak_r_deg")
    assert field.metadata[b"unit"] == b"deg" and field.metadata[b"role"] == b"metric"
    csv = tmp_path / "r.csv"
    vesselsim.run_scenario(campaign(count=12), results=csv)
    np.testing.assert_allclose(pd.read_csv(csv)["peak_r_deg"], df["peak_r_deg"], rtol=1e-15)
    with pytest.raises(FileExistsError):
        vesselsim.run_scenario(campaign(count=12), results=csv)


def test_bad_campaign_is_a_value_error_naming_the_key():
    sc = campaign()
    sc["fleet"][0]["disperse"] = {"params.Nx": {"normal_relative": 0.1}}
    with pytest.raises(ValueError, match=r"fleet\[0\]\.disperse\.params\.Nx: unknown parameter"):
        vesselsim.run_scenario(sc)
