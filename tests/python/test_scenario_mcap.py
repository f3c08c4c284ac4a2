"""Scenario runs from Python, MCAP round trip with the `mcap` reader, and the CLI."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import vesselsim

DEG = math.pi / 180.0


def scenario(duration=20.0, every=10, count=3):
    return {
        "simulation": {"dt": 0.1, "duration": duration, "integrator": "rk4", "seed": 5},
        "fleet": [
            {
                "vessel": "mariner",
                "count": count,
                "initial": {"psi_deg": 10.0},
                "controller": {"type": "heading_pid", "heading_deg": 20.0},
                "disturbances": [{"type": "current", "speed": 0.5, "direction_deg": 90.0}],
            }
        ],
        "record": {"every": every, "topics": ["tf", "pose", "state", "scene", "location", "track"],
                   "precision": "double"},
    }


def test_run_scenario_dict_and_mcap_round_trip(tmp_path):
    out = tmp_path / "run.mcap"
    s = vesselsim.run_scenario(scenario(), out=out)
    assert s["vessels"] == 3 and s["steps"] == 200 and s["diverged_count"] == 0
    assert s["output"] == str(out) and out.exists()
    rows = 200 // 10 + 1
    # per row: a pose, state and location per vessel and one /tf; hulls and tracks once
    assert s["messages"] == rows * (3 * 3 + 1) + 2
    assert not [p for p in os.listdir(tmp_path) if "vesselsim-tmp" in p]

    data = vesselsim.read_mcap(out)
    per_vessel = {f"/mariner/vessel_{i}/{k}" for i in range(3) for k in ("pose", "state", "location")}
    assert set(data) == {"/tf", "/mariner/hulls", "/mariner/tracks", *per_vessel}
    assert vesselsim.mcap_topics(out) == sorted(data)
    st = data["/mariner/vessel_0/state"]
    assert len(st["t"]) == rows
    np.testing.assert_allclose(st["t"], np.arange(rows) * 1.0, atol=1e-12)
    # log times start at the default start time, 2025-01-01T00:00:00Z
    np.testing.assert_allclose(st["log_time"] - 1_735_689_600.0, st["t"], atol=1e-6)
    loc = data["/mariner/vessel_0/location"]
    assert abs(loc["latitude"][0] - 63.446827) < 0.05 and abs(loc["longitude"][0] - 10.421906) < 0.1
    np.testing.assert_allclose(loc["heading"], np.mod(st["psi"], 2 * np.pi), rtol=1e-15)
    assert list(data["/mariner/hulls"]["n_entities"]) == [3]
    only = vesselsim.read_mcap(out, topics=["/mariner/vessel_0/state"])
    assert list(only) == ["/mariner/vessel_0/state"]
    np.testing.assert_array_equal(only["/mariner/vessel_0/state"]["psi"], st["psi"])
    assert st["psi"][0] == pytest.approx(10.0 * DEG, rel=1e-15)
    assert st["u"][0] == 7.7175
    assert {"v", "r", "x", "y", "delta", "delta_c", "diverged", "heading_pid.psi_d", "current.speed"} <= set(st)
    assert st["current.speed"][0] == 0.5
    pose = data["/mariner/vessel_0/pose"]
    np.testing.assert_array_equal(pose["pose.position.x"], st["x"])
    np.testing.assert_array_equal(pose["pose.position.y"], st["y"])
    # orientation: yaw-only quaternion (w, z) = (cos psi/2, sin psi/2)
    np.testing.assert_allclose(pose["pose.orientation.w"], np.cos(st["psi"] / 2), atol=1e-15)
    np.testing.assert_allclose(pose["pose.orientation.z"], np.sin(st["psi"] / 2), atol=1e-15)
    assert list(data["/tf"]["n_transforms"]) == [4] * rows
    with pytest.raises(ValueError, match=r"topic '/nope' not in .*topics: \['/mariner/hulls'"):
        vesselsim.to_dataframe(out, "/nope")
    with pytest.raises(FileNotFoundError):
        vesselsim.read_mcap(tmp_path / "missing.mcap")

    # the same run through the Python Fleet gives the same final state
    f = vesselsim.Fleet("mariner", n=1, dt=0.1, seed=5)
    x0 = f.state
    x0[0, 5] = 10.0 * DEG
    f.set_state(x0)
    f.set_controller("heading_pid", heading_deg=20.0)
    f.add_disturbance("current", speed=0.5, direction_deg=90.0)
    f.step(steps=200)
    assert f.state[0, 5] == st["psi"][-1]
    assert f.state[0, 3] == st["x"][-1]

    meta = vesselsim.read_mcap_metadata(out)["vesselsim"]
    assert meta["seed"] == "5" and meta["version"] == vesselsim.__version__
    assert meta["integrator"] == "rk4" and "heading_pid" in meta["scenario"]


def test_existing_output_is_not_overwritten(tmp_path):
    out = tmp_path / "run.mcap"
    out.write_bytes(b"keep me")
    with pytest.raises(FileExistsError, match="--force / overwrite=True"):
        vesselsim.run_scenario(scenario(), out=out)
    assert out.read_bytes() == b"keep me"
    vesselsim.run_scenario(scenario(), out=out, overwrite=True)
    assert out.read_bytes()[:8] == b"\x89MCAP0\r\n"


def test_scenario_errors_name_the_key(tmp_path):
    bad = scenario()
    bad["fleet"][0]["controller"]["omega_n"] = 99.0
    with pytest.raises(ValueError, match=r"fleet\[0\]\.controller\.omega_n: value 99 out of range"):
        vesselsim.run_scenario(bad)
    p = tmp_path / "s.toml"
    p.write_text('[simulation]\ndt = 0.1\nduration = 1.0\nsed = 3\n[[fleet]]\nvessel = "mariner"\n')
    with pytest.raises(vesselsim.ScenarioError, match=r"s\.toml:4: .*sed"):
        vesselsim.run_scenario(p)
    with pytest.raises(ValueError, match=r"fleet\[0\]\.vessel: unknown vessel"):
        vesselsim.run_scenario({"simulation": {"dt": 0.1, "duration": 1.0}, "fleet": [{"vessel": "x"}]})


def test_scenario_file_run(tmp_path):
    p = tmp_path / "s.toml"
    out = tmp_path / "o.mcap"
    p.write_text(
        '[simulation]\ndt = 0.05\nduration = 5.0\nintegrator = "euler"\n'
        '[[fleet]]\nvessel = "mariner"\ncount = 2\ncontroller = { type = "constant", delta_c_deg = 10.0 }\n'
        f'[record]\npath = "{out}"\nevery = 20\n'
    )
    s = vesselsim.run_scenario(p)
    assert s["steps"] == 100 and s["output"] == str(out)
    st = vesselsim.read_mcap(out)["/mariner/vessel_1/state"]
    # the default log: one states message per group, read as per-vessel topics, at float precision
    assert vesselsim.mcap_topics(out) == ["/mariner/hulls", "/mariner/locations", "/mariner/states",
                                          "/mariner/tracks", "/mariner/vessel_0/state",
                                          "/mariner/vessel_1/state", "/tf"]
    np.testing.assert_array_equal(st["delta_c"][1:], np.float32(10 * DEG))
    df = vesselsim.to_dataframe(out, "/mariner/vessel_1/state")
    assert list(df.index) == pytest.approx([0, 1, 2, 3, 4, 5])


def test_cli_console_script(tmp_path):
    exe = os.path.join(os.path.dirname(sys.executable), "vesselsim")
    assert os.path.exists(exe), "pip install . puts `vesselsim` on the PATH"
    listing = json.loads(subprocess.run([exe, "list", "--json"], check=True, capture_output=True, text=True).stdout)
    assert [m["name"] for m in listing["models"]] == vesselsim.vessels()
    assert {c["name"] for c in listing["controllers"]} >= {"constant", "heading_pid"}
    assert listing["disturbances"][0]["name"] == "current"
    bench = json.loads(subprocess.run([exe, "bench", "--vessels", "50", "--steps", "20", "--json"], check=True,
                                      capture_output=True, text=True).stdout)
    assert bench["vessel_steps_per_s"] > 0 and bench["ns_per_vessel_step"] > 0
    # the built-in demo writes vesselsim-demo.mcap in the working directory, and refuses to overwrite
    r = subprocess.run([exe, "run", "--quiet"], cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "vessels      100" in r.stdout and "diverged     0" in r.stdout
    assert (tmp_path / "vesselsim-demo.mcap").exists()
    r = subprocess.run([exe, "run", "--quiet"], cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 1 and "exists" in r.stderr
    data = vesselsim.read_mcap(tmp_path / "vesselsim-demo.mcap")
    assert len(data["/mariner/vessel_99/state"]["t"]) == 601
    bad = tmp_path / "bad.toml"
    bad.write_text("[simulation]\ndt = 0.1\nduration = 1.0\n[[fleet]]\nvessel = \"mariner\"\ncount = -3\n")
    r = subprocess.run([exe, "run", str(bad), "-o", str(tmp_path / "b.mcap")], capture_output=True, text=True)
    assert r.returncode == 1 and "bad.toml:6: fleet[0].count" in r.stderr
    assert not (tmp_path / "b.mcap").exists()
    # not on a terminal, progress is a line on stderr (every few seconds, and at the end)
    r = subprocess.run([exe, "run", "-o", str(tmp_path / "p.mcap")], cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    last = r.stderr.strip().splitlines()[-1]
    assert last.startswith("vesselsim: 6000/6000 steps (100.0 %),") and last.endswith("eta 0 s, 0 diverged"), last
    assert "vessel-steps/s" in last


def _interrupt(code, cwd):
    import signal
    import time

    p = subprocess.Popen([sys.executable, "-c", code], cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(0.5)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=30)
    return p.returncode, err, time.monotonic() - t0


def test_ctrl_c_interrupts_a_long_step(tmp_path):
    code = (
        "import vesselsim\n"
        "f = vesselsim.Fleet('mariner', n=20000)\n"
        "print('ready', flush=True)\n"
        "f.step(steps=10**8)\n"
    )
    rc, err, latency = _interrupt(code, tmp_path)
    assert rc != 0 and "KeyboardInterrupt" in err
    assert latency < 10.0


def test_ctrl_c_interrupts_a_run_and_keeps_a_readable_log(tmp_path):
    code = (
        "import vesselsim\n"
        "sc = {'simulation': {'dt': 0.1, 'duration': 1e6}, 'fleet': [{'vessel': 'mariner', 'count': 200}],\n"
        "      'record': {'every': 100}}\n"
        "print('ready', flush=True)\n"
        "vesselsim.run_scenario(sc, out='long.mcap')\n"
    )
    rc, err, _ = _interrupt(code, tmp_path)
    assert rc != 0 and "KeyboardInterrupt" in err
    assert os.listdir(tmp_path) == ["long.mcap"]
    stopped = vesselsim.read_mcap_metadata(tmp_path / "long.mcap")["vesselsim.stopped"]
    assert stopped["reason"] == "interrupted" and float(stopped["t"]) > 0
    st = vesselsim.read_mcap(tmp_path / "long.mcap", topics=["/mariner/vessel_199/state"])["/mariner/vessel_199/state"]
    assert st["t"][-1] == float(stopped["t"])


def test_sigterm_finalises_the_cli_log_and_sigkill_leaves_no_file(tmp_path):
    import signal
    import time

    exe = os.path.join(os.path.dirname(sys.executable), "vesselsim")
    sc = tmp_path / "long.toml"
    sc.write_text('[simulation]\ndt = 0.1\nduration = 1e6\n[[fleet]]\nvessel = "mariner"\ncount = 50\n'
                  '[record]\nevery = 100\n')
    for sig, name in ((signal.SIGTERM, "term.mcap"), (signal.SIGKILL, "kill.mcap")):
        p = subprocess.Popen([exe, "run", str(sc), "-o", name, "--quiet"], cwd=tmp_path,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(1.5)
        p.send_signal(sig)
        _, err = p.communicate(timeout=30)
        if sig == signal.SIGTERM:
            assert p.returncode == 130, err
            assert "partial log" in err and "term.mcap" in err
            assert vesselsim.read_mcap_metadata(tmp_path / name)["vesselsim.stopped"]["reason"] == "interrupted"
        else:
            assert not (tmp_path / name).exists()
    left = [f for f in os.listdir(tmp_path) if f.endswith(".vesselsim-tmp")]
    assert left == [f".kill.mcap.{p.pid}.vesselsim-tmp"]
    # the next run of the same target removes the killed run's temporary
    short = tmp_path / "short.toml"
    short.write_text('[simulation]\ndt = 0.1\nduration = 1.0\n[[fleet]]\nvessel = "mariner"\n')
    subprocess.run([exe, "run", str(short), "-o", "kill.mcap", "--quiet"], cwd=tmp_path, check=True)
    assert not [f for f in os.listdir(tmp_path) if f.endswith(".vesselsim-tmp")]


def test_gauss_markov_current_is_recorded_and_reproducible(tmp_path):
    sc = {
        "simulation": {"dt": 0.5, "duration": 200.0, "seed": 3},
        "fleet": [{
            "vessel": "mariner", "count": 2,
            "controller": {"type": "heading_pid", "heading_deg": 0.0},
            "disturbances": [{"type": "gauss_markov_current", "speed": 0.5, "sigma": 0.02, "min_speed": 0.3,
                              "max_speed": 0.7, "direction_deg": 90.0, "direction_sigma_deg": 1.0}],
        }],
        "record": {"every": 2},
    }
    runs = []
    for name in ("a.mcap", "b.mcap"):
        vesselsim.run_scenario(sc, out=tmp_path / name)
        runs.append(vesselsim.read_mcap(tmp_path / name))
    v0 = runs[0]["/mariner/vessel_0/state"]["current.speed"]
    v1 = runs[0]["/mariner/vessel_1/state"]["current.speed"]
    assert v0.min() >= 0.3 and v0.max() <= 0.7 and v0.std() > 0.0
    assert not np.array_equal(v0, v1), "each vessel has its own stream"
    np.testing.assert_array_equal(v0, runs[1]["/mariner/vessel_0/state"]["current.speed"])
    with pytest.raises(ValueError, match="limiter"):
        bad = dict(sc)
        bad["fleet"] = [dict(sc["fleet"][0], disturbances=[{"type": "gauss_markov_current", "limiter": "bounce"}])]
        vesselsim.run_scenario(bad)


def test_sea_wind_and_current_are_recorded_next_to_the_state(tmp_path):
    sc = {
        "simulation": {"dt": 0.5, "duration": 120.0, "seed": 4},
        "fleet": [{
            "vessel": "mariner", "count": 3,
            "controller": {"type": "heading_pid", "heading_deg": 10.0},
            "disturbances": [
                {"type": "waves", "hs": 2.5, "tp": 8.0, "gamma": 3.3, "components": 60, "directions": 5},
                {"type": "wind", "speed": 15.0, "direction_deg": 200.0, "gust": "harris",
                 "loa": 161.0, "beam": 23.0, "a_lateral": 2000.0, "a_frontal": 400.0},
                {"type": "gauss_markov_current", "speed": 0.4, "sigma": 0.01, "min_speed": 0.2, "max_speed": 0.6},
            ],
        }],
        "record": {"every": 2},
    }
    s = vesselsim.run_scenario(sc, out=tmp_path / "env.mcap")
    assert s["diverged_count"] == 0
    st = vesselsim.read_mcap(tmp_path / "env.mcap")["/mariner/vessel_2/state"]
    for key in ("waves.elevation", "wind.speed", "wind.direction", "current.speed", "current.direction", "psi", "u"):
        assert key in st and len(st[key]) == 121
    assert st["wind.speed"][1:].std() > 0.0, "gusting"
    assert st["waves.elevation"][1:].std() > 0.0


def test_los_waypoint_following_scenario(tmp_path):
    wp = [0, 0, 2000, 0, 4000, 2000, 4000, 5000]
    sc = {
        "simulation": {"dt": 0.1, "duration": 1500.0},
        "fleet": [{"vessel": "mariner", "count": 2, "initial": {"y": 300.0},
                   "controller": {"type": "los", "waypoints": wp, "lookahead": 643.72,
                                  "acceptance_radius": 321.86, "kappa": 0.2, "kp": 1.44887, "kd": 52.549,
                                  "ki": 0.0, "rudder_limit_deg": 20.0}}],
        "record": {"every": 50},
    }
    vesselsim.run_scenario(sc, out=tmp_path / "los.mcap")
    st = vesselsim.read_mcap(tmp_path / "los.mcap")["/mariner/vessel_0/state"]
    assert list(np.unique(st["los.leg"])) == [0.0, 1.0, 2.0]
    # on the last leg (north-east to due east at x = 4000) the cross-track error has shrunk
    assert abs(st["los.cross_track"][-1]) < 20.0 and abs(st["x"][-1] - 4000.0) < 20.0
    f = vesselsim.Fleet("mariner", n=1)
    with pytest.raises(ValueError, match="waypoints"):
        f.set_controller("los", waypoints=[0, 0, 1], lookahead=600.0, acceptance_radius=300.0)


def test_dp_scenario_holds_the_supply_vessel(tmp_path):
    sc = {
        "simulation": {"dt": 0.02, "duration": 400.0, "integrator": "euler"},
        "fleet": [{"vessel": "supply", "count": 1,
                   "controller": {"type": "dp", "x": 5.0, "y": 5.0, "heading_deg": 20.0},
                   "disturbances": [{"type": "current", "speed": 0.5, "direction_deg": -20.0}]}],
        "record": {"every": 500},
    }
    vesselsim.run_scenario(sc, out=tmp_path / "dp.mcap")
    st = vesselsim.read_mcap(tmp_path / "dp.mcap")["/supply/vessel_0/state"]
    # control.md §10: eta(400) = (4.99976, 5.00011, 20.1625 deg) within 2 %
    assert st["x"][-1] == pytest.approx(4.99976, rel=0.02) and st["y"][-1] == pytest.approx(5.00011, rel=0.02)
    assert np.degrees(st["psi"][-1]) == pytest.approx(20.1625, rel=0.02)
    assert st["dp.n1"][-1] == pytest.approx(130.76, rel=0.02)
    f = vesselsim.Fleet("mariner", n=1)
    with pytest.raises(ValueError, match="tau_x, tau_y, tau_n"):
        f.set_controller("dp", x=1.0)
    g = vesselsim.Fleet("supply", n=1)
    with pytest.raises(ValueError, match="give 3"):
        g.set_controller("dp", omega=[0.1, 0.2])
    with pytest.raises(ValueError, match="both b and n_max"):
        g.set_controller("dp", n_max=[100.0, 100.0])


def test_dict_scenarios_name_the_key_in_the_users_terms():
    def err(sim=None, fleet=None):
        sc = {"simulation": {"dt": 0.1, "duration": 1.0, **(sim or {})},
              "fleet": [{"vessel": "mariner", **(fleet or {})}]}
        with pytest.raises(vesselsim.ScenarioError) as e:
            vesselsim.run_scenario(sc)
        return str(e.value)

    assert err({"dt": float("nan")}) == "<dict>: simulation.dt: nan is not a finite number"
    assert err({"dt": None}).startswith("<dict>: simulation.dt: None is not a scenario value")
    assert err({"seed": 2**64}) == f"<dict>: simulation.seed: {2**64} is beyond the 64-bit integer range"
    assert "fleet[0].controller.omega_n" in err(fleet={"controller": {"type": "heading_pid", "omega_n": [float("inf")]}})
    assert err(fleet={"count": object()}).startswith("<dict>: fleet[0].count: a object is not a scenario value")
    # a type the TOML schema refuses is named by its key, not by the rendered text's line
    e = err({"dt": "x"})
    assert "simulation.dt: invalid type: string \"x\", expected f64" in e and ": -:" not in e


def test_a_cut_off_file_says_so(tmp_path):
    p = tmp_path / "trunc.toml"
    p.write_text("[simulation]\ndt = 0.1\nduration = \n")
    with pytest.raises(vesselsim.ScenarioError) as e:
        vesselsim.run_scenario(p)
    assert "trunc.toml:3: simulation.duration:" in str(e.value) and str(e.value).rstrip()[-1] != ":"
