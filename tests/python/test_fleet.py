"""The Python Fleet: shapes, conventions, errors, controllers, disturbances, determinism."""

import math

import numpy as np
import pytest

import vesselsim

DEG = math.pi / 180.0


def test_registry_and_describe():
    assert {"mariner", "container_linear", "supply"} <= set(vesselsim.vessels())
    d = vesselsim.describe("mariner")
    assert d["state_names"] == ["u", "v", "r", "x", "y", "psi", "delta"]
    assert d["input_names"] == ["delta_c"]
    assert d["states"][0]["unit"] == "m/s"
    lo, hi = d["inputs"][0]["limits"]
    assert hi == pytest.approx(40 * DEG, rel=1e-15) and lo == -hi
    assert d["nominal_state"] == [7.7175, 0, 0, 0, 0, 0, 0]
    assert d["parameters"]["u0"]["value"] == 7.7175
    assert vesselsim.describe("mariner", u0=5.0)["nominal_state"][0] == 5.0
    with pytest.raises(ValueError, match="unknown vessel 'tug'; allowed: mariner, "):
        vesselsim.describe("tug")
    with pytest.raises(ValueError, match="u0"):
        vesselsim.describe("mariner", u0=-1.0)


def test_fleet_shapes_and_nominal_state():
    f = vesselsim.Fleet("mariner", n=5, dt=0.1, integrator="rk4", seed=3)
    assert f.state.shape == (5, 7) and f.eta.shape == (5, 6) and f.nu.shape == (5, 6)
    assert f.diverged.shape == (5,) and f.diverged.dtype == bool and not f.diverged.any()
    np.testing.assert_array_equal(f.state[:, 0], 7.7175)
    np.testing.assert_array_equal(f.nu[:, 0], 7.7175)
    assert f.t == 0.0 and len(f) == 5


def test_step_matches_reference_checkpoint():
    # mariner_turn35_rk4_dt0.1 at t = 100 s (native: u perturbation, delta = -rudder)
    f = vesselsim.Fleet("mariner", n=1, dt=0.1, integrator="rk4")
    f.step(u=[35 * DEG], steps=1000)
    x = f.state[0]
    ref = [-1.51463242449887, -0.842656467073619, 0.0120559514401167, 547.457375780471,
           322.553366796995, 1.37943532862574, -0.610865238198015]
    native = [x[0] - 7.7175, x[1], x[2], x[3], x[4], x[5], -x[6]]
    np.testing.assert_allclose(native, ref, rtol=1e-9, atol=1e-9)
    assert f.t == pytest.approx(100.0, abs=1e-12)


def test_per_vessel_and_broadcast_commands():
    f = vesselsim.Fleet("mariner", n=3)
    f.step(u=np.array([[10.0], [0.0], [-10.0]]) * DEG, steps=600)
    psi = f.eta[:, 5]
    assert psi[0] > 0.3 and psi[2] < -0.3
    np.testing.assert_allclose(f.inputs[:, 0], [10 * DEG, 0, -10 * DEG])
    g = vesselsim.Fleet("mariner", n=3)
    g.step(u=[5 * DEG], steps=10)
    np.testing.assert_array_equal(g.inputs[:, 0], 5 * DEG)


def test_bad_input_raises_value_error():
    f = vesselsim.Fleet("mariner", n=2)
    with pytest.raises(ValueError, match=r"u: expected shape \(2, 1\) or \(1,\), got \(3, 1\)"):
        f.step(u=np.zeros((3, 1)))
    with pytest.raises(ValueError, match="finite"):
        f.step(u=[float("nan")])
    with pytest.raises(ValueError, match=r"state: expected shape \(2, 7\)"):
        f.set_state(np.zeros((2, 6)))
    bad = f.state
    bad[1, 0] = bad[1, 1] = 0.0
    with pytest.raises(ValueError, match="U = 0"):
        f.set_state(bad)
    with pytest.raises(ValueError, match="integrator"):
        vesselsim.Fleet("mariner", n=1, integrator="rk45")
    with pytest.raises(ValueError, match="dt"):
        vesselsim.Fleet("mariner", n=1, dt=0.0)
    with pytest.raises(ValueError, match=r"n = 0 is out of range: >= 1"):
        vesselsim.Fleet("mariner", n=0)
    with pytest.raises(ValueError, match="unknown controller"):
        f.set_controller("lqr")
    with pytest.raises(ValueError, match="omega_n"):
        f.set_controller("heading_pid", omega_n=100.0)
    with pytest.raises(ValueError, match="unknown key"):
        f.add_disturbance("current", speed=1.0, heading=3.0)
    with pytest.raises(ValueError, match="index 5 out of range"):
        f.add_disturbance("current", index=5, speed=1.0)


