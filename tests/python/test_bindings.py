"""Cross-checks of the Python bindings: kinematics against finite
differences, IK round trips, batch against per-state calls, the report's
static torques, and lift() against the core's own CSV and .trj writers."""

import errno
import os
import pathlib

import numpy as np
import pytest

import m16ib
from conftest import random_states, releases_the_gil, run_cli

# The report's start pose is reached from REPORT_Q0 (docs/annex-defects.md §7).
Q_START = np.array([1.951303, -0.883050, -2.258168, -2.761086, 1.571145, -3.141453])


def skew_log(r):
    """Rotation vector of a rotation matrix close to the identity."""
    return 0.5 * np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])


# --- kinematics ---------------------------------------------------------------


def test_fk_is_a_rigid_transform(robot, rng):
    for q in random_states(rng, robot, 20):
        t = robot.fk(q)
        assert t.shape == (4, 4) and t.dtype == np.float64
        np.testing.assert_array_equal(t[3], [0, 0, 0, 1])
        np.testing.assert_allclose(t[:3, :3].T @ t[:3, :3], np.eye(3), atol=1e-14)
        assert np.linalg.det(t[:3, :3]) == pytest.approx(1.0, abs=1e-14)


def test_fk_at_the_report_start_pose(robot):
    t = robot.fk(Q_START)
    np.testing.assert_allclose(t[:3, 3], [-0.2, 0.6, 0.38], atol=2e-6)
    np.testing.assert_allclose(t[:3, :3], m16ib.REPORT_ORIENTATION, atol=2e-6)


def test_jacobian_matches_finite_differences_of_fk(robot, rng):
    h = 1e-6
    for q in random_states(rng, robot, 10):
        j = robot.jacobian(q)
        assert j.shape == (6, 6)
        for i in range(6):
            dq = np.zeros(6)
            dq[i] = h
            tp, tm = robot.fk(q + dq), robot.fk(q - dq)
            v = (tp[:3, 3] - tm[:3, 3]) / (2 * h)
            w = skew_log(tp[:3, :3] @ tm[:3, :3].T) / (2 * h)
            np.testing.assert_allclose(j[:3, i], w, atol=1e-8)  # rows ω
            np.testing.assert_allclose(j[3:, i], v, atol=1e-8)  # rows v


def test_fk_and_jacobian_batches_equal_per_state_calls(robot, rng):
    q = random_states(rng, robot, 50)
    t, j = robot.fk(q), robot.jacobian(q)
    assert t.shape == (50, 4, 4) and j.shape == (50, 6, 6)
    for k in range(50):
        np.testing.assert_array_equal(t[k], robot.fk(q[k]))
        np.testing.assert_array_equal(j[k], robot.jacobian(q[k]))


# --- inverse kinematics -------------------------------------------------------


def test_ik_round_trip(robot, rng):
    for _ in range(20):
        q = Q_START + rng.uniform(-0.3, 0.3, 6)
        pose = robot.fk(q)
        sol = robot.ik(pose, q + rng.uniform(-0.05, 0.05, 6))
        assert sol.shape == (6,)
        np.testing.assert_allclose(sol, q, atol=1e-9)
        np.testing.assert_allclose(robot.fk(sol), pose, atol=1e-12)


def test_ik_finds_the_report_start_branch(robot):
    pose = np.eye(4)
    pose[:3, :3] = m16ib.REPORT_ORIENTATION
    pose[:3, 3] = [-0.2, 0.6, 0.38]
    np.testing.assert_allclose(robot.ik(pose, m16ib.REPORT_Q0), Q_START, atol=1e-6)


def test_ik_options_are_used(robot):
    pose = robot.fk(Q_START)
    q0 = Q_START + 0.1
    # Position only, along and normal to the tool axis: the position is reached, not the orientation.
    sol = robot.ik(pose, q0, orientation_task="none", position_task=3, null_space_gain=0.0)
    np.testing.assert_allclose(robot.fk(sol)[:3, 3], pose[:3, 3], atol=1e-11)
    assert np.abs(robot.fk(sol)[:3, :3] - pose[:3, :3]).max() > 1e-3
    with pytest.raises(m16ib.IkError):
        robot.ik(pose, q0, max_iterations=1)


def test_unreachable_pose_raises_ik_error(robot):
    pose = robot.fk(Q_START)
    pose[0, 3] = 5.0  # 5 m away: out of reach
    with pytest.raises(m16ib.IkError, match="did not converge") as info:
        robot.ik(pose, Q_START)
    assert isinstance(info.value, ValueError)
    assert issubclass(m16ib.IkError, ValueError)


