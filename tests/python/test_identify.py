"""Payload identification from Python: the regressor against the difference of two rnea calls
(π from the payload by the parallel-axis theorem, in numpy) and, when installed, against
Pinocchio's joint torque regressor; identify_payload on torques of the loaded arm."""

import numpy as np
import pytest

import m16ib
from conftest import run_cli

TRUE = m16ib.Payload(
    7.0, [0.05, -0.02, 0.12], [[0.08, 0.01, -0.005], [0.01, 0.06, 0.004], [-0.005, 0.004, 0.05]]
)


def parameters(p):
    """π = (m, m·c, I about O7 as I_xx, I_xy, I_yy, I_xz, I_yz, I_zz) by the parallel-axis theorem."""
    m, c = p.mass, np.asarray(p.com)
    i = np.asarray(p.inertia) + m * (c @ c * np.eye(3) - np.outer(c, c))
    return np.array([m, *(m * c), i[0, 0], i[0, 1], i[1, 1], i[0, 2], i[1, 2], i[2, 2]])


def excitation(robot, n=2001, period=4.0, span=8.0):
    t = np.linspace(0, span, n)
    w = 2 * np.pi / period
    amp = np.array([0.5, 0.3, 0.3, 1.2, 0.9, 1.4])
    q0 = 0.5 * (np.asarray(robot.q_min) + np.asarray(robot.q_max))
    q, qd, qdd = np.tile(q0, (n, 1)), np.zeros((n, 6)), np.zeros((n, 6))
    for i in range(6):
        for k in range(1, 4):
            a, lw, ph = amp[i] / (2 * k), k * w, 0.7 * i * k
            q[:, i] += a * np.sin(lw * t + ph)
            qd[:, i] += a * lw * np.cos(lw * t + ph)
            qdd[:, i] -= a * lw * lw * np.sin(lw * t + ph)
    return t, q, qd, qdd


def test_the_regressor_gives_the_payload_s_torques(rng):
    bare, loaded = m16ib.Robot.m16ib(payload=0.0), m16ib.Robot.m16ib(payload=TRUE)
    q = rng.uniform(bare.q_min, bare.q_max, size=(50, 6))
    qd, qdd = rng.normal(size=(50, 6)), rng.normal(scale=5, size=(50, 6))
    y = bare.payload_regressor(q, qd, qdd)
    assert y.shape == (50, 6, 10)
    np.testing.assert_allclose(y @ parameters(TRUE), loaded.rnea(q, qd, qdd) - bare.rnea(q, qd, qdd), rtol=1e-10, atol=1e-9)
    np.testing.assert_array_equal(bare.payload_regressor(q[3], qd[3], qdd[3]), y[3])


def test_the_regressor_is_pinocchio_s_for_a_body_at_the_flange(rng, tmp_path):
    pin = pytest.importorskip("pinocchio", reason="Pinocchio (pip install pin) is not installed")
    urdf = tmp_path / "m16ib.urdf"
    run_cli("urdf", "-o", urdf)
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    tool = model.frames[model.getFrameId("tool0")].placement  # F7 in joint 6's frame
    # π in F7 to π in joint 6's frame: linear, column by column, as differences from a real
    # body (Pinocchio's Inertia divides by the mass, so a unit vector of π is none).
    def act(pi):
        return tool.act(pin.Inertia.FromDynamicParameters(pi)).toDynamicParameters()

    base = np.array([1.0, 0, 0, 0, 1.0, 0, 1.0, 0, 0, 1.0])
    to6 = np.column_stack([act(base + np.eye(10)[k]) - act(base) for k in range(10)])
    robot = m16ib.Robot.m16ib(payload=0.0)
    for _ in range(20):
        q = rng.uniform(robot.q_min, robot.q_max)
        qd, qdd = rng.normal(size=6), rng.normal(scale=5, size=6)
        y = pin.computeJointTorqueRegressor(model, data, q, qd, qdd)
        np.testing.assert_allclose(robot.payload_regressor(q, qd, qdd), y[:, 50:60] @ to6, rtol=1e-9, atol=1e-9)