def test_integer_arguments_are_checked_not_truncated():
    with pytest.raises(TypeError, match="n: expected an integer, got float 2.5"):
        vesselsim.Fleet("mariner", n=2.5)
    with pytest.raises(vesselsim.ParameterError, match=r"n = -1 is out of range: >= 1"):
        vesselsim.Fleet("mariner", n=-1)
    with pytest.raises(vesselsim.ParameterError, match=r"seed = -3 is out of range: >= 0"):
        vesselsim.Fleet("mariner", n=1, seed=-3)
    with pytest.raises(TypeError, match="seed: expected an integer, got str '3'"):
        vesselsim.Fleet("mariner", n=1, seed="3")
    with pytest.raises(vesselsim.ParameterError, match=r"threads = 0 is out of range: >= 1"):
        vesselsim.Fleet("mariner", n=1, threads=0)
    f = vesselsim.Fleet("mariner", n=np.int64(2), seed=np.uint32(4))  # numpy integers are integers
    with pytest.raises(TypeError, match="steps: expected an integer, got float 2.7"):
        f.step(steps=2.7)
    with pytest.raises(TypeError, match="steps: expected an integer, got str '3'"):
        f.step(steps="3")
    with pytest.raises(TypeError, match="steps: expected an integer, got bool True"):
        f.step(steps=True)
    with pytest.raises(vesselsim.ParameterError, match=r"index = -1 is out of range: >= 0"):
        f.add_disturbance("current", index=-1, speed=1.0)
    with pytest.raises(TypeError, match="index: expected an integer, got float 1.0"):
        f.set_controller("heading_pid", index=1.0)
    f.step(steps=np.int64(3))
    assert f.t == pytest.approx(0.3)


def test_one_exception_tree():
    for e in (vesselsim.ParameterError, vesselsim.ScenarioError):
        assert issubclass(e, vesselsim.VesselsimError) and issubclass(e, ValueError)
    # raised by the engine, caught as the package's own error and as a ValueError
    with pytest.raises(vesselsim.VesselsimError, match="integrator"):
        vesselsim.Fleet("mariner", n=1, integrator="rk45")
    with pytest.raises(vesselsim.ParameterError) as info:
        vesselsim.Fleet("mariner", n=1, dt=0.0)
    assert isinstance(info.value, ValueError) and type(info.value).__module__ == "vesselsim.exceptions"


def test_set_state_round_trip():
    f = vesselsim.Fleet("mariner", n=2)
    x = f.state
    x[:, 5] = [0.5, -0.5]
    f.set_state(x)
    np.testing.assert_array_equal(f.state, x)
    np.testing.assert_array_equal(f.eta[:, 5], [0.5, -0.5])


def test_heading_autopilot_and_current():
    f = vesselsim.Fleet("mariner", n=2)
    f.set_controller("heading_pid", heading_deg=30.0, omega_n=0.05, zeta=1.0)
    f.add_disturbance("current", index=1, speed=1.0, direction_deg=90.0)
    f.step(steps=8000)
    np.testing.assert_allclose(f.eta[:, 5] / DEG, 30.0, atol=1.0)
    # the vessel in the eastward current is set east of the one in still water
    assert f.eta[1, 1] - f.eta[0, 1] > 500.0


def test_same_seed_same_result_for_any_thread_count():
    # 257 vessels (split across the pool's threads) that differ: per-vessel yaw damping and a
    # Gauss-Markov current drawn from each vessel's own stream
    n = 257
    nr = -166e-5 * (1.0 + 0.1 * np.sin(np.arange(n)))

    def run(threads):
        f = vesselsim.Fleet("mariner", n=n, seed=9, threads=threads, params={"Nr": nr})
        f.set_controller("zigzag", rudder_deg=10.0, switch_deg=10.0)
        f.add_disturbance("gauss_markov_current", sigma=0.05)
        f.step(steps=300)
        return f.state

    a = run(1)
    np.testing.assert_array_equal(a, run(2))
    assert len(np.unique(a[:, 5])) == n, "every vessel has its own trajectory"


def test_step_zero_and_negative():
    f = vesselsim.Fleet("mariner", n=1)
    f.step(steps=0)
    assert f.t == 0.0
    with pytest.raises(ValueError):
        f.step(steps=-1)


def test_bench_reports_throughput():
    r = vesselsim.bench(vessels=100, steps=10, threads=1)
    assert r["vessels"] == 100 and r["threads"] == 1
    assert r["ns_per_vessel_step"] == pytest.approx(1e9 / r["vessel_steps_per_s"])


def test_rayon_num_threads_is_honoured():
    import json
    import os
    import subprocess
    import sys

    code = "import json, vesselsim; print(json.dumps(vesselsim.bench(vessels=64, steps=5)))"
    for n in ("1", "2"):
        env = dict(os.environ, RAYON_NUM_THREADS=n)
        out = subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True, text=True).stdout
        assert json.loads(out)["threads"] == int(n)


