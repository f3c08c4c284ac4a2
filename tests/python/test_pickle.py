"""A Fleet pickles, deep-copies and moves to another process, and continues bit-identically."""

import copy
import multiprocessing
import pickle

import numpy as np
import pytest

import vesselsim


def _busy_fleet() -> vesselsim.Fleet:
    f = vesselsim.Fleet("mariner", n=6, dt=0.1, integrator="ab2", seed=3,
                        params={"Nr": np.linspace(-180e-5, -150e-5, 6)}, threads=2)
    f.set_controller("heading_pid", heading_deg=30.0)
    f.set_controller("zigzag", index=5)
    f.add_disturbance("gauss_markov_current", speed=0.5, mu=0.01, sigma=0.1)
    f.add_disturbance("wind", speed=12.0, direction_deg=60.0, gust="harris")
    f.add_disturbance("waves", hs=3.0, tp=9.0, components=20, length=160.0, beam=23.0, draft=8.0,
                      shared=True)
    f.step(steps=150)
    return f


def _continue(blob: bytes) -> np.ndarray:
    g = pickle.loads(blob)
    g.step(steps=100)
    return g.state


def test_pickle_and_deepcopy_continue_bit_identically():
    f = _busy_fleet()
    for g in (pickle.loads(pickle.dumps(f)), copy.deepcopy(f), copy.copy(f),
              vesselsim.Fleet.from_bytes(f.to_bytes())):
        assert g.t == f.t and g.vessel == f.vessel and g.n == f.n
        assert np.array_equal(g.state, f.state) and np.array_equal(g.inputs, f.inputs)
        assert np.array_equal(g.params["Nr"], f.params["Nr"])
    copies = [pickle.loads(pickle.dumps(f)), copy.deepcopy(f)]
    f.step(steps=100)
    for g in copies:
        g.step(steps=100)
        assert np.array_equal(g.state, f.state), "a copy diverged from its original"
    # a copy is independent: stepping it leaves the original alone
    g = copy.deepcopy(f)
    g.step(steps=10)
    assert g.t > f.t


def test_a_fleet_moves_to_another_process_and_continues():
    f = _busy_fleet()
    blob = pickle.dumps(f)
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(1) as pool:
        remote = pool.apply(_continue, (blob,))
    f.step(steps=100)
    assert np.array_equal(remote, f.state)


def test_diverged_vessels_stay_diverged_in_the_copy():
    f = vesselsim.Fleet("remus100", n=2)
    f.step(u=np.array([[0.0, -np.radians(10.0), 1000.0]] * 2), steps=3000)
    g = pickle.loads(pickle.dumps(f))
    assert g.divergence == f.divergence


def test_other_bytes_are_a_parameter_error():
    with pytest.raises(vesselsim.ParameterError, match="not a saved vesselsim fleet"):
        vesselsim.Fleet.from_bytes(b"not a fleet")
    data = vesselsim.Fleet("mariner", n=1).to_bytes()
    with pytest.raises(vesselsim.ParameterError):
        vesselsim.Fleet.from_bytes(data[: len(data) // 2])
