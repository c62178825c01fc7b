"""m16ib.simulate (the plan's torques applied under a PD loop), m16ib.dynamics
(the torques of a trajectory or a .trj/.csv file) and the Trajectory
constructor: the lift is tracked and its torques reproduced, wrong torques
miss, bad arguments raise ValueError naming them."""

import math
import os
import pathlib

import numpy as np
import pytest

import m16ib
from conftest import releases_the_gil
from test_errors import assert_names


@pytest.fixture(scope="module")
def sim():
    return m16ib.simulate(m16ib.lift())


def max_err(run):
    return np.abs(run.err).max()


# --- simulate -----------------------------------------------------------------


def test_simulate_tracks_the_lift(traj, sim):
    assert isinstance(sim, m16ib.Trajectory)
    assert sim.err.shape == (251, 6) and sim.err.dtype == np.float64
    assert not sim.err.flags.writeable
    assert max_err(sim) < 1e-5
    assert len(sim) == 251 and sim.dt == traj.dt
    np.testing.assert_array_equal(sim.t, traj.t)
    for name in ("q", "qd", "qdd", "tau"):
        assert getattr(sim, name).shape == (251, 6)
    # It starts on the plan, and err is the plan's q less the simulated q.
    np.testing.assert_array_equal(sim.q[0], traj.q[0])
    np.testing.assert_array_equal(sim.qd[0], traj.qd[0])
    np.testing.assert_allclose(sim.q + sim.err, traj.q, rtol=0, atol=1e-15)
    np.testing.assert_allclose(sim.qd, traj.qd, rtol=0, atol=1e-5)
    np.testing.assert_allclose(sim.tau, traj.tau, rtol=0, atol=1e-2)
    assert sim.ik_iterations is None
    assert traj.err is None


def test_simulated_accelerations_are_the_forward_dynamics_of_the_applied_torques(sim):
    robot = sim.robot
    assert robot.payload == 2.0
    # The simulation integrates the LTDL form bit for bit; ABA gives the same to rounding.
    np.testing.assert_array_equal(robot.forward_dynamics_cholesky(sim.q, sim.qd, sim.tau), sim.qdd)
    aba = robot.forward_dynamics(sim.q, sim.qd, sim.tau)
    np.testing.assert_allclose(aba, sim.qdd, rtol=0, atol=1e-10 * np.abs(sim.qdd).max())


def test_flipped_gravity_torques_miss(traj, robot):
    """tau − 2·g(q): the gravity torques with the wrong sign. The PD loop cannot hide it."""
    wrong = traj.tau - 2 * robot.gravity_torques(traj.q)
    plan = m16ib.Trajectory(traj.q, traj.dt, traj.qd, traj.qdd, wrong)
    run = m16ib.simulate(plan)
    assert run.err.shape == (251, 6)
    assert max_err(run) > 1e-3
    # The plan's own torques in the same constructor are tracked.
    assert max_err(m16ib.simulate(m16ib.Trajectory(traj.q, traj.dt, traj.qd, traj.qdd, traj.tau))) < 1e-5


def test_simulate_uses_the_trajectorys_robot():
    heavy = m16ib.lift(mass=5.0)
    run = m16ib.simulate(heavy)
    assert run.robot.payload == 5.0
    assert max_err(run) < 1e-5
    # The same torques on an arm carrying 2 kg: the block's missing weight shows.
    light = m16ib.Trajectory(heavy.q, heavy.dt, heavy.qd, heavy.qdd, heavy.tau, robot=m16ib.Robot.m16ib(2.0))
    assert light.robot.payload == 2.0
    assert max_err(m16ib.simulate(light)) > 1e-4


def test_default_gains_are_critically_damped_at_10_hz(traj, sim):
    m = np.diag(traj.robot.mass_matrix(traj.q[0]))
    w = 2 * np.pi * 10.0
    explicit = m16ib.simulate(traj, kp=m * w * w, kd=2 * m * w)
    np.testing.assert_array_equal(explicit.q, sim.q)
    np.testing.assert_array_equal(explicit.err, sim.err)
    # Only kp given: kd keeps its default.
    np.testing.assert_array_equal(m16ib.simulate(traj, kp=m * w * w).err, sim.err)


def test_gains_and_substeps_are_used(traj, sim):
    soft = m16ib.simulate(traj, kp=np.full(6, 100.0), kd=np.full(6, 10.0))
    assert not np.array_equal(soft.err, sim.err)
    open_loop = m16ib.simulate(traj, open_loop=True)
    assert max_err(open_loop) > max_err(sim)
    np.testing.assert_array_equal(m16ib.simulate(traj, kp=np.zeros(6), kd=[0] * 6).err, open_loop.err)
    coarse = m16ib.simulate(traj, substeps=5)
    assert not np.array_equal(coarse.q, sim.q)
    assert max_err(coarse) < 1e-5
    # One RK4 step per 40 ms sample is too coarse for a 10 Hz loop: the run diverges, an error.
    with pytest.raises(ValueError, match="diverged") as e:
        m16ib.simulate(traj, substeps=1)
    assert_names(e, "substeps")