def test_model_library_from_python():
    names = vesselsim.vessels()
    for name in ["tanker", "container", "container_linear", "dsrv", "nps_auv", "remus100", "remus100_quat", "otter",
                 "supply", "frigate", "zeefakkel", "naval_vessel", "clarke83", "osv", "semisub",
                 "nomoto1", "nomoto2", "norrbin", "bech", "esso_osaka", "abkowitz", "foil_craft", "ses"]:
        assert name in names
        d = vesselsim.describe(name)
        f = vesselsim.Fleet(name, n=2, dt=0.05)
        assert f.state.shape == (2, len(d["state_names"]))
        f.step(steps=10)
        assert not f.diverged.any(), (name, f.divergence)
    # parameters a user varies are model parameters
    shallow = vesselsim.Fleet("tanker", n=1, params={"depth": 25.0})
    assert shallow.describe()["parameters"]["depth"]["value"] == 25.0
    heavy = vesselsim.Fleet("otter", n=1, params={"payload_mass": 40.0, "payload_x": 0.0})
    assert heavy.describe()["parameters"]["payload_mass"]["value"] == 40.0
    with pytest.raises(ValueError, match="depth"):
        vesselsim.Fleet("tanker", n=1, params={"depth": 10.0})


def test_abkowitz_coefficients_are_data_per_vessel():
    # the general Abkowitz model: the Esso Osaka set by default, any Taylor coefficient by name,
    # one value per vessel; vessel 0 keeps the default and runs as esso_osaka does
    n = 3
    general = vesselsim.Fleet("abkowitz", n=n, dt=0.1, params={"Nrrr": np.array([0.0, 0.02, -0.02])})
    esso = vesselsim.Fleet("esso_osaka", n=1, dt=0.1)
    assert general.describe()["parameters"]["Yvvv"]["value"] == 0.0
    assert esso.describe()["shaft"]["command"] == "n_rps"
    u = [np.radians(20.0), 0.68]
    general.step(u=np.tile(u, (n, 1)), steps=2000)
    esso.step(u=[u], steps=2000)
    np.testing.assert_allclose(general.eta[0], esso.eta[0], rtol=1e-12, atol=1e-9)
    r = general.nu[:, 5]
    assert r[0] > 0.0 and r[1] != r[0] and r[2] != r[0]  # a starboard turn, changed by Nrrr
    with pytest.raises(ValueError, match="w"):
        vesselsim.Fleet("abkowitz", n=1, params={"w": 2.0})


def test_foil_craft_flies_level_under_foil_height():
    # calm water and a 5 cm head sea side by side; the controller holds 0.25 m above the surface
    f = vesselsim.Fleet("foil_craft", n=2, dt=0.01, params={"wave_amplitude": np.array([0.0, 0.05])})
    assert f.describe()["input_names"] == ["delta_f_c", "delta_ap_c", "delta_as_c"]
    f.set_controller("foil_height")
    f.step(steps=2000)
    assert not f.diverged.any(), f.divergence
    np.testing.assert_allclose(f.eta[0, 2:5], [-0.25, 0.0, 0.0], atol=1e-9)
    assert abs(f.eta[1, 2] + 0.25) < 0.03 and abs(f.eta[1, 2] + 0.25) > 0.0
    # without control the craft in waves leaves the water
    g = vesselsim.Fleet("foil_craft", n=1, dt=0.01, params={"wave_amplitude": 0.05})
    g.step(steps=2000)
    assert g.diverged.all() and "left the water" in g.divergence[0][1]
    with pytest.raises(ValueError, match="foil_height needs a model"):
        vesselsim.Fleet("mariner", n=1).set_controller("foil_height")


def test_ses_ride_control_calms_the_cushion():
    # a regular 5 cm head wave at VERES row 43 (omega_e = 21.7 rad/s, the ride band); vessel 1
    # under passive ride control through its vent, vessel 0 with the vent held
    amp = np.zeros(49)
    amp[42] = 0.05
    f = vesselsim.Fleet("ses", n=2, dt=0.005, params={"wave_amplitudes": amp})
    d = f.describe()
    assert d["cushion"] == {"vent": "dA_v", "pressure": "mu_u", "p_0": 3500.0}
    f.set_controller("ses_ride", index=1)
    h = f.step(steps=4000, record_every=1)
    mu = h.state[2000:, :, 4]
    rms = np.sqrt((mu ** 2).mean(axis=0))
    assert rms[1] < 0.5 * rms[0], rms
    assert not f.diverged.any()
    with pytest.raises(ValueError, match="air cushion"):
        vesselsim.Fleet("mariner", n=1).set_controller("ses_ride")


