"""vesselsim.plot draws what it is given (Agg backend, no display)."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

import vesselsim  # noqa: E402
from vesselsim import env, plot  # noqa: E402


def test_trial_figures_show_the_trial_data():
    tc = vesselsim.trial("turn", rudder_deg=35.0, duration=600.0)
    ax = plot.turning_circle(tc)
    line = ax.get_lines()[0]
    np.testing.assert_array_equal(line.get_xdata(), tc["trajectory"]["y"])   # east to the right
    np.testing.assert_array_equal(line.get_ydata(), tc["trajectory"]["x"])   # north up
    zz = vesselsim.trial("zigzag", rudder_deg=10.0, duration=300.0)
    ax = plot.zigzag(zz)
    heading, rudder = ax.get_lines()[:2]
    np.testing.assert_allclose(heading.get_ydata(), np.degrees(zz["trajectory"]["psi"]))
    assert np.max(np.abs(rudder.get_ydata())) <= 10.0 + 1e-9
    sp = vesselsim.trial("spiral", angles_deg=[10, 0, -10], hold=600.0)
    ax = plot.spiral(sp)
    np.testing.assert_array_equal(ax.get_lines()[0].get_xdata(), [10.0, 0.0, -10.0])
    b = vesselsim.trial("bech", "mariner", angles_deg=[-0.2, 0.0, 0.2])
    assert len(plot.spiral(b).get_lines()[0].get_xdata()) == 3


def test_tracks_and_spectrum(tmp_path):
    vesselsim.run_scenario({"simulation": {"dt": 0.5, "duration": 60.0},
                            "fleet": [{"vessel": "mariner", "count": 3, "disperse": {"psi_deg": 30.0}}],
                            "record": {"every": 2}}, out=tmp_path / "r.mcap")
    data = vesselsim.read_mcap(tmp_path / "r.mcap")
    ax = plot.tracks(data)
    assert len(ax.get_lines()) == 3 and ax.get_title() == "3 tracks"
    assert len(plot.tracks(data, limit=2).get_lines()) == 2
    w = np.linspace(0.2, 2.5, 100)
    ax = plot.spectrum(w, env.jonswap(w, 3.0, 9.0, 3.3), label="JONSWAP", hs=3.0)
    assert ax.get_title() == "Wave spectrum, H_s = 3 m"