def test_simulate_releases_the_gil(traj):
    make = lambda substeps: lambda: m16ib.simulate(traj, substeps=substeps)  # noqa: E731
    assert releases_the_gil(make, 200).err.shape == (251, 6)


@pytest.mark.parametrize(
    "name, value",
    [
        ("kp", [1.0] * 5),
        ("kp", [1.0, 1.0, -1.0, 1.0, 1.0, 1.0]),
        ("kp", [math.nan] * 6),
        ("kp", ["a"] * 6),
        ("kd", [0.0, 0.0, 0.0, 0.0, 0.0, math.inf]),
        ("kd", np.ones((2, 6))),
        ("kd", -1.0),
        ("substeps", 0),
        ("substeps", -3),
        ("substeps", 2.5),
        ("substeps", "ten"),
        ("substeps", True),
        ("substeps", 10**9),  # too many RK4 steps
    ],
)
def test_simulate_bad_arguments(traj, name, value):
    with pytest.raises(ValueError) as e:
        m16ib.simulate(traj, **{name: value})
    assert_names(e, name)


@pytest.mark.parametrize("name", ["kp", "kd"])
def test_open_loop_refuses_gains(traj, name):
    with pytest.raises(ValueError) as e:
        m16ib.simulate(traj, open_loop=True, **{name: np.ones(6)})
    assert_names(e, name)


def test_simulate_needs_rates_and_torques(traj, tmp_path):
    path = tmp_path / "lift.trj"
    traj.write_trj(path)
    angles = m16ib.read_trj(path)
    for plan in (
        angles,
        m16ib.Trajectory(traj.q, traj.dt),
        m16ib.Trajectory(traj.q, traj.dt, qd=traj.qd),  # no tau
        m16ib.Trajectory(traj.q, traj.dt, tau=traj.tau),  # no qd
        m16ib.Trajectory(traj.q[:1], traj.dt, traj.qd[:1], traj.qdd[:1], traj.tau[:1]),  # one sample
    ):
        with pytest.raises(ValueError) as e:
            m16ib.simulate(plan)
        assert_names(e, "trajectory")
    with pytest.raises(TypeError):
        m16ib.simulate(str(path))


# --- dynamics -----------------------------------------------------------------


def test_dynamics_of_a_trj_file_reproduces_the_lift(traj, tmp_path):
    path = tmp_path / "lift.trj"
    traj.write_trj(path)
    for arg in (path, str(path)):
        d = m16ib.dynamics(arg)
        assert isinstance(d, m16ib.Trajectory) and len(d) == 251
        assert d.tau.shape == (251, 6) and d.err is None
        np.testing.assert_array_equal(d.t, traj.t)
        np.testing.assert_array_equal(d.q, m16ib.read_trj(path).q)
        assert np.abs(d.tau - traj.tau).max() < 1e-3
        assert d.robot.payload == 2.0
        # Its torques are the rnea of its own rates, bit for bit.
        np.testing.assert_array_equal(d.robot.rnea(d.q, d.qd, d.qdd), d.tau)
    assert np.abs(m16ib.dynamics(path, rates="central").tau - traj.tau).max() < 1e-3


def test_dynamics_of_the_trajectory_itself(traj):
    d = m16ib.dynamics(traj)
    assert np.abs(d.tau - traj.tau).max() < 1e-3
    np.testing.assert_array_equal(d.q, traj.q)
    # 'file': the trajectory's own rates, so its own torques.
    np.testing.assert_array_equal(m16ib.dynamics(traj, rates="file").tau, traj.tau)
    # The result drives a simulation.
    assert max_err(m16ib.simulate(d)) < 1e-4


def test_dynamics_of_a_csv_file_with_its_rates(traj, tmp_path):
    path = tmp_path / "lift.csv"
    traj.write_csv(path)
    d = m16ib.dynamics(pathlib.Path(path), rates="file")
    np.testing.assert_array_equal(d.qd, traj.qd)
    np.testing.assert_array_equal(d.tau, traj.tau)
    assert np.abs(m16ib.dynamics(os.fspath(path)).tau - traj.tau).max() < 1e-3