def test_ses_head_sea_from_python_and_from_a_scenario_key(tmp_path):
    from vesselsim import env

    sea = env.ses_head_sea(0.3, 2.0, gamma=3.3, seed=5)
    assert set(sea) == {"wave_amplitudes", "wave_phases"} and sea["wave_phases"].shape == (49,)
    m0 = float((sea["wave_amplitudes"] ** 2 / 2).sum())
    assert 0.94 * 0.3 ** 2 / 16 < m0 < 0.97 * 0.3 ** 2 / 16  # the band of rows carries 95 %
    f = vesselsim.Fleet("ses", n=1, dt=0.005, params=sea)
    h = f.step(steps=400, record_every=400)
    text = (
        "[simulation]\ndt = 0.005\nduration = 2.0\nseed = 5\n"
        "[[fleet]]\nvessel = \"ses\"\nsea = { hs = 0.3, tp = 2.0 }\n"
    )
    metric = '[[metrics]]\nname = "heave"\nsignal = "eta3"\nreduce = "final"\n'
    path = tmp_path / "ses.toml"
    path.write_text(text + metric)
    s = vesselsim.run_scenario(path)
    assert s.results["heave"][0] == h.state[-1, 0, 0]
    assert abs(h.state[-1, 0, 0]) > 0.0
    with pytest.raises(vesselsim.ParameterError, match="allowed"):
        env.ses_head_sea(-1.0, 2.0)
    with pytest.raises(ValueError, match="seed"):
        env.ses_head_sea(0.3, 2.0, seed=-1)
    path.write_text(text.replace('"ses"', '"mariner"'))
    with pytest.raises(vesselsim.ScenarioError, match=r"ses.toml:7: fleet\[0\]\.sea.*does not take its waves"):
        vesselsim.run_scenario(path)


def test_tanker_positive_rudder_turns_to_starboard():
    f = vesselsim.Fleet("tanker", n=1, dt=0.1, params={"depth": 100.0})
    f.step(u=[np.radians(10.0), 80.0], steps=3000)
    assert f.eta[0, 5] > 0.5


def test_user_defined_rigid_body():
    params = {
        "mass": 50.0,
        "inertia": [2.0, 5.0, 5.0],
        "r_g": [0.0, 0.0, 0.05],
        # equal translational added mass: no Munk moment, so a surge force gives pure surge
        "added_mass": [30.0, 30.0, 30.0, 0.2, 3.0, 3.0],
        "damping_linear": [5.0, 20.0, 20.0, 1.0, 5.0, 5.0],
    }
    f = vesselsim.Fleet("rigid_body", n=1, dt=0.05, params=params)
    f.step(u=[20.0, 0, 0, 0, 0, 0], steps=4000)
    # steady surge speed X / D11 = 20 / 5 = 4 m/s, reached with time constant (m + A11)/D11 = 16 s
    assert f.nu[0, 0] == pytest.approx(4.0, rel=1e-3)
    with pytest.raises(ValueError, match="inertia"):
        vesselsim.Fleet("rigid_body", n=1, params={"inertia": [1.0, 2.0]})


def test_env_spectra_over_numpy_arrays():
    from vesselsim import env

    w = np.array([0.4, 0.6, 0.8, 1.2])
    np.testing.assert_allclose(env.jonswap(w, 3.0, 9.0, 3.3),
                               [3.92570321976891e-4, 0.668105765516528, 0.89250155700432, 0.152577601395715], rtol=1e-10)
    np.testing.assert_allclose(env.jonswap(w, 3.0, 9.0, 3.3, normalisation="dnv")[1], 0.669720044320171, rtol=1e-10)
    np.testing.assert_allclose(env.pierson_moskowitz([0.4, 0.8], 15.0), [0.384515715911049, 1.70936590510602], rtol=1e-10)
    np.testing.assert_allclose(env.modified_pierson_moskowitz([0.8], 3.0, tz=6.5), [0.968223515858548], rtol=1e-10)
    assert env.jonswap_moment(3.0, 9.0, 3.3, 0) == pytest.approx(0.5625, rel=1e-10)
    np.testing.assert_allclose(env.torsethaugen([0.4, 0.8], 4.0, 8.0), [0.331092130773748, 2.28115969960219], rtol=1e-10)
    np.testing.assert_allclose(env.torsethaugen([0.4], 4.0, 14.0, variant="2004"), [1.56630315590855], rtol=1e-10)
    np.testing.assert_allclose(env.wave_number([0.8, 0.4], depth=20.0), [0.0727553226430102, 0.0302053901650181], rtol=1e-12)
    with pytest.raises(ValueError, match="variant"):
        env.torsethaugen(w, 4.0, 8.0, variant="1999")
    with pytest.raises(ValueError, match="exactly one of tp, t1, tz"):
        env.modified_pierson_moskowitz(w, 3.0, tp=9.0, tz=6.0)
    with pytest.raises(ValueError, match="normalisation"):
        env.jonswap(w, 3.0, 9.0, normalisation="approx")


