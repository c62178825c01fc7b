"""m16ib.sweep and m16ib.distributed.sweep: each row is lift() at that point alone, the
rows in grid order whatever the threads, unreachable points as rows, and the Dask sweep equal
to the local one."""

import math
from pathlib import Path

import numpy as np
import pytest

import m16ib

ROOT = Path(__file__).resolve().parents[2]
LIMITS = {"torque_nm": [1000, 300, 200, 100, 100, 100]}


def rms(t, tau):
    # ∫ τ² dt by the trapezoid rule, written out (not the code under test).
    e = sum(0.5 * (t[k] - t[k - 1]) * (tau[k] ** 2 + tau[k - 1] ** 2) for k in range(1, len(t)))
    return math.sqrt(e / (t[-1] - t[0]))


def test_rows_are_lift_at_each_point_in_grid_order():
    table = m16ib.sweep(mass="0,5", height=[0.2, 0.6, 3.0], time="2:10:4", limits=LIMITS, jobs=2)
    assert list(table["mass"]) == [0.0] * 9 + [5.0] * 9
    assert list(table["height"][:9]) == [0.2] * 3 + [0.6] * 3 + [3.0] * 3
    assert list(table["time"][:3]) == [2.0, 6.0, 10.0]
    for k in range(18):
        m, h, t = table["mass"][k], table["height"][k], table["time"][k]
        if h == 3.0:  # out of reach: a row with the reason, no figures
            assert not table["feasible"][k]
            assert "inverse kinematics" in table["reason"][k] or "reach" in table["reason"][k]
            assert np.isnan(table["peak_tau2"][k])
            with pytest.raises(m16ib.IkError):
                m16ib.lift(mass=m, height=h, time=t)
            continue
        traj = m16ib.lift(mass=m, height=h, time=t)
        s = traj.summary_dict()
        for i in range(6):
            assert table[f"peak_tau{i + 1}"][k] == s["joints"][i]["peak_torque_nm"]
            assert table[f"speed_use{i + 1}"][k] == s["joints"][i]["speed_use_percent"]
            assert table[f"rms_tau{i + 1}"][k] == pytest.approx(rms(traj.t, traj.tau[:, i]), rel=1e-12, abs=1e-15)
        margin = min(j["range_margin_rad"] for j in s["joints"])
        assert table["range_margin_deg"][k] == math.degrees(margin)
        over = s["joints"][1]["peak_torque_nm"] > 300
        assert table["feasible"][k] == (not over)
        assert table["binding"][k] == "joint 2 torque"


def test_threads_do_not_change_the_rows():
    a = m16ib.sweep(mass="0:10:5", height="0.2,0.4", time="1,5", jobs=1)
    b = m16ib.sweep(mass="0:10:5", height="0.2,0.4", time="1,5", jobs=2)
    assert a.keys() == b.keys()
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])


def test_min_time_matches_lift_min():
    table = m16ib.sweep(mass=[2.0], height=[0.2, 0.4], time="min", limits=LIMITS)
    for k, h in enumerate([0.2, 0.4]):
        traj = m16ib.lift(mass=2.0, height=h, time="min", limits=LIMITS)
        assert table["min_time"][k] == pytest.approx(traj.duration, rel=1e-12)
        assert table["peak_tau2"][k] == traj.summary_dict()["joints"][1]["peak_torque_nm"]
        assert table["feasible"][k]


def test_bad_arguments_name_themselves():
    with pytest.raises(ValueError, match="mass"):
        m16ib.sweep(mass="1:2:0", height=0.2, time=10)
    with pytest.raises(ValueError, match="height"):
        m16ib.sweep(mass=2, height="a,b", time=10)
    with pytest.raises(ValueError, match="dt"):
        m16ib.sweep(mass=2, height=0.2, time=0.5)
    with pytest.raises(ValueError, match="time"):
        m16ib.sweep(mass=2, height=0.2, time=[])
    with pytest.raises(ValueError, match="rows"):
        m16ib.sweep(mass=2, height=0.2, time=10, rows=(0, 5))


def test_to_pandas():
    pytest.importorskip("pandas", reason="pandas is not installed")
    df = m16ib.sweep(mass=2, height=0.2, time="5,10").to_pandas()
    assert list(df["time"]) == [5.0, 10.0]


def test_distributed_sweep_on_a_local_cluster_equals_the_local_sweep():
    distributed = pytest.importorskip("dask.distributed", reason="dask[distributed] is not installed")
    grid = dict(mass="0:10:5", height="0.2,3.0", time="1,5,10", limits=LIMITS)
    local = m16ib.sweep(**grid)
    robot_file, drives_file = ROOT / "examples/robots/m16ib.json", ROOT / "examples/drives-m16ib-illustrative.json"
    sized = m16ib.sweep(
        **grid, robot=m16ib.Robot.from_file(str(robot_file)), drives=m16ib.Drives.from_json(str(drives_file)), dwell=1.0
    )
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            remote = m16ib.distributed.sweep(client, chunks=5, **grid)
            # Robot and drives files, opened on each worker.
            remote_sized = m16ib.distributed.sweep(client, **grid, robot=robot_file, drives=str(drives_file), dwell=1.0)
            with pytest.raises(TypeError, match="path"):
                m16ib.distributed.sweep(client, **grid, drives=m16ib.Drives.from_json(str(drives_file)))
    for a, b in [(local, remote), (sized, remote_sized)]:
        assert a.keys() == b.keys()
        for k in a:
            np.testing.assert_array_equal(a[k], b[k])
    assert "rms_tau_motor2" in remote_sized and remote_sized.rows == 18