def test_identify_payload_recovers_the_payload_and_gives_a_usable_one(rng):
    bare, loaded = m16ib.Robot.m16ib(payload=0.0), m16ib.Robot.m16ib(payload=TRUE)
    t, q, qd, qdd = excitation(bare)
    tau = loaded.rnea(q, qd, qdd) + rng.normal(scale=0.5, size=q.shape)
    e = m16ib.identify_payload(bare, q, tau, qd=qd, qdd=qdd)
    assert abs(e.mass - 7.0) < 0.07 and np.abs(e.com - TRUE.com).max() < 2e-3
    assert np.abs(e.inertia - TRUE.inertia).max() < 0.1 * np.abs(TRUE.inertia).max()
    assert e.physical and e.violations == [] and e.samples == len(t)
    assert np.all(e.residual_rms > 0.4) and np.all(e.residual_rms < 0.6)
    assert np.all(np.abs(e.parameters - parameters(TRUE)) < 5 * e.parameters_std + 1e-12)
    # The estimate drives the model: the loaded arm's torques again, to the noise.
    again = m16ib.Robot.m16ib(payload=e.payload)
    assert np.sqrt(np.mean((again.rnea(q, qd, qdd) - tau) ** 2)) < 0.6
    # Rates from q itself (exact data: central differences are good to ~1e-4 here).
    clean = loaded.rnea(q, qd, qdd)
    d = m16ib.identify_payload(bare, q, clean, dt=t[1] - t[0], known_mass=7.0)
    assert d.mass == 7.0 and d.mass_std == 0.0 and np.abs(d.com - TRUE.com).max() < 2e-3
    assert "PayloadEstimate" in repr(d)


def test_identify_payload_refuses_what_cannot_be_identified():
    bare, loaded = m16ib.Robot.m16ib(payload=0.0), m16ib.Robot.m16ib(payload=TRUE)
    q = np.tile([0.1, -0.3, 0.2, 0.4, -0.5, 0.3], (100, 1))
    z = np.zeros_like(q)
    tau = loaded.rnea(q, z, z)
    with pytest.raises(ValueError, match="does not excite.*I_xx"):
        m16ib.identify_payload(bare, q, tau, qd=z, qdd=z)
    with pytest.raises(ValueError, match="qd"):
        m16ib.identify_payload(bare, q, tau, qd=z)
    with pytest.raises(ValueError, match="dt"):
        m16ib.identify_payload(bare, q, tau, dt=-1.0)
    with pytest.raises(ValueError, match="tau"):
        m16ib.identify_payload(bare, q, tau[:, :5], qd=z, qdd=z)
    bad = q.copy()
    bad[3, 2] = np.nan
    with pytest.raises(ValueError, match="q"):
        m16ib.identify_payload(bare, bad, tau, qd=z, qdd=z)
    # Torques of the wrong sign: a result reported as no real body, and no Payload of it.
    _, q2, qd2, qdd2 = excitation(bare, n=401)
    flipped = 2 * bare.rnea(q2, qd2, qdd2) - loaded.rnea(q2, qd2, qdd2)
    e = m16ib.identify_payload(bare, q2, flipped, qd=qd2, qdd=qdd2)
    assert not e.physical and any(v.startswith("m > 0") for v in e.violations)
    with pytest.raises(ValueError, match="no real body"):
        e.payload  # noqa: B018


def test_the_joint_torque_regressor_is_pinocchio_s(rng, tmp_path):
    # The arm read from its URDF: m16ib's frame F_{i+1} of link i's parameters and Pinocchio's
    # joint frame i share the origin O_i and differ by the rotation of the placement M_i.
    pin = pytest.importorskip("pinocchio", reason="Pinocchio (pip install pin) is not installed")
    urdf = tmp_path / "m16ib.urdf"
    run_cli("urdf", "-o", urdf)
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    robot = m16ib.Robot.from_urdf(urdf, payload=0.0)
    placements = [model.jointPlacements[i + 1] for i in range(1, 6)] + [model.frames[model.getFrameId("tool0")].placement]

    def mapping(m):
        rot = pin.SE3(m.rotation, np.zeros(3))
        base = np.array([1.0, 0, 0, 0, 1.0, 0, 1.0, 0, 0, 1.0])

        def act(pi):
            return rot.act(pin.Inertia.FromDynamicParameters(pi)).toDynamicParameters()

        return np.column_stack([act(base + np.eye(10)[k]) - act(base) for k in range(10)])

    maps = [mapping(m) for m in placements]
    for _ in range(10):
        q = rng.uniform(robot.q_min, robot.q_max)
        qd, qdd = rng.normal(size=6), rng.normal(scale=5, size=6)
        ours = robot.joint_torque_regressor(q, qd, qdd)
        ref = pin.computeJointTorqueRegressor(model, data, q, qd, qdd)
        for i in range(6):
            np.testing.assert_allclose(ours[:, 10 * i : 10 * i + 10], ref[:, 10 * i : 10 * i + 10] @ maps[i], rtol=1e-9, atol=1e-9)