def test_env_functions_reject_what_no_sea_has():
    from vesselsim import env

    # ω = 0 in finite depth is k = 0 (was 0/0 = NaN); a non-finite ω is named by its index
    np.testing.assert_allclose(env.wave_number([0.0, 0.5], depth=10.0), [0.0, 0.0527289030928361], rtol=1e-12)
    with pytest.raises(vesselsim.ParameterError, match=r"omega\[1\] = NaN: must be finite"):
        env.wave_number([0.5, float("nan")])
    # a peak period of 1e300 s used to run the quadratures to their interval budget (seconds,
    # uninterruptible); now it is refused at once, naming the allowed range
    for call in (lambda: env.jonswap_moment(3.0, 1e300, 3.3, 0), lambda: env.wave_filter_lambda(1e300, 9.0)):
        with pytest.raises(vesselsim.ParameterError, match="allowed"):
            call()


def test_waves_record_the_elevation(tmp_path):
    sc = {
        "simulation": {"dt": 0.5, "duration": 100.0, "seed": 2},
        "fleet": [{"vessel": "mariner", "count": 2,
                   "disturbances": [{"type": "waves", "hs": 3.0, "tp": 9.0, "gamma": 3.3, "components": 50}]}],
        "record": {"every": 1},
    }
    vesselsim.run_scenario(sc, out=tmp_path / "w.mcap")
    d = vesselsim.read_mcap(tmp_path / "w.mcap")
    z0 = d["/mariner/vessel_0/state"]["waves.elevation"][1:]
    z1 = d["/mariner/vessel_1/state"]["waves.elevation"][1:]
    assert 0.2 < z0.std() < 2.0 and not np.array_equal(z0, z1)


def test_a_shared_sea_is_one_sea_for_the_fleet():
    from vesselsim import env

    def run(**extra):
        f = vesselsim.Fleet("mariner", n=3, seed=4)
        f.add_disturbance(env.waves(hs=3.0, tp=9.0, components=30, length=160.0, beam=23.0, draft=8.0, **extra))
        f.step(200)
        return f.eta.copy()

    shared = run(shared=True)
    assert np.array_equal(shared[0], shared[1]) and np.array_equal(shared[0], shared[2])
    own = run()
    assert not np.array_equal(own[0], own[1])
    np.testing.assert_array_equal(run(shared=True), shared)  # drawn from the seed
    with pytest.raises(ValueError, match="applies to waves"):
        vesselsim.Fleet("mariner", n=1).add_disturbance("current", speed=0.5, shared=True)


