"""Manoeuvring trials from Python and the console script (control.md §12)."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import vesselsim


def test_turning_circle_metrics_and_trajectory():
    tc = vesselsim.trial("turn", "mariner", rudder_deg=-35.0)
    # §12.1 port RK4 column, quoted to 6 digits
    assert tc["advance"] == pytest.approx(596.743, abs=5e-4)
    assert tc["transfer"] == pytest.approx(439.597, abs=5e-4)
    assert tc["tactical_diameter"] == pytest.approx(1070.34, abs=5e-3)
    assert tc["direction"] == -1.0 and tc["kind"] == "turn" and tc["vessel"] == "mariner"
    tr = tc["trajectory"]
    assert set(tr) == {"t", "x", "y", "psi", "u", "v", "r", "rudder_command", "rudder"}
    assert tr["t"].shape == (12001,) and tr["t"][-1] == pytest.approx(1200.0)
    np.testing.assert_allclose(tr["rudder_command"], np.radians(-35.0), rtol=1e-15)
    # the servo: 5 deg/s towards the command, never beyond the 35 deg asked for
    assert tr["rudder"][0] == 0.0 and np.all(np.abs(tr["rudder"]) <= np.radians(35.0) * (1 + 1e-12))


def test_zigzag_reports_the_fitted_nomoto_model():
    zz = vesselsim.trial("zigzag", rudder_deg=10.0, duration=1000.0, integrator="euler")
    assert zz["first_overshoot_deg"] == pytest.approx(4.99135, abs=5e-6)   # §12.2, Euler column
    assert zz["executes"][:3] == pytest.approx([0.0, 30.1, 120.5], abs=1e-9)
    assert 0.01 < zz["nomoto"]["k"] < 0.2 and 10.0 < zz["nomoto"]["t"] < 200.0
    assert 0.0 < zz["norrbin_p"] < 1.0


def test_imo_verdict_and_errors():
    r = vesselsim.trial("imo")
    verdict = {c["name"]: c["pass"] for c in r["criteria"]}
    assert verdict["turning ability: tactical diameter"] is False
    assert sum(verdict.values()) == 5 and "trajectory" not in r
    assert r["length"] == pytest.approx(160.93) and r["speed"] == pytest.approx(7.7175)
    with pytest.raises(ValueError, match="no rudder command"):
        vesselsim.trial("turn", "supply")
    with pytest.raises(ValueError, match="no length for 'nomoto1'"):
        vesselsim.trial("imo", "nomoto1", duration=10.0)
    assert vesselsim.trial("imo", "naval_vessel_rudder", duration=10.0)["length"] == 51.5
    with pytest.raises(ValueError, match="allowed turn, zigzag, stop, pullout, spiral, bech, stability, imo"):
        vesselsim.trial("crash")
    with pytest.raises(ValueError, match="inputs.n_rpm"):
        vesselsim.trial("turn", "tanker", inputs={"n_rpm": 70.0})
    # the tanker steers at most 10 deg: more is refused, and its default turn is at 10 deg
    with pytest.raises(vesselsim.ParameterError, match="20.0000 deg is beyond the rudder limits"):
        vesselsim.trial("turn", "tanker", rudder_deg=20.0, duration=600.0)
    t = vesselsim.trial("turn", "tanker", duration=600.0)
    assert t["rudder_deg"] == 10.0
    assert np.max(np.abs(t["trajectory"]["rudder"])) == pytest.approx(np.radians(10.0), rel=1e-12)


def test_stopping_tests():
    # control.md §12.7: tanker crash stop from 8.23 m/s in 200 m of water, RK4 0.5 s
    s = vesselsim.trial("stop", "tanker", dt=0.5, params={"depth": 200.0}, initial={"u": 8.23})
    assert s["track_reach"] == pytest.approx(2728.86, rel=0.01)
    assert s["lateral_deviation"] == pytest.approx(114.44, rel=0.01)
    assert s["track_reach_lengths"] == pytest.approx(8.953, abs=5e-4)
    assert s["trajectory"]["u"][-1] < 0.05
    # an inertia stop (engine stopped) takes longer and goes further
    inertia = vesselsim.trial("stop", "tanker", dt=0.5, shaft=0.0, u_stop=2.0, duration=3000.0)
    crash = vesselsim.trial("stop", "tanker", dt=0.5, u_stop=2.0)
    assert inertia["track_reach"] > crash["track_reach"]
    with pytest.raises(ValueError, match="no shaft command"):
        vesselsim.trial("stop", "mariner")


def test_pullout_and_spiral():
    p = vesselsim.trial("pullout", rudder_deg=20.0, dt=0.2)   # §12.6, Mariner
    assert p["starboard"]["r_end_deg_s"] == pytest.approx(0.169468, abs=5e-7)
    assert p["port"]["r_end_deg_s"] == pytest.approx(0.169325, abs=5e-7)
    assert abs(p["residual_difference_deg_s"]) < 1e-3      # one residual rate: stable
    # a stable ship's spiral is single-valued: the same rate on the way down and back up
    s = vesselsim.trial("spiral", rudder_deg=20.0, hold=1500.0)
    pts = s["points"]
    assert len(pts) == 33 and pts[0]["rudder_deg"] == 20.0 and pts[16]["rudder_deg"] == -20.0
    for a, b in zip(pts[:16], pts[::-1][:16]):
        assert a["rudder_deg"] == b["rudder_deg"] and a["r_deg_s"] == pytest.approx(b["r_deg_s"], abs=1e-6)
    r = [p["r_deg_s"] for p in pts[:17]]
    assert all(x > y for x, y in zip(r, r[1:])), "monotone: more starboard rudder, more starboard yaw"
    custom = vesselsim.trial("spiral", angles_deg=[5, -5], hold=800.0)
    assert [p["rudder_deg"] for p in custom["points"]] == [5.0, -5.0]


def test_cli_trial(tmp_path):
    exe = os.path.join(os.path.dirname(sys.executable), "vesselsim")
    # a reader that stops early (`vesselsim list --json | head -1`) ends the output quietly, no
    # panic: the listing (~100 kB) is larger than a pipe's buffer (64 kB), so the writer meets
    # the closed pipe
    p = subprocess.Popen([exe, "list", "--json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "{"
    p.stdout.close()
    err = p.stderr.read()
    assert p.wait(timeout=30) == 0 and "panicked" not in err, err
    r = subprocess.run([exe, "trial", "imo", "--json"], check=True, capture_output=True, text=True)
    report = json.loads(r.stdout)
    assert [c["pass"] for c in report["criteria"]] == [True, False, True, True, True, True]
    out = tmp_path / "zz.csv"
    r = subprocess.run([exe, "trial", "zigzag", "--rudder-deg", "20", "--csv", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "first overshoot" in r.stdout and out.exists()
    rows = np.loadtxt(out, delimiter=",", skiprows=1)
    assert rows.shape == (10001, 9) and np.max(rows[:, 3]) > 20.0
    r = subprocess.run([exe, "trial", "spiral", "--angles-deg", "10,-10", "--hold", "600", "--json"],
                       check=True, capture_output=True, text=True)
    pts = json.loads(r.stdout)["points"]
    assert [p["rudder_deg"] for p in pts] == [10.0, -10.0] and pts[0]["r_deg_s"] > 0 > pts[1]["r_deg_s"]


def test_straight_line_stability():
    m = vesselsim.trial("stability", "mariner")   # §12.10: stable, Nomoto 0.184992 / 117.978 s
    assert m["stable"] is True and m["k"] == pytest.approx(0.184992, abs=5e-7)
    assert m["t1"] == pytest.approx(117.978, abs=5e-4)
    t = vesselsim.trial("stability", "tanker", params={"depth": 200.0})
    assert t["stable"] is False and t["u0"] == pytest.approx(8.18, abs=5e-3)
    assert t["t1"] == pytest.approx(-380.03, abs=5e-3)


def test_bech_reverse_spiral():
    t = vesselsim.trial("bech", "tanker", params={"depth": 200.0})   # §12.5 (starboard-positive)
    assert len(t["folds"]) == 2
    assert t["loop_width_deg"] == pytest.approx(0.818206, abs=5e-7)
    assert t["loop_centre_deg"] == pytest.approx(0.513384, abs=5e-7)
    m = vesselsim.trial("bech", "mariner", angles_deg=[-0.1, 0.0, 0.1])
    assert [round(p["rudder_deg"], 3) for p in m["points"]] == [-1.693, -1.108, -0.531] and m["folds"] == []


def test_identify_nomoto_from_trial_data():
    # §12.9: the Mariner's 5 deg step (Euler 0.1 s, t <= 199.9 s, r in deg/s): K 0.0906973, T 22.6364
    run = vesselsim.trial("turn", rudder_deg=5.0, duration=199.9, integrator="euler")["trajectory"]
    f = vesselsim.identify_nomoto(run["t"], np.degrees(run["r"]), 5.0, method="step")
    assert f["k"] == pytest.approx(0.0906973, abs=5e-8) and f["t"] == pytest.approx(22.6364, abs=5e-5)
    # 20/20 zig-zag, RK4, 800 s, actual rudder: T 23.2725, K 0.0360561 (discrete), 23.3475 (continuous)
    zz = vesselsim.trial("zigzag", rudder_deg=20.0, duration=800.0)["trajectory"]
    d = vesselsim.identify_nomoto(zz["t"], zz["r"], zz["rudder"])
    assert d["t"] == pytest.approx(23.2725, abs=5e-5) and d["k"] == pytest.approx(0.0360561, abs=5e-8)
    assert d["abc"][0] == pytest.approx(0.995712, abs=5e-7)
    c = vesselsim.identify_nomoto(zz["t"], zz["r"], zz["rudder"], method="continuous")
    assert c["t"] == pytest.approx(23.3475, abs=5e-5)
    with pytest.raises(ValueError, match="lengths"):
        vesselsim.identify_nomoto(zz["t"], zz["r"][:-1], zz["rudder"])
    with pytest.raises(ValueError, match="one rudder step"):
        vesselsim.identify_nomoto(run["t"], run["r"], [1.0, 2.0], method="step")
    with pytest.raises(ValueError, match="equally spaced"):
        vesselsim.identify_nomoto(np.r_[0.0, 0.1, 0.3, 0.4], np.zeros(4), np.ones(4))
