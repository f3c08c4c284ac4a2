"""The chapter 4 and 6 control laws by name from Python (the Rust tests hold their figures)."""

import numpy as np
import pytest

import vesselsim


def test_turning_and_adaptive_lq_steer_the_mariner():
    ships = vesselsim.Fleet("mariner", n=2, dt=0.1)
    ships.set_controller("turning", index=0, heading_deg=90.0, rate_deg_s=0.5, method="adaptive_fl")
    ships.set_controller("adaptive_lq", index=1, heading_deg=20.0)
    ships.step(steps=12000)
    np.testing.assert_allclose(np.degrees(ships.eta[:, 5]), [90.0, 20.0], atol=0.1)
    with pytest.raises(ValueError, match="rate_deg_s"):
        ships.set_controller("turning")
    with pytest.raises(ValueError, match="forgetting"):
        ships.set_controller("adaptive_lq", forgetting=1.5)


def test_model_based_laws_hold_an_rov_pose():
    rov = vesselsim.Fleet("rigid_body", n=2, dt=0.05, params={"r_g": [0.0, 0.0, 0.05]})
    dyn = rov.describe()["dynamics"]
    assert dyn["quadratic_damping"].shape == (6,) and dyn["coriolis"] is True
    rov.set_controller("slotine_li", index=0, x=1.0, z=0.5, heading_deg=45.0, initial_fraction=0.5)
    rov.set_controller("fl", index=1, x=-1.0, y=2.0)
    rov.step(steps=4800)
    np.testing.assert_allclose(rov.eta[0], [1.0, 0.0, 0.5, 0.0, 0.0, np.radians(45.0)], atol=1e-3)
    np.testing.assert_allclose(rov.eta[1], [-1.0, 2.0, 0.0, 0.0, 0.0, 0.0], atol=1e-6)
    with pytest.raises(ValueError, match="ka"):
        rov.set_controller("fl", ka=1.0)
    with pytest.raises(ValueError, match="dynamics"):
        vesselsim.Fleet("mariner", n=1).set_controller("adaptive_fl")


def test_rrs_and_auv_waypoints():
    ship = vesselsim.Fleet("container", n=1, dt=0.1)
    ship.set_controller("rrs", heading_deg=5.0)
    ship.step(steps=3000)
    assert abs(np.degrees(ship.eta[0, 5]) - 5.0) < 0.1
    with pytest.raises(ValueError, match="unstable"):
        ship.set_controller("rrs", omega_lp=0.1, omega_hp=0.05)
    auv = vesselsim.Fleet("remus100", n=1, dt=0.05)
    auv.set_controller("auv_autopilot", waypoints=[0, 0, 5, 150, 0, 10, 250, 100, 10, 250, 250, 5])
    auv.step(steps=8000)
    assert not auv.diverged.any()
    assert auv.eta[0, 1] > 150.0 and abs(auv.eta[0, 0] - 250.0) < 1.0
    with pytest.raises(ValueError, match="only with waypoints"):
        auv.set_controller("auv_autopilot", depth=3.0, lookahead=30.0)


def test_dp_on_the_osv_thrusters_and_the_supply_observer():
    osv = vesselsim.Fleet("osv", n=1, dt=0.05)
    units = osv.describe()["thrusters"]["units"]
    assert [u["azimuth"] for u in units] == [None, None, "alpha1", "alpha2"]
    osv.set_controller("dp", x=10.0, y=5.0, heading_deg=30.0)
    osv.step(steps=12000)
    np.testing.assert_allclose(osv.eta[0, [0, 1]], [10.0, 5.0], atol=1e-3)
    assert abs(np.degrees(osv.eta[0, 5]) - 30.0) < 0.05
    with pytest.raises(ValueError, match="own thrusters"):
        osv.set_controller("dp", t_n=2.0)
    supply = vesselsim.Fleet("supply", n=1, dt=0.05)
    supply.set_controller("dp", x=5.0, observer="passive", saturation="scale", wind_feedforward=1)
    supply.step(steps=8000)
    assert abs(supply.eta[0, 0] - 5.0) < 0.01
    with pytest.raises(ValueError, match="only with observer"):
        supply.set_controller("dp", observer_t_b=10.0)


def test_passive_and_cascaded_adaptive_on_lagging_actuators():
    rov = vesselsim.Fleet("rigid_body_actuated", n=1, dt=0.05, params={"actuator_time_constants": [2.0] * 6})
    assert rov.describe()["dynamics"]["actuator_lag"]["time_constants"] == [2.0] * 6
    rov.set_controller("cascaded_adaptive", x=1.0, z=0.5, omega_n=1.0, actuator_fraction=2.0)
    rov.step(steps=4800)
    np.testing.assert_allclose(rov.eta[0], [1.0, 0.0, 0.5, 0.0, 0.0, 0.0], atol=1e-3)
    assert not rov.diverged[0]
    plain = vesselsim.Fleet("rigid_body", n=1, dt=0.05)
    plain.add_disturbance("current", speed=0.2, direction_deg=30.0)
    plain.set_controller("passive_adaptive", x=-1.0, sigma=0.05)
    plain.step(steps=12000)
    np.testing.assert_allclose(plain.eta[0, :3], [-1.0, 0.0, 0.0], atol=1e-3)
    with pytest.raises(ValueError, match="actuator dynamics"):
        vesselsim.Fleet("rigid_body", n=1).set_controller("cascaded_adaptive")