def test_env_blocks_reproduce_the_spec_values():
    from vesselsim import env

    d = math.pi / 180.0
    # Isherwood (environment.md §8.6): L 100, B 30, A_L 900, A_T 300, A_SS 100, S 100, C 50, M 2
    g = np.array([30.0, 135.0, -60.0, 250.0]) * d
    cx, cy, cn = env.isherwood_coefficients(g, 100.0, 30.0, 900.0, 300.0, 100.0, 100.0, 50.0, 2.0)
    np.testing.assert_allclose(cx, [-0.829866666666667, 0.240866666666667, -0.309933333333334, -0.2392], rtol=1e-12)
    np.testing.assert_allclose(cy, [0.405066666666667, 0.514055555555556, -0.786133333333333, -0.622666666666667],
                               rtol=1e-12)
    np.testing.assert_allclose(cn, [0.0799, -0.113383333333333, -0.0442333333333333, 0.0393], rtol=1e-12)
    # Blendermann type 13 (research vessel), by number and by name
    g = np.array([30.0, 90.0, 150.0, -30.0]) * d
    for ship in (13, "research"):
        bx, by, bk, bn = env.blendermann_coefficients(g, ship, 160.7, 434.8, 55.0, s_l=1.48, s_h=5.1)
        np.testing.assert_allclose(by, [0.512784183075296, 0.85, 0.50680180607119, -0.512784183075296], rtol=1e-12)
        np.testing.assert_allclose(bn[[0, 2]], [0.110456097544701, -0.0818923139742962], rtol=1e-12)
        np.testing.assert_allclose(bk[1], 0.767697792088316, rtol=1e-12)
    with pytest.raises(ValueError, match="ship_type"):
        env.blendermann_coefficients(g, "submarine", 160.7, 434.8, 55.0)
    # gust spectra at U10 = 10 m/s
    f = np.array([0.001, 0.01, 0.1])
    np.testing.assert_allclose(env.gust_spectrum(f, 10.0, "harris"), [103.66484974296, 47.0828892175354, 1.50646083148361],
                               rtol=1e-12)
    np.testing.assert_allclose(env.gust_spectrum(f, 10.0, "davenport")[1], 45.5906792700946, rtol=1e-12)
    np.testing.assert_allclose(env.gust_spectrum([0.01], 20.0, "norsok", z=30.0), [89.6744482442804], rtol=1e-12)
    # Froude-Krylov box (§8.5): L 100, B 20, T 8, omega 0.6 at chi 30 deg
    cs, cc = env.froude_krylov_box([0.6**2 / 9.81, 1.0 / 9.81], 30.0 * d, 100.0, 20.0, 8.0)
    assert cs.shape == (2, 6) and cc.shape == (2, 6)
    np.testing.assert_allclose(cs[0, [0, 1, 3, 4]], [-2772297.26903342, -1600586.57455011, 338620.66105923, 293208121.6519],
                               rtol=1e-10)
    np.testing.assert_allclose(cc[0, [2, 5]], [-9381613.35900519, 50123973.5858014], rtol=1e-10)
    with pytest.raises(ValueError, match="draft"):
        env.froude_krylov_box([0.01], 0.0, 100.0, 20.0, 8.0, depth=5.0)
    # the wave filter: the fitted lambda (§8.4) and P preserved by (Phi, Q) at any step
    assert env.wave_filter_lambda(3.0, 9.0, 3.3) == pytest.approx(0.101683941022448, rel=1e-8)
    for h in (0.05, 0.5, 5.0, 20.0):
        w = env.wave_filter(0.698131700797732, 2.49773178992901, 0.1, h=h, scaling="variance", m0=0.5625)
        np.testing.assert_allclose(w["Phi"] @ w["P"] @ w["Phi"].T + w["Q"], w["P"], rtol=1e-10, atol=1e-14)
        np.testing.assert_allclose(w["L"] @ w["L"].T, w["Q"], rtol=1e-10, atol=1e-14)
        assert w["P"][1, 1] == pytest.approx(0.5625, rel=1e-12)
    w = env.wave_filter(0.698131700797732, 2.49773178992901, 0.1, h=0.5)
    np.testing.assert_allclose(w["Phi"], [[0.941069068030281, 0.473198659223827],
                                          [-0.230631287390867, 0.874998071074454]], rtol=1e-12)
    np.testing.assert_allclose(w["Q"][1, 1], 0.0218393621426775, rtol=1e-10)
    assert w["kw"] == pytest.approx(0.220668455477248, rel=1e-12)
    with pytest.raises(ValueError, match="m0"):
        env.wave_filter(0.7, 2.5, 0.1, h=0.5, scaling="variance")
    # fetch-limited JONSWAP: H_s is 4 sqrt(m0) of the spectrum; the DNV period fits at gamma 3.3
    hs, tp = env.fetch_limited_sea_state(15.0, 100e3)
    # (geometric grid to 100 rad/s: the omega^-5 tail beyond holds 2e-9 of m0)
    w = np.geomspace(0.05, 100.0, 400001)
    s = env.fetch_limited_jonswap(w, 15.0, 100e3)
    assert 4.0 * math.sqrt(np.trapezoid(s, w)) == pytest.approx(hs, rel=1e-6)
    assert w[np.argmax(s)] == pytest.approx(2 * math.pi / tp, rel=1e-4)
    assert env.dnv_period_ratios(3.3) == pytest.approx((0.7776828517, 0.834766417), rel=1e-9)


def test_env_disturbances_for_fleets_and_scenarios(tmp_path):
    from vesselsim import env

    with pytest.raises(ValueError, match="hs"):
        env.waves(hs=-1.0)
    with pytest.raises(ValueError, match="fetch"):
        env.waves(u10=15.0)
    with pytest.raises(ValueError, match="water_depth"):
        env.current(1.0, profile="power_law", draft=10.0)
    sea = env.waves(hs=3.0, tp=9.0, components=40, length=160.0, beam=23.0, draft=8.0)
    assert sea.to_dict()["type"] == "waves"
    f = vesselsim.Fleet("mariner", n=2, dt=0.1, seed=4)
    calm = vesselsim.Fleet("mariner", n=2, dt=0.1, seed=4)
    f.add_disturbance(sea)
    f.add_disturbance(env.current(0.5, direction_deg=90.0, profile="linear", layer_depth=50.0, draft=8.0), index=0)
    f.step(u=[0.0], steps=300)
    calm.step(u=[0.0], steps=300)
    assert np.all(np.isfinite(f.state)) and not np.allclose(f.state, calm.state)
    with pytest.raises(ValueError, match="not also as keywords"):
        f.add_disturbance(sea, hs=2.0)
    # the same objects inside a scenario dict
    sc = {
        "simulation": {"dt": 0.5, "duration": 50.0, "seed": 2},
        "fleet": [{"vessel": "mariner", "count": 2,
                   "disturbances": [env.waves(spectrum="torsethaugen", hs=4.0, tp=8.0, components=40),
                                    env.wind(speed=15.0, gust="davenport")]}],
        "record": {"every": 1},
    }
    vesselsim.run_scenario(sc, out=tmp_path / "t.mcap")
    d = vesselsim.read_mcap(tmp_path / "t.mcap")["/mariner/vessel_0/state"]
    assert d["waves.elevation"][1:].std() > 0.2 and d["wind.speed"].std() > 0.0