# --- inverse dynamics ---------------------------------------------------------


def test_static_torque_at_the_report_start_pose(robot):
    z = np.zeros(6)
    tau = robot.rnea(Q_START, z, z)
    np.testing.assert_allclose(tau, [0, -244.76, 29.87, 0.0003, 2.207, 0], atol=5e-3)
    # Joint 5: block 2·9.81·0.10 plus link 6 0.5·9.81·0.05 (docs/annex-defects.md, "Physical checks").
    assert abs(tau[4]) == pytest.approx(2 * 9.81 * 0.10 + 0.5 * 9.81 * 0.05, abs=2e-3)


def test_base_carries_the_total_weight_at_rest(robot, rng):
    z = np.zeros(6)
    for q in random_states(rng, robot, 5):
        d = robot.inverse_dynamics(q, z, z)
        np.testing.assert_allclose(d.f[0], [0, 0, 111 * 9.81], atol=1e-9)  # F_1 in F_1 = base
        # rnea runs the core's fast recursion, inverse_dynamics the reference one.
        np.testing.assert_allclose(d.tau, robot.rnea(q, z, z), rtol=1e-12, atol=1e-12)
        # The flange (member 7) accelerates at 9.81 m/s² straight up with gravity folded in.
        np.testing.assert_allclose(np.linalg.norm(d.c_ddot[6]), 9.81, rtol=1e-12)


def assert_same_bits(a, b):
    assert a.shape == b.shape and a.dtype == b.dtype == np.float64
    same = a.view(np.uint64) == b.view(np.uint64)
    assert same.all(), f"{(~same).sum()} values differ, first at {np.argwhere(~same)[0]}"


def test_rnea_batch_equals_per_state_calls(robot, rng):
    """The batch (the core's SIMD, multi-threaded rnea_batch) gives the one-state rnea bit for bit."""
    for n in (1, 7, 8, 1029, 20_001):  # SIMD remainders, one thread, all cores
        q = random_states(rng, robot, n)
        qd, qdd = rng.normal(scale=3.0, size=(2, n, 6))
        tau = robot.rnea(q, qd, qdd)
        assert tau.shape == (n, 6)
        loop = np.array([robot.rnea(q[k], qd[k], qdd[k]) for k in range(n)])
        assert_same_bits(tau, loop)


def test_rnea_batch_bits_at_every_scale(robot, rng):
    """Tiny, zero, negative-zero, huge and far-out-of-range values: still bit for bit."""
    n = 10_000
    scale = 10.0 ** rng.integers(-300, 60, size=(3, n, 6))
    q, qd, qdd = rng.normal(size=(3, n, 6)) * scale
    q[::7] = 0.0
    qd[1::5] = -0.0
    qdd[2::3] = 0.0
    q[3::11, 2] = 1e6
    tau = robot.rnea(q, qd, qdd)
    loop = np.array([robot.rnea(q[k], qd[k], qdd[k]) for k in range(n)])
    assert_same_bits(tau, loop)


def test_rnea_empty_batch(robot):
    z = np.zeros((0, 6))
    assert robot.rnea(z, z, z).shape == (0, 6)


def test_inverse_dynamics_batch(robot, rng):
    q = random_states(rng, robot, 9)
    qd, qdd = rng.normal(size=(2, 9, 6))
    d = robot.inverse_dynamics(q, qd, qdd)
    assert d.tau.shape == (9, 6) and d.sigma.shape == (9, 7, 3)
    np.testing.assert_allclose(d.tau, robot.rnea(q, qd, qdd), rtol=1e-12, atol=1e-10)
    one = robot.inverse_dynamics(q[4], qd[4], qdd[4])
    for name in ("tau", "omega", "omega_dot", "c", "c_dot", "c_ddot", "f", "sigma"):
        np.testing.assert_array_equal(getattr(d, name)[4], getattr(one, name))


def test_payload_changes_the_torques(rng):
    light, heavy = m16ib.Robot.m16ib(payload=0.0), m16ib.Robot.m16ib(payload=10.0)
    z = np.zeros(6)
    assert heavy.total_mass - light.total_mass == 10.0
    assert abs(heavy.rnea(Q_START, z, z)[1]) > abs(light.rnea(Q_START, z, z)[1])
    offset = m16ib.Robot.m16ib(payload=2.0, payload_com=[0, 0, 0.1])
    assert offset.rnea(Q_START, z, z)[4] != pytest.approx(m16ib.Robot.m16ib(2.0).rnea(Q_START, z, z)[4])


