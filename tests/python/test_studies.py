"""The studies the shipped campaign files run, end to end: the Mariner autopilot in a seaway, the
supply vessel's DP capability grid and the Esso Osaka's sensitivity to its estimated coefficients."""

import itertools
import os

import numpy as np
import pandas as pd
import pytest

import vesselsim

SCENARIOS = os.path.join(os.path.dirname(__file__), "..", "..", "scenarios")


def shipped(name):
    return os.path.join(SCENARIOS, name)


def rank_correlation(a, b):
    ra, rb = pd.Series(a).rank().to_numpy(), pd.Series(b).rank().to_numpy()
    return float(np.corrcoef(ra, rb)[0, 1])


def test_autopilot_robustness_in_a_seaway(tmp_path):
    path = shipped("mariner_seaway_robustness.toml")
    # the whole study: 10,000 ships in their own seas (about three minutes on two cores)
    s = vesselsim.run_scenario(path, record=False, results=tmp_path / "sea.parquet")
    df = s.results
    assert len(df) == 10_000 and list(df["index"]) == list(range(10_000))
    targets = [
        "params.Nr", "params.Nv", "params.Yv", "initial.psi_deg", "disturbances.0.hs",
        "disturbances.0.direction_deg", "disturbances.1.speed", "disturbances.1.direction_deg",
    ]
    metrics = ["overshoot_deg", "settling_s", "rms_rudder_deg", "max_rudder_rate_deg_s"]
    assert list(df.columns) == ["fleet", "index", *targets, *metrics, "small_overshoot", "status", "diverged_t",
                                "diverged_reason"]
    assert (df["status"] == "ok").all()
    assert df["disturbances.0.hs"].between(1.0, 4.0).all()
    assert df["disturbances.0.direction_deg"].between(0.0, 360.0).all()
    # the normal 10 % dispersions have their spread
    for p in ["params.Nr", "params.Nv", "params.Yv"]:
        rel = df[p] / df[p].median() - 1.0
        assert 0.09 < rel.std() < 0.11, p
    # every vessel drew its own sea: the higher the waves, the busier the rudder (the course change
    # and the current account for most of the RMS)
    hs, rms = df["disturbances.0.hs"], df["rms_rudder_deg"]
    assert rms[hs > 3.0].mean() > 1.1 * rms[hs < 2.0].mean()
    # the steering machine's 5 deg/s rate limit bounds the rudder rate, and the waves reach it
    assert df["max_rudder_rate_deg_s"].max() <= 5.0 * (1 + 1e-12)
    assert df["max_rudder_rate_deg_s"].median() > 4.0
    assert (df["small_overshoot"] == (df["overshoot_deg"] < 10.0)).all()
    crit = s.statistics["criteria"][0]
    assert crit["name"] == "small_overshoot" and crit["n"] == 10_000
    assert crit["failures"] == int((~df["small_overshoot"]).sum())
    assert crit["ci95"][0] <= crit["probability"] <= crit["ci95"][1]
    pd.testing.assert_frame_equal(vesselsim.read_results(tmp_path / "sea.parquet"), df, check_dtype=False)
    # a shard of the study is its rows, bit for bit
    part = vesselsim.run_scenario(path, shard=(2, 50), record=False).results
    pd.testing.assert_frame_equal(part, df.iloc[200:400].reset_index(drop=True), check_exact=True)
    # any ship again, alone and bit-identical, with every step in its log
    again = vesselsim.run_scenario(path, only=[4711], out=tmp_path / "case.mcap")
    row = again.results.iloc[0]
    for c in [*targets, *metrics]:
        assert row[c] == df[c][4711], c
    log = vesselsim.read_mcap(tmp_path / "case.mcap")
    assert len(log["/mariner/vessel_4711/state"]["t"]) == 3001