def test_per_vessel_parameters_match_one_vessel_fleets_bit_for_bit():
    nr = np.array([-166e-5, -140e-5, -190e-5, -166e-5])
    f = vesselsim.Fleet("mariner", n=4, params={"Nr": nr, "u0": 7.0})
    assert f.params["Nr"].tolist() == nr.tolist() and f.params["u0"].tolist() == [7.0] * 4
    f.step(u=np.radians([[10.0]] * 4), steps=300)
    for i, v in enumerate(nr):
        one = vesselsim.Fleet("mariner", n=1, params={"Nr": float(v), "u0": 7.0})
        one.step(u=np.radians([[10.0]]), steps=300)
        np.testing.assert_array_equal(one.state[0], f.state[i])
    assert not np.array_equal(f.state[0], f.state[1])


def test_parameters_of_every_shape_by_name():
    p = vesselsim.Fleet("rigid_body", n=2).params
    assert p["mass"].shape == (2,) and p["inertia"].shape == (2, 3, 3) and p["r_g"].shape == (2, 3)
    assert np.isnan(p["buoyancy"]).all(), "unset optional: the weight"
    # a full M_RB, a diagonal added mass, one element per vessel, an angle in degrees
    mrb = np.diag([50.0, 50.0, 50.0, 2.0, 5.0, 5.0])
    g = vesselsim.Fleet("rigid_body", n=2, params={"M_RB": mrb, "added_mass": [1, 2, 3, 4, 5, 6], "damping_linear[0,0]": [5.0, 7.0]})
    assert g.params["M_RB"][1].tolist() == mrb.tolist()
    assert g.params["added_mass"][0, 2, 2] == 3.0 and g.params["damping_linear"][:, 0, 0].tolist() == [5.0, 7.0]
    m = vesselsim.Fleet("mariner", n=1, params={"delta_max_deg": 30.0})
    assert m.params["delta_max"][0] == pytest.approx(np.radians(30.0), rel=1e-15)
    with pytest.raises(ValueError, match="Nr: 3 values: give one, or one per vessel"):
        vesselsim.Fleet("mariner", n=2, params={"Nr": [1e-3, 2e-3, 3e-3]})
    with pytest.raises(ValueError, match=r"m\[vessel 1\]: value -1 out of range > 0"):
        vesselsim.Fleet("mariner", n=2, params={"m": [798e-5, -1.0]})
    with pytest.raises(ValueError, match="unknown parameter; allowed: L, u0"):
        vesselsim.Fleet("mariner", n=1, params={"Nrr": 1.0})


def test_a_new_fleet_holds_the_nominal_actuators():
    assert vesselsim.Fleet("tanker", n=1).inputs.tolist() == [[0.0, 80.0]]
    assert vesselsim.Fleet("container", n=1).inputs.tolist() == [[0.0, 70.0]]
    assert vesselsim.Fleet("remus100", n=1).inputs[0, 2] == 1000.0
    d = vesselsim.describe("tanker")
    assert d["shaft"] == {"command": "n_c_rpm", "state": "n_rpm"} and d["nominal_input"] == [0.0, 80.0]


def test_thread_counts_are_checked():
    import subprocess
    import sys

    # a thousand-fold count is refused before any thread is spawned, naming the limit
    with pytest.raises(vesselsim.ParameterError, match=r"threads = 100000 is out of range: 1\.\.="):
        vesselsim.Fleet("mariner", n=2, threads=100_000)
    assert vesselsim.Fleet("mariner", n=2, threads=2).n == 2
    # RAYON_NUM_THREADS, which rayon ignores when it is not a number, is checked (in a child
    # process: the variable is read once per process)
    code = "import vesselsim\ntry:\n    vesselsim.Fleet('mariner', n=1)\nexcept vesselsim.ParameterError as e:\n    print(e)\n"
    for value, expected in [("abc", "RAYON_NUM_THREADS: \"abc\" is not a thread count"), ("2", "")]:
        env = {**__import__("os").environ, "RAYON_NUM_THREADS": value}
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
        assert out.stdout.strip().startswith(expected) and (expected or out.stdout.strip() == ""), out


def test_a_state_outside_the_model_says_why():
    f = vesselsim.Fleet("mariner", n=2)
    x = f.state.copy()
    x[1, 0] = 0.0  # u = 0: the prime-system Mariner divides by U
    with pytest.raises(vesselsim.ParameterError, match=r"state of vessel 1: speed through the water U = 0"):
        f.set_state(x)