def test_inputs_of_any_real_dtype_and_layout(robot, rng):
    q = random_states(rng, robot, 8)
    qd, qdd = rng.normal(size=(2, 8, 6))
    ref = robot.rnea(q, qd, qdd)
    np.testing.assert_array_equal(robot.rnea(np.asfortranarray(q), qd, qdd), ref)
    wide = np.zeros((8, 12))
    wide[:, ::2] = q
    np.testing.assert_array_equal(robot.rnea(wide[:, ::2], qd, qdd), ref)  # strided view
    np.testing.assert_array_equal(robot.rnea(q.tolist(), qd, qdd), ref)  # nested lists
    np.testing.assert_array_equal(robot.rnea(q[0].tolist(), qd[0], qdd[0]), ref[0])
    ints = np.arange(6)
    np.testing.assert_array_equal(robot.fk(ints), robot.fk(ints.astype(float)))
    unaligned = np.frombuffer(b"\0" + q.tobytes(), dtype=np.float64, offset=1).reshape(8, 6)
    assert not unaligned.flags.aligned
    np.testing.assert_array_equal(robot.rnea(unaligned, qd, qdd), ref)
    np.testing.assert_array_equal(robot.rnea(unaligned[0], qd[0], qdd[0]), ref[0])
    big_endian = q.astype(">f8")
    np.testing.assert_array_equal(robot.rnea(big_endian, qd, qdd), ref)
    # One state, each layout the (6,) fast path reads in place or hands on.
    np.testing.assert_array_equal(robot.rnea(wide[0, ::2], qd[0], qdd[0]), ref[0])  # stride 16
    reversed_view = np.ascontiguousarray(q[0][::-1])[::-1]  # stride -8, the values of q[0]
    assert reversed_view.strides == (-8,)
    np.testing.assert_array_equal(robot.rnea(reversed_view, qd[0], qdd[0]), ref[0])
    np.testing.assert_array_equal(robot.rnea(big_endian[0], qd[0], qdd[0]), ref[0])
    np.testing.assert_array_equal(robot.rnea(q[0], qd[0].astype(np.float32).astype(">f8"), qdd[0]),
                                  robot.rnea(q[0], qd[0].astype(np.float32).astype(np.float64), qdd[0]))
    f32 = q[0].astype(np.float32)
    np.testing.assert_array_equal(robot.fk(f32), robot.fk(f32.astype(np.float64)))


def test_masked_arrays_are_refused_and_other_subclasses_read(robot, rng, tmp_path):
    """numpy.ma would hand over the values under its mask as numbers: refused,
    naming the argument. Other ndarray subclasses (a memmap) are read as arrays."""
    q = random_states(rng, robot, 3)
    masked = np.ma.masked_array(q[0], mask=[0, 0, 1, 0, 0, 0])
    for call in (lambda: robot.rnea(masked, q[0], q[0]), lambda: robot.fk(masked),
                 lambda: robot.rnea(q, q, np.ma.masked_array(q)), lambda: robot.ik_all(np.ma.masked_array(np.eye(4)))):
        with pytest.raises(ValueError, match="masked array") as e:
            call()
        assert str(e.value).split(":")[0] in ("q", "qdd", "pose")
    mm = np.memmap(tmp_path / "q.bin", dtype=np.float64, mode="w+", shape=(3, 6))
    mm[:] = q
    np.testing.assert_array_equal(robot.rnea(mm[0], q[0], q[0]), robot.rnea(q[0], q[0], q[0]))
    np.testing.assert_array_equal(robot.rnea(mm, q, q), robot.rnea(q, q, q))


# --- lift ---------------------------------------------------------------------