def test_dynamics_rates(traj, tmp_path):
    path = tmp_path / "lift.trj"
    traj.write_trj(path)
    central = m16ib.dynamics(path, rates="central")
    backward = m16ib.dynamics(path, rates="backward")
    filtered = m16ib.dynamics(path, rates="backward_filtered")
    np.testing.assert_array_equal(backward.qd[0], np.zeros(6))  # the report's θ̇_0 = 0
    # First-order backward differences lag: further from the exact torques than central ones.
    assert np.abs(backward.tau - traj.tau).max() > np.abs(central.tau - traj.tau).max()
    assert not np.array_equal(filtered.tau, backward.tau)
    with pytest.raises(ValueError) as e:
        m16ib.dynamics(path, rates="file")  # a .trj has no rates
    assert_names(e, "rates")


def test_dynamics_robot(tmp_path):
    heavy = m16ib.lift(mass=5.0)
    light = m16ib.lift(mass=2.0)
    # A Trajectory brings its robot; a file gets the built-in M-16iB carrying 2 kg.
    assert m16ib.dynamics(heavy).robot.payload == 5.0
    assert np.abs(m16ib.dynamics(heavy).tau - heavy.tau).max() < 1e-3
    path = tmp_path / "heavy.trj"
    heavy.write_trj(path)
    from_file = m16ib.dynamics(path)
    assert from_file.robot.payload == 2.0
    assert np.abs(from_file.tau - light.tau).max() < 1e-3
    given = m16ib.dynamics(path, robot=m16ib.Robot.m16ib(payload=5.0))
    assert given.robot.payload == 5.0
    assert np.abs(given.tau - heavy.tau).max() < 1e-3
    # An explicit robot wins over the trajectory's.
    np.testing.assert_array_equal(m16ib.dynamics(heavy, robot=m16ib.Robot(2.0), rates="file").tau, light.tau)


@pytest.mark.parametrize("rates", ["spline", "exact", "finite-difference", 3, b"central", ""])
def test_dynamics_bad_rates(traj, rates):
    with pytest.raises(ValueError) as e:
        m16ib.dynamics(traj, rates=rates)
    assert_names(e, "rates")


def test_dynamics_bad_inputs(traj, tmp_path):
    with pytest.raises(ValueError) as e:
        m16ib.dynamics(3)
    assert_names(e, "traj_or_path")
    with pytest.raises(FileNotFoundError):
        m16ib.dynamics(tmp_path / "missing.trj")
    bad = tmp_path / "bad.trj"
    bad.write_text("         2    0.04000 \n0 0 0 0 0 0 1\n")
    with pytest.raises(ValueError, match="bad.trj:"):
        m16ib.dynamics(bad)
    with pytest.raises(ValueError) as e:
        m16ib.dynamics(m16ib.Trajectory(traj.q[:3], traj.dt))  # central differences need 4 samples
    assert_names(e, "rates")
    # Rates so large that they overflow: an error naming dT, not an inf.
    with pytest.raises(ValueError, match=r"beyond .* dT = 1e-300 s is too small"):
        m16ib.dynamics(m16ib.Trajectory(traj.q, 1e-300))


# --- Trajectory(...) ----------------------------------------------------------


def test_trajectory_from_arrays(traj):
    t = m16ib.Trajectory(traj.q, traj.dt, traj.qd, traj.qdd, traj.tau)
    assert len(t) == 251 and t.dt == traj.dt
    np.testing.assert_array_equal(t.t, traj.t)
    # The same arrays: the same CSV bytes as lift's.
    assert t.to_csv_string() == traj.to_csv_string()
    assert t.robot.payload == 2.0 and t.err is None and t.ik_iterations is None
    assert t.within_limits()
    angles = m16ib.Trajectory(traj.q.tolist(), 0.04)
    assert angles.qd is None and angles.tau is None
    assert angles.to_trj_string() == traj.to_trj_string()
    with pytest.raises(ValueError, match="angles only"):
        angles.to_csv_string()
    with pytest.raises(ValueError, match="no qd and qdd"):
        m16ib.Trajectory(traj.q, traj.dt, tau=traj.tau).summary()
    robot = m16ib.Robot.m16ib(payload=7.0)
    assert m16ib.Trajectory(traj.q, traj.dt, robot=robot).robot.payload == 7.0


@pytest.mark.parametrize(
    "name, value",
    [
        ("q", np.zeros(6)),
        ("q", np.zeros((0, 6))),
        ("q", np.zeros((4, 5))),
        ("q", [[0, 0, math.nan, 0, 0, 0]] * 4),
        ("dt", 0.0),
        ("dt", -0.04),
        ("dt", math.nan),
        ("dt", math.inf),
        ("dt", "fast"),
        ("qd", np.zeros((3, 6))),
        ("qdd", np.zeros(6)),
        ("tau", [[0, 0, 0, 0, 0, math.inf]] * 4),
        ("tau", [["x"] * 6] * 4),
    ],
)
def test_trajectory_bad_arguments(name, value):
    args = {"q": np.zeros((4, 6)), "dt": 0.04, name: value}
    with pytest.raises(ValueError) as e:
        m16ib.Trajectory(**args)
    assert_names(e, name)