def test_history_in_memory_without_mcap():
    # a trajectory as numpy arrays, sampled every k steps from the start, and the run is the
    # same as stepping without recording
    f = vesselsim.Fleet("mariner", n=3, dt=0.1)
    g = vesselsim.Fleet("mariner", n=3, dt=0.1)
    f.set_controller("heading_pid", heading_deg=20.0)
    g.set_controller("heading_pid", heading_deg=20.0)
    h = f.step(steps=1005, record_every=50)
    assert g.step(steps=1005) is None
    assert isinstance(h, vesselsim.History) and len(h) == 21
    np.testing.assert_array_equal(f.state, g.state)
    np.testing.assert_allclose(h.t, np.arange(21) * 5.0, rtol=1e-12)
    assert h.state.shape == (21, 3, 7) and h.eta.shape == (21, 3, 6) and h.inputs.shape == (21, 3, 1)
    assert h.state[0, 0, 0] == h.nu[0, 0, 0] and np.all(h.eta[0, :, 5] == 0.0)
    # the heading rises towards the set-point, and the sample at 50 s is the state a plain run has there
    assert np.all(np.diff(h.eta[:8, 0, 5]) > 0.0)
    k = vesselsim.Fleet("mariner", n=3, dt=0.1)
    k.set_controller("heading_pid", heading_deg=20.0)
    k.step(steps=500)
    np.testing.assert_array_equal(h.state[10], k.state)
    df = h.to_dataframe(1)
    assert list(df.columns) == ["t", *h.state_names, "delta_c"] and len(df) == 21
    # commands given to a recording step are held as by a plain step
    a = vesselsim.Fleet("mariner", n=1, dt=0.1)
    b = vesselsim.Fleet("mariner", n=1, dt=0.1)
    ha = a.step(u=[0.1], steps=300, record_every=7)
    b.step(u=[0.1], steps=300)
    np.testing.assert_array_equal(a.state, b.state)
    assert np.all(ha.inputs[:, 0, 0] == 0.1) and len(ha) == 300 // 7 + 1
    with pytest.raises(ValueError, match="record_every"):
        a.step(steps=10, record_every=0)
    with pytest.raises(TypeError, match="record_every"):
        a.step(steps=10, record_every=2.5)
    with pytest.raises(IndexError, match="vessel 3"):
        h.to_dataframe(3)


def test_pid6_joystick_and_speed_from_python():
    rov = vesselsim.Fleet("rigid_body", n=2, dt=0.05, params={"r_g": [0.0, 0.0, 0.05]})
    dyn = rov.describe()["dynamics"]
    assert dyn["mass"].shape == (6, 6) and dyn["actuators"].shape == (6, 6)
    assert dyn["inputs"] == ["u1", "u2", "u3", "u4", "u5", "u6"]
    rov.set_controller("pid6", index=0, x=2.0, z=1.0, heading_deg=30.0, saturation="redistribute")
    rov.set_controller("joystick", index=1, tau=[5.0, 0, 0, 0, 0, 0])
    rov.step(steps=4000)
    np.testing.assert_allclose(rov.eta[0], [2.0, 0.0, 1.0, 0.0, 0.0, np.radians(30.0)], atol=1e-6)
    assert rov.nu[1, 0] > 0.4  # 5 N against 10 N s/m of surge damping: 0.5 m/s
    with pytest.raises(ValueError, match="saturation"):
        rov.set_controller("pid6", saturation="squash")
    with pytest.raises(ValueError, match="kp: 2 numbers"):
        rov.set_controller("pid6", kp=[1.0, 2.0])
    ship = vesselsim.Fleet("container", n=1, dt=0.1)
    ship.set_controller("speed", speed=8.0)
    ship.step(steps=6000)
    assert abs(ship.nu[0, 0] - 8.0) < 1e-6
    with pytest.raises(ValueError, match="speed needs a model with a shaft command"):
        vesselsim.Fleet("mariner", n=1).set_controller("speed", speed=8.0)


def test_depth_and_auv_autopilot_from_python():
    auv = vesselsim.Fleet("remus100", n=2, dt=0.05)
    assert auv.describe()["stern_plane"] == {"command": "delta_s", "state": None}
    auv.set_controller("depth", index=0, depth=5.0, method="pid")
    auv.set_controller("auv_autopilot", index=1, depth=8.0, heading_deg=-30.0, speed=1.5)
    h = auv.step(steps=4000, record_every=4000)
    assert abs(auv.eta[0, 2] - 5.0) < 1e-3
    np.testing.assert_allclose([auv.eta[1, 2], np.degrees(auv.eta[1, 5]), auv.nu[1, 0]], [8.0, -30.0, 1.5], atol=1e-3)
    assert h.t[-1] == pytest.approx(200.0)
    with pytest.raises(ValueError, match="depth: required"):
        auv.set_controller("depth")
    with pytest.raises(ValueError, match="stern plane"):
        vesselsim.Fleet("otter", n=1).set_controller("depth", depth=2.0)


def test_a_step_beyond_every_models_time_scales_is_refused():
    with pytest.raises(vesselsim.ParameterError, match=r"dt = 1\d+ is out of range: \(0, 10\] s"):
        vesselsim.Fleet("mariner", n=1, dt=1e300)
    with pytest.raises(ValueError, match=r"simulation\.dt: value 1e-300 s makes 1\.000e300 steps"):
        vesselsim.run_scenario({"simulation": {"dt": 1e-300, "duration": 1.0}, "fleet": [{"vessel": "mariner"}]})
