"""The closed-form IK from Python: Robot.ik_all, ik_nearest and ik_all_batch
against the forward kinematics, each other, and the CLI's `m16ib ik`."""

import re

import numpy as np
import pytest

import m16ib
from conftest import releases_the_gil, run_cli, shared_testdata

CONFIG = re.compile(r"^[NF] [UD] [TB], -?\d+, -?\d+, -?\d+$")


def within(robot, q):
    return bool(np.all(q >= robot.q_min) and np.all(q <= robot.q_max))


def random_q(rng, robot, n):
    return rng.uniform(robot.q_min, robot.q_max, size=(n, 6))


def test_ik_all_round_trip(robot, rng):
    for q in random_q(rng, robot, 200):
        pose = robot.fk(q)
        sols = robot.ik_all(pose)
        assert 1 <= len(sols) <= 8
        for s in sols:
            assert s.q.shape == (6,)
            assert np.abs(robot.fk(s.q) - pose).max() < 1e-10
            assert CONFIG.match(s.config), s.config
            assert s.within_limits == within(robot, s.q)
            assert s.singular is None
            assert "IkSolution(config=" in repr(s)
        gaps = [np.abs((s.q - q + np.pi) % (2 * np.pi) - np.pi).max() for s in sols]
        assert min(gaps) < 1e-7
        assert len({s.config[:5] for s in sols}) == len(sols)


def test_ik_nearest_returns_the_reference_branch(robot, rng):
    for q in random_q(rng, robot, 200):
        s = robot.ik_nearest(robot.fk(q), q)
        assert np.abs(s.q - q).max() < 1e-7
        assert s.within_limits


def test_ik_all_batch_equals_per_pose_calls(robot, rng):
    q = random_q(rng, robot, 300)
    poses = robot.fk(q)
    far = np.eye(4)
    far[:3, 3] = [5.0, 0.0, 1.0]
    poses = np.concatenate([poses, far[None]])
    qs, valid = robot.ik_all_batch(poses)
    assert qs.shape == (301, 8, 6) and valid.shape == (301, 8) and valid.dtype == np.bool_
    order = ["N U T", "F U T", "N D T", "F D T", "N U B", "F U B", "N D B", "F D B"]
    for k in range(300):
        sols = robot.ik_all(poses[k])
        assert valid[k].sum() == len(sols)
        for s in sols:
            j = order.index(s.config[:5])
            assert valid[k, j] and np.array_equal(qs[k, j], s.q)
        assert np.isnan(qs[k][~valid[k]]).all()
    # The unreachable pose: all NaN, nothing valid, no exception.
    assert not valid[300].any() and np.isnan(qs[300]).all()


def test_ik_all_batch_releases_the_gil(robot):
    def make(n):
        poses = np.repeat(robot.fk(np.zeros(6))[None], n, axis=0)
        return lambda: robot.ik_all_batch(poses)

    qs, valid = releases_the_gil(make, 50_000)
    assert qs.shape[1:] == (8, 6) and qs.shape[0] >= 50_000 and valid.any(axis=1).all()


def test_errors(robot):
    far = np.eye(4)
    far[:3, 3] = [5.0, 0.0, 1.0]
    with pytest.raises(m16ib.IkError, match="out of reach.*beyond the arm's reach"):
        robot.ik_all(far)
    with pytest.raises(m16ib.IkError, match="out of reach"):
        robot.ik_nearest(far, np.zeros(6))
    bad = np.eye(4)
    bad[0, 0] = 2.0
    with pytest.raises(ValueError, match="^pose: the rotation"):
        robot.ik_all(bad)
    with pytest.raises(ValueError, match=r"^poses\[1\]: the rotation"):
        robot.ik_all_batch(np.stack([np.eye(4), bad]))
    with pytest.raises(ValueError, match=r"^poses: expected shape \(N, 4, 4\)"):
        robot.ik_all_batch(np.eye(4))
    with pytest.raises(ValueError, match="^q_ref"):
        robot.ik_nearest(np.eye(4), [0.0, 0.0, np.nan, 0.0, 0.0, 0.0])


def test_the_cli_prints_the_same_solutions(robot):
    out = run_cli("ik", "--units", "m-rad", "--pose", "1.2,0.1,0.9,3.0,-0.2,0.5").stdout
    rows = [line for line in out.splitlines()[2:]]
    c, s = np.cos, np.sin
    w, p, r = 3.0, -0.2, 0.5
    rx = np.array([[1, 0, 0], [0, c(w), -s(w)], [0, s(w), c(w)]])
    ry = np.array([[c(p), 0, s(p)], [0, 1, 0], [-s(p), 0, c(p)]])
    rz = np.array([[c(r), -s(r), 0], [s(r), c(r), 0], [0, 0, 1]])
    pose = np.eye(4)
    pose[:3, :3] = rz @ ry @ rx
    pose[:3, 3] = [1.2, 0.1, 0.9]
    sols = robot.ik_all(pose)
    assert len(rows) == len(sols) == 8
    for line, sol in zip(rows, sols, strict=False):
        assert line[:16].strip() == sol.config
        assert np.abs(np.array([float(x) for x in line[16:].split()[:6]]) - sol.q).max() < 1e-6


def test_the_ros_industrial_urdf_in_its_own_convention():
    path = shared_testdata("fanuc_m16ib20.urdf")
    robot = m16ib.Robot.from_urdf(str(path))
    q = np.array([0.3, 0.4, -0.2, 0.5, -0.6, 0.7])
    sols = robot.ik_all(robot.fk(q))
    assert len(sols) == 8
    mine = min(sols, key=lambda s: np.abs(s.q - q).max())
    assert np.abs(mine.q - q).max() < 1e-9
    # joint_5 < 0: flip; the wrist centre in front of J1, the elbow up.
    assert mine.config == "F U T, 0, 0, 0"
