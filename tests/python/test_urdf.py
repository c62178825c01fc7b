"""Robot.from_urdf: the exported built-in model round-trips, lift(robot=...)
plans with it, a file without inertia is kinematics-only, bad files raise."""

import numpy as np
import pytest

import m16ib
from conftest import random_states, run_cli, shared_testdata


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    """`m16ib urdf -o FILE` of the built-in model, without payload."""
    path = tmp_path_factory.mktemp("urdf") / "m16ib.urdf"
    run_cli("urdf", "-o", path)
    return path


def test_the_exported_model_loads_back_as_the_built_in_one(exported, rng):
    builtin = m16ib.Robot.m16ib(payload=2.0)
    loaded = m16ib.Robot.from_urdf(exported, payload=2.0)
    q = random_states(rng, builtin, 50)
    qd, qdd = rng.uniform(-2, 2, (50, 6)), rng.uniform(-5, 5, (50, 6))
    np.testing.assert_allclose(loaded.fk(q), builtin.fk(q), rtol=0, atol=1e-12)
    np.testing.assert_allclose(loaded.jacobian(q), builtin.jacobian(q), rtol=0, atol=1e-12)
    tau, ref = loaded.rnea(q, qd, qdd), builtin.rnea(q, qd, qdd)
    assert np.max(np.abs(tau - ref)) < 1e-12 * (1 + np.max(np.abs(ref)))
    assert loaded.payload == pytest.approx(2.0)


def test_lift_with_the_exported_robot_equals_the_built_in_lift(exported):
    loaded = m16ib.Robot.from_urdf(exported)
    a, b = m16ib.lift(mass=2.0), m16ib.lift(mass=2.0, robot=loaded)
    for name in ("q", "qd", "qdd", "tau"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.max(np.abs(x - y)) < 1e-9 * (1 + np.max(np.abs(x))), name


def test_a_file_without_inertia_is_for_kinematics_only():
    robot = m16ib.Robot.from_urdf(shared_testdata("fanuc_m16ib20.urdf"))
    q = np.zeros(6)
    pose = robot.fk(q)
    assert pose.shape == (4, 4)
    np.testing.assert_allclose(pose[:3, :3] @ pose[:3, :3].T, np.eye(3), atol=1e-12)
    assert robot.jacobian(q).shape == (6, 6)
    with pytest.raises(ValueError, match="inertial"):
        robot.rnea(q, q, q)
    with pytest.raises(ValueError, match="inertial"):
        m16ib.lift(robot=robot, q0=q)


def test_bad_files_raise(tmp_path):
    with pytest.raises(OSError):
        m16ib.Robot.from_urdf(tmp_path / "missing.urdf")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/>")
    with pytest.raises(ValueError, match="XML"):
        m16ib.Robot.from_urdf(bad)
    five = tmp_path / "five.urdf"
    links = "".join(f"<link name='l{i}'/>" for i in range(6))
    joints = "".join(
        f"<joint name='j{i}' type='continuous'><parent link='l{i - 1}'/><child link='l{i}'/></joint>" for i in range(1, 6)
    )
    five.write_text(f"<robot name='five'>{links}{joints}</robot>")
    with pytest.raises(ValueError, match="exactly 6"):
        m16ib.Robot.from_urdf(five)
    with pytest.raises(ValueError, match="payload"):
        m16ib.Robot.from_urdf(five, payload=-1.0)