def test_lift_arrays(traj, robot):
    assert len(traj) == 251 and traj.dt == 0.04
    assert traj.t.shape == (251,)
    for name in ("q", "qd", "qdd", "tau"):
        a = getattr(traj, name)
        assert a.shape == (251, 6) and a.dtype == np.float64
        assert np.isfinite(a).all()
        assert not a.flags.writeable
    np.testing.assert_array_equal(traj.t, np.arange(251) * 0.04)
    np.testing.assert_allclose(traj.q[0], Q_START, atol=1e-6)
    # The block rises 0.2 m straight up at constant orientation.
    poses = robot.fk(traj.q)
    np.testing.assert_allclose(poses[:, :2, 3], np.tile([-0.2, 0.6], (251, 1)), atol=1e-12)
    np.testing.assert_allclose(poses[-1, 2, 3] - poses[0, 2, 3], 0.2, atol=1e-12)
    # Its torques are the rnea of its states, bit for bit.
    np.testing.assert_array_equal(robot.rnea(traj.q, traj.qd, traj.qdd), traj.tau)


def test_lift_rates_are_the_derivatives_of_the_angles(traj):
    # Trapezoid integrals of the exact rates give the angle steps.
    step = np.diff(traj.q, axis=0)
    np.testing.assert_allclose(step, 0.5 * (traj.qd[1:] + traj.qd[:-1]) * traj.dt, atol=1e-6)
    np.testing.assert_allclose(np.diff(traj.qd, axis=0), 0.5 * (traj.qdd[1:] + traj.qdd[:-1]) * traj.dt, atol=1e-6)


def test_lift_arguments(traj):
    heavier = m16ib.lift(mass=5.0)
    np.testing.assert_array_equal(heavier.q, traj.q)
    assert abs(heavier.tau[0, 1]) > abs(traj.tau[0, 1])
    short = m16ib.lift(2.0, 0.1, 2.0, 0.1, rates="finite-difference", step=0.9)
    assert len(short) == 21
    np.testing.assert_array_equal(short.qd[0], np.zeros(6))
    sideways = m16ib.lift(direction=(1.0, 0.0, 0.0), height=0.05, time=1.0, dt=0.01)
    assert len(sideways) == 101
    # The direction is normalised, as the CLI's --direction.
    np.testing.assert_array_equal(m16ib.lift(direction=(0, 0, 5)).q, traj.q)


def parse_csv(text):
    lines = text.splitlines()
    header = lines[0].split(",")
    rows = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    return header, rows


def check_csv_equals_arrays(text, traj):
    header, rows = parse_csv(text)
    assert header[:2] == ["t", "q1"] and header[-1] == "tau6" and len(header) == 25
    assert rows.shape == (251, 25)
    # Shortest round-trip decimals: parsing gives back every float exactly.
    np.testing.assert_array_equal(rows[:, 0], traj.t)
    for k, name in enumerate(("q", "qd", "qdd", "tau")):
        np.testing.assert_array_equal(rows[:, 1 + 6 * k : 7 + 6 * k], getattr(traj, name))


def test_write_csv_holds_the_arrays_to_the_last_digit(traj, tmp_path):
    path = tmp_path / "lift.csv"
    traj.write_csv(path)
    text = path.read_text()
    assert text == traj.to_csv_string()
    check_csv_equals_arrays(text, traj)


def test_lift_equals_the_cli_lift_csv(traj, tmp_path):
    """Runs the CLI (`m16ib lift --out DIR`) and compares its files with lift()'s."""
    out = tmp_path / "out"
    run_cli("lift", "--out", out)
    csv = out / "lift.csv"
    check_csv_equals_arrays(csv.read_text(), traj)
    assert csv.read_bytes() == traj.to_csv_string().encode()
    assert (out / "lift.trj").read_bytes() == traj.to_trj_string().encode()
    mcap = tmp_path / "py.mcap"
    traj.write_mcap(mcap)
    assert mcap.read_bytes()[:8] == b"\x89MCAP0\r\n"
    assert mcap.read_bytes() == (out / "lift.mcap").read_bytes()


def test_write_trj_follows_the_report_format(traj, tmp_path):
    # enregistre_trj: '%10.0f ' points, '%10.5f \n' dT, then '%5.9f' × 7 per point.
    expected = f"{len(traj):10.0f} " + f"{traj.dt:10.5f} \n"
    for q in traj.q:
        expected += " ".join(f"{x:5.9f}" for x in [*q, 1.0]) + "\n"
    path = tmp_path / "lift.trj"
    traj.write_trj(str(path))
    assert path.read_bytes() == expected.encode()
    assert traj.to_trj_string() == expected
    assert expected.startswith("       251    0.04000 \n")


def test_writers_raise_os_error(traj, tmp_path):
    with pytest.raises(FileNotFoundError):
        traj.write_trj(tmp_path / "missing" / "lift.trj")
    with pytest.raises(OSError):
        traj.write_csv(tmp_path / "missing" / "lift.csv")
    assert list(tmp_path.iterdir()) == []


