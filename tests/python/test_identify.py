"""Payload identification from Python: the regressor against the difference of two rnea calls
(π from the payload by the parallel-axis theorem, in numpy) and, when installed, against
Pinocchio's joint torque regressor; identify_payload on torques of the loaded arm."""

import json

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


def stacked_condition(robot, traj):
    """σ_max/σ_min of the (6N, 10) stacked payload regressor, by numpy's SVD."""
    y = robot.payload_regressor(traj.q, traj.qd, traj.qdd).reshape(-1, 10)
    return np.linalg.cond(y)


def test_excite_gives_a_rest_to_rest_motion_of_least_condition_number():
    bare = m16ib.Robot.m16ib(payload=0.0)
    q0 = np.array([0.2, -0.1, 0.3, 0.0, 0.4, 0.0])
    limits = {"acceleration_deg_s2": [200, 200, 250, 450, 450, 600]}
    e = m16ib.excite(bare, q0=q0, limits=limits, seed=3)
    traj = e.trajectory
    assert traj.q.shape == (1001, 6) and traj.t[-1] == pytest.approx(10.0)
    for k in (0, -1):
        np.testing.assert_allclose(traj.q[k], q0, atol=1e-12)
        np.testing.assert_allclose(traj.qd[k], 0, atol=1e-12)
        np.testing.assert_allclose(traj.qdd[k], 0, atol=1e-12)
    np.testing.assert_array_equal(traj.q[:, :3], np.tile(q0[:3], (1001, 1)))
    assert np.all(np.abs(np.degrees(traj.qdd)) <= np.array(limits["acceleration_deg_s2"]))
    assert np.all(np.abs(traj.qd) <= np.asarray(bare.qd_max))
    assert e.condition_number == pytest.approx(stacked_condition(bare, traj), rel=1e-6)
    random = e.random_condition_numbers
    assert len(random) == 31 and np.all(np.diff(random) >= 0)
    assert e.condition_number < random[0]
    # The torques are the robot's along the motion; the JSON is the CLI's file.
    np.testing.assert_allclose(traj.tau, bare.rnea(traj.q, traj.qd, traj.qdd), rtol=1e-12, atol=1e-9)
    doc = json.loads(e.to_json())
    assert doc["format"] == "m16ib-excitation" and doc["joints"] == [4, 5, 6] and doc["seed"] == 3
    assert doc["condition_number"] == e.condition_number
    np.testing.assert_array_equal(np.array(doc["a_rad_s"]).T, e.a)
    # The series written out reproduces the samples.
    w = 2 * np.pi / 10.0
    lw = w * np.arange(1, 6)
    t = traj.t[:, None, None]
    series = e.offset + np.sum(e.a / lw[:, None] * np.sin(lw[:, None] * t) - e.b / lw[:, None] * np.cos(lw[:, None] * t), axis=1)
    np.testing.assert_allclose(series, traj.q, atol=1e-12)
    joint, quantity = e.binding
    assert joint in (4, 5, 6) and quantity in ("angle", "speed", "acceleration")


def test_excite_refuses_bad_arguments_by_name():
    for kwargs, name in [
        ({"harmonics": 1}, "harmonics"),
        ({"period": float("nan")}, "period"),
        ({"joints": [7]}, "joints"),
        ({"joints": []}, "joints"),
        ({"q0": [0, 0, 0, 0, 3.0, 0]}, "q0"),
        ({"q0": [0, 0, 0]}, "q0"),
        ({"dt": 0.0}, "dt"),
        ({"limits": {"speed": [1] * 6}}, "speed"),
    ]:
        with pytest.raises(ValueError, match=name):
            m16ib.excite(**kwargs)


def test_the_excitation_identifies_a_payload_from_pinocchio_s_torques(tmp_path):
    pin = pytest.importorskip("pinocchio", reason="Pinocchio (pip install pin) is not installed")
    payload = tmp_path / "truth.payload.json"
    i = np.asarray(TRUE.inertia)
    payload.write_text(json.dumps({"mass_kg": TRUE.mass, "com_m": list(TRUE.com),
                                   "inertia_kgm2": [i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]]}))
    urdf = tmp_path / "loaded.urdf"
    run_cli("urdf", "--payload", payload, "-o", urdf)
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    bare = m16ib.Robot.m16ib(payload=0.0)
    traj = m16ib.excite(bare, limits={"acceleration_deg_s2": [200, 200, 250, 450, 450, 600]}).trajectory
    tau = np.array([pin.rnea(model, data, q, qd, qdd) for q, qd, qdd in zip(traj.q, traj.qd, traj.qdd, strict=True)])
    e = m16ib.identify_payload(bare, traj.q, tau, qd=traj.qd, qdd=traj.qdd)
    assert e.mass == pytest.approx(7.0, rel=1e-8)
    np.testing.assert_allclose(e.com, TRUE.com, rtol=0, atol=1e-9)
    np.testing.assert_allclose(e.inertia, TRUE.inertia, rtol=0, atol=1e-9)


def test_the_cli_and_python_identify_the_same_payload_and_read_its_file(tmp_path):
    loaded, bare = m16ib.Robot.m16ib(payload=TRUE), m16ib.Robot.m16ib(payload=0.0)
    traj = m16ib.excite(loaded).trajectory
    log = tmp_path / "log.csv"
    traj.write_csv(log)
    run_cli("identify", "--log", log, "--out", tmp_path)
    from_file = m16ib.read_payload(tmp_path / "log.payload.json")
    e = m16ib.identify_payload(bare, traj.q, traj.tau, qd=traj.qd, qdd=traj.qdd)
    assert (from_file.mass, list(from_file.com)) == (e.mass, list(e.com))
    np.testing.assert_array_equal(from_file.inertia, e.inertia)
    assert from_file.mass == pytest.approx(7.0, rel=1e-9)
    # The rates from the sample times t, or from dt: the same estimate.
    by_t = m16ib.identify_payload(bare, traj.q, traj.tau, t=traj.t)
    by_dt = m16ib.identify_payload(bare, traj.q, traj.tau, dt=traj.dt)
    assert by_t.mass == by_dt.mass and by_t.mass == pytest.approx(7.0, rel=1e-2)
    uneven = traj.t.copy()
    uneven[10] += 1e-3
    with pytest.raises(ValueError, match="^t: .*off the uniform grid"):
        m16ib.identify_payload(bare, traj.q, traj.tau, t=uneven)
    with pytest.raises(ValueError, match="^dt: give t or dt"):
        m16ib.identify_payload(bare, traj.q, traj.tau, t=traj.t, dt=traj.dt)
    # Bad payload files: the line, and an estimate no real body has; a missing file.
    bad = tmp_path / "bad.json"
    bad.write_text('{"mass_kg": 7,\n "com_m": [0, 0],\n "inertia_kgm2": [0, 0, 0, 0, 0, 0]}')
    with pytest.raises(ValueError, match=r"bad\.json:2: `com_m`"):
        m16ib.read_payload(bad)
    bad.write_text('{"mass_kg": 7, "com_m": [0, 0, 0], "inertia_kgm2": [0, 0, 0, 0, 0, 0], "physical": false}')
    with pytest.raises(ValueError, match="not a physical body"):
        m16ib.read_payload(bad)
    with pytest.raises(FileNotFoundError):
        m16ib.read_payload(tmp_path / "missing.json")
