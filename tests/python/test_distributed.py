"""Campaigns on a Dask cluster: the same table as one process, also when a worker dies mid-campaign."""

import os
import signal
import time

import pandas as pd
import pytest
from distributed import Client, LocalCluster, get_task_stream

import vesselsim
from vesselsim.distributed import run_campaign


def campaign(count, duration, psi_spread=5.0):
    return {
        "simulation": {"dt": 0.1, "duration": duration, "seed": 9},
        "fleet": [
            {
                "vessel": "mariner",
                "count": count,
                "controller": {"type": "heading_pid", "heading_deg": 30.0},
                "disturbances": [{"type": "current", "speed": 0.5, "direction_deg": 90.0}],
                "disperse": {
                    "params.Nr": {"normal_relative": 0.1},
                    "params.Nv": {"normal_relative": 0.1},
                    "initial.psi_deg": {"uniform": [-psi_spread, psi_spread]},
                    "disturbances.0.speed": {"normal": [0.5, 0.2], "clip": [0.0, 1.5]},
                },
            }
        ],
        "campaign": {"sampling": "lhs"},
        "metrics": [
            {"name": "overshoot_deg", "signal": "heading_error_deg", "reduce": "max"},
            {"name": "rms_rudder_deg", "signal": "delta_deg", "reduce": "rms"},
        ],
        "criteria": [{"name": "small_overshoot", "expr": "overshoot_deg < 10.0"}],
        # shards write no log, whatever the file asks
        "record": {"path": "never-written.mcap", "first": 1},
    }


@pytest.fixture(scope="module")
def client():
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_shards_on_two_workers_give_the_single_process_table(client, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    sc = campaign(count=37, duration=60.0)
    seen = []
    with get_task_stream(client) as stream:
        df = run_campaign(sc, client, shards=5, progress=lambda done, total: seen.append((done, total)))
    # both workers took shards
    assert len({t["worker"] for t in stream.data if t["key"].startswith("vesselsim-shard-")}) == 2
    one = vesselsim.run_scenario(sc, record=False).results
    pd.testing.assert_frame_equal(df, one, check_exact=True)
    assert df.attrs == one.attrs
    assert seen == [(k, 5) for k in range(1, 6)]
    assert not (tmp_path / "never-written.mcap").exists()
    # the table written from the cluster reads back as the engine's own
    df2 = run_campaign(sc, client, shards=3, results=tmp_path / "r.parquet", progress=False)
    pd.testing.assert_frame_equal(df2, one, check_exact=True)
    back = vesselsim.read_results(tmp_path / "r.parquet")
    pd.testing.assert_frame_equal(back, one, check_exact=True, check_dtype=False)
    assert back.attrs == one.attrs
    vesselsim.run_scenario(sc, record=False, results=tmp_path / "engine.csv")
    run_campaign(sc, client, shards=2, results=tmp_path / "dask.csv", progress=False)
    a = vesselsim.read_results(tmp_path / "engine.csv")
    b = vesselsim.read_results(tmp_path / "dask.csv")
    pd.testing.assert_frame_equal(a, b, check_exact=True)


def test_bad_requests_fail_at_the_client(client, tmp_path):
    sc = campaign(count=4, duration=1.0)
    with pytest.raises(ValueError, match=r"shards = 5 out of range 1\.\.4"):
        run_campaign(sc, client, shards=5)
    with pytest.raises(ValueError, match="shards = 0"):
        run_campaign(sc, client, shards=0)
    with pytest.raises(TypeError, match="shards must be a whole number"):
        run_campaign(sc, client, shards=2.5)
    bad = campaign(count=4, duration=1.0)
    bad["fleet"][0]["disperse"]["params.Nq"] = {"normal_relative": 0.1}
    with pytest.raises(vesselsim.ScenarioError, match="params.Nq"):
        run_campaign(bad, client, shards=2)
    (tmp_path / "r.parquet").write_text("keep me")
    with pytest.raises(FileExistsError):
        run_campaign(sc, client, shards=2, results=tmp_path / "r.parquet")
    assert (tmp_path / "r.parquet").read_text() == "keep me"


def test_a_worker_killed_mid_campaign_leaves_the_table_unchanged(client, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    # four shards of about a second each on one core
    sc = campaign(count=2400, duration=600.0)
    pids_before = client.run(os.getpid)
    killed = []

    def kill_a_busy_worker():
        # wait until a shard is running on some worker, then SIGKILL that worker's process
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            busy = [w for w, keys in client.processing().items() if keys]
            if busy:
                pid = pids_before.get(busy[0])
                if pid is not None:
                    time.sleep(0.3)
                    os.kill(pid, signal.SIGKILL)
                    killed.append(pid)
                return
            time.sleep(0.02)

    import threading

    t = threading.Thread(target=kill_a_busy_worker)
    t.start()
    df = run_campaign(sc, client, shards=4, progress=False)
    t.join()
    assert killed, "no shard was seen running"
    # the killed worker is gone (its nanny started a new process)
    with pytest.raises(ProcessLookupError):
        os.kill(killed[0], 0)
    one = vesselsim.run_scenario(sc, record=False, threads=2).results
    pd.testing.assert_frame_equal(df, one, check_exact=True)
    assert len(df) == 2400