def test_dp_capability_grid(tmp_path):
    s = vesselsim.run_scenario(shipped("supply_dp_capability.toml"), record=False, results=tmp_path / "dp.parquet")
    df = s.results
    d, v = "disturbances.0.direction_deg", "disturbances.0.speed"
    assert len(df) == 108 and (df["status"] == "ok").all()
    # the full factorial: every (direction, speed) pair exactly once
    cases = set(zip(df[d], df[v]))
    assert cases == set(itertools.product([10.0 * k for k in range(36)], [0.25, 0.5, 0.75]))
    ex = df.pivot(index=d, columns=v, values="max_excursion_m")
    # a linear hull under linear control: the excursion grows with the current, nearly in
    # proportion (the thrusters' |n| n through first-order shafts bends it by under 1 %)
    assert (ex[0.25] < ex[0.5]).all() and (ex[0.5] < ex[0.75]).all()
    np.testing.assert_allclose(ex[0.5] / ex[0.25], 2.0, rtol=0.01)
    np.testing.assert_allclose(ex[0.75] / ex[0.25], 3.0, rtol=0.01)
    # a beam current pushes the hull further than a head or following one
    for speed in [0.25, 0.5, 0.75]:
        assert ex.loc[90.0, speed] > 1.5 * ex.loc[0.0, speed]
        assert ex.loc[270.0, speed] > 1.5 * ex.loc[180.0, speed]
    # port and starboard currents mirror each other on the symmetric hull
    np.testing.assert_allclose(ex.loc[90.0], ex.loc[270.0], rtol=1e-9)
    assert df["within_2m"].all()
    assert s.statistics["criteria"][0]["failures"] == 0


def test_dispersed_tanker_turning_circles(tmp_path):
    path = shipped("tanker_turning_dispersed.toml")
    s = vesselsim.run_scenario(path, results=tmp_path / "turns.parquet")
    df = s.results
    assert len(df) == 200 and (df["status"] == "ok").all()
    assert df["params.depth"].between(25.0, 100.0).all()
    assert df.attrs["units"]["tactical_diameter"] == "m" and df.attrs["units"]["tactical_diameter_L"] == "L"
    # shallow water widens the turn: the tactical diameter falls with depth
    assert rank_correlation(df["params.depth"], df["tactical_diameter"]) < -0.5
    np.testing.assert_allclose(df["tactical_diameter_L"], df["tactical_diameter"] / 304.8, rtol=1e-15)
    # the IMO criteria are the figures' comparisons; the statistics count them
    assert (df["imo_tactical_diameter"] == (df["tactical_diameter_L"] < 5.0)).all()
    assert (df["imo_advance"] == (df["advance_L"] < 4.5)).all()
    crit = {c["name"]: c for c in s.statistics["criteria"]}
    assert crit["imo_advance"]["failures"] == int((~df["imo_advance"]).sum())
    # a deep-water row is the single trial of that ship
    deep = int(df["params.depth"].idxmax())
    one = vesselsim.trial("turn", vessel="tanker", rudder_deg=10.0, duration=1200.0,
                          params={k[len("params."):]: float(df[k][deep]) for k in df.columns if k.startswith("params.")})
    assert one["tactical_diameter"] == df["tactical_diameter"][deep]


def test_esso_osaka_estimated_coefficients(tmp_path):
    s = vesselsim.run_scenario(shipped("esso_osaka_estimated_coefficients.toml"), record=False,
                               results=tmp_path / "esso.parquet")
    df = s.results
    assert len(df) == 400 and (df["status"] == "ok").all()
    guesses = ["params.KT", "params.k", "params.CR", "params.w"]
    nominal = {"params.KT": 0.59, "params.k": 0.95, "params.CR": 0.00226, "params.w": 0.2}
    for p in guesses:
        assert df[p].between(0.8 * nominal[p], 1.2 * nominal[p]).all(), p
    # the nominal ship's tactical diameter is 891.65 m (abkowitz_esso_osaka.md §9.2); the guesses
    # spread it by more than +-5 % around that
    td = df["tactical_diameter"]
    assert abs(td.median() / 891.649925020556 - 1.0) < 0.03
    assert td.quantile(0.95) / td.quantile(0.05) > 1.2
    # the race factor k (how much of the propeller race reaches the rudder) drives the turn: the
    # more flow over the rudder, the tighter the circle; the thrust coefficient next; the
    # resistance and the wake fraction matter little
    corr = {p: rank_correlation(df[p], td) for p in guesses}
    assert corr["params.k"] < -0.7, corr
    assert corr["params.k"] < corr["params.KT"] < -0.3, corr
    assert abs(corr["params.CR"]) < 0.25 and abs(corr["params.w"]) < 0.25, corr
    # every ship turns well inside the IMO limits (tactical diameter < 5 L, advance < 4.5 L)
    assert df["imo_tactical_diameter"].all() and df["imo_advance"].all()