def test_writing_onto_what_is_not_a_regular_file_raises_os_errors(traj, tmp_path):
    # As open() does: a folder in the output's place is IsADirectoryError, and any other
    # non-regular file (a FIFO here) an OSError, each with errno and filename, nothing written.
    folder = tmp_path / "lift.trj"
    folder.mkdir()
    for write in (traj.write_trj, traj.write_csv, traj.write_mcap):
        with pytest.raises(IsADirectoryError) as e:
            write(folder)
        assert e.value.errno == errno.EISDIR and e.value.filename == str(folder), e.value
        assert "a folder is in its place" in str(e.value)
    if hasattr(os, "mkfifo"):
        fifo = tmp_path / "fifo.csv"
        os.mkfifo(fifo)
        with pytest.raises(OSError) as e:
            traj.write_csv(fifo)
        assert not isinstance(e.value, IsADirectoryError) and e.value.errno == errno.EEXIST, e.value
        assert e.value.filename == str(fifo) and "FIFO" in str(e.value)
    # Nothing beside them: no temporary left behind.
    assert {p.name for p in tmp_path.iterdir()} <= {"fifo.csv", "lift.trj"}
    assert list(folder.iterdir()) == []


def test_summary(traj):
    s = traj.summary()
    assert s.startswith("251 points over 10 s")
    assert traj.within_limits()


def test_package_ships_type_stubs():
    root = pathlib.Path(m16ib.__file__).parent
    assert (root / "py.typed").exists()
    stub = (root / "_m16ib.pyi").read_text()
    for name in ("class Robot", "def rnea", "def lift", "class Trajectory", "class IkError"):
        assert name in stub


def test_the_gil_check_catches_a_call_that_holds_it(rng):
    """The check itself can fail: list.sort runs in C without releasing the GIL."""
    with pytest.raises(AssertionError, match="paused"):
        def make(n):
            values = rng.random(n).tolist()
            return lambda: sorted(values)

        releases_the_gil(make, 250_000)


def test_batch_rnea_releases_the_gil(robot, rng):
    """While a large batch runs in another thread, this thread keeps running
    Python: its longest pause is much shorter than the call."""
    def make(n):
        q = random_states(rng, robot, n)
        return lambda: robot.rnea(q, q, q)

    tau = releases_the_gil(make, 250_000)
    assert tau.ndim == 2 and tau.shape[1] == 6 and tau.shape[0] >= 250_000


def test_read_trj_round_trip(traj, tmp_path):
    path = tmp_path / "lift.trj"
    traj.write_trj(path)
    back = m16ib.read_trj(path)
    assert len(back) == 251 and back.dt == traj.dt
    np.testing.assert_array_equal(back.t, traj.t)
    np.testing.assert_allclose(back.q, traj.q, atol=5e-10)  # %5.9f
    assert back.qd is None and back.qdd is None and back.tau is None and back.ik_iterations is None
    assert back.to_trj_string() == path.read_text()  # 9 decimals read and written back: the same text
    for method in ("to_csv_string", "summary"):
        with pytest.raises(ValueError, match="angles only"):
            getattr(back, method)()
    with pytest.raises(ValueError, match="angles only"):
        back.write_csv(tmp_path / "x.csv")
    with pytest.raises(ValueError, match="angles only"):
        back.write_mcap(tmp_path / "x.mcap")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lift.trj"]


def test_read_trj_errors(tmp_path):
    bad = tmp_path / "bad.trj"
    bad.write_text("         2    0.04000 \n0 0 0 0 0 0 1\n")
    with pytest.raises(ValueError, match="bad.trj:"):
        m16ib.read_trj(bad)
    with pytest.raises(FileNotFoundError):
        m16ib.read_trj(tmp_path / "missing.trj")


def test_write_plots(traj, tmp_path):
    written = traj.write_plots(tmp_path / "plots")
    assert written and all(pathlib.Path(p).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in written)


def test_build_profile_names_the_cargo_profile_of_the_build():
    """m16ib.BUILD_PROFILE is what the benchmark scripts check before they measure."""
    expected = os.environ.get("M16IB_EXPECT_BUILD_PROFILE")
    if expected is None:
        pytest.skip("M16IB_EXPECT_BUILD_PROFILE is unset (scripts/test-python.sh sets it)")
    assert m16ib.BUILD_PROFILE == expected
