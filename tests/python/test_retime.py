"""m16ib.retime (TOPP-RA) against toppra, the reference implementation
(Pham & Pham's own Python package, installed by scripts/test-python.sh): the
same natural cubic spline path, the same speed, acceleration and torque
limits (toppra's torques from m16ib's rnea, itself checked against Pinocchio),
the same grid; and lift(time="min")."""

import numpy as np
import pytest

import m16ib

LIMITS = {
    "acceleration_deg_s2": [200, 200, 200, 400, 400, 600],
    "torque_nm": [100, 300, 80, 20, 20, 10],
}


def chord_knots(q):
    d = np.linalg.norm(np.diff(q, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(d)])
    return s / s[-1]


def toppra_duration(robot, q, limits, grid):
    ta = pytest.importorskip("toppra", reason="toppra (pip install toppra) is not installed")
    from toppra import algorithm as algo
    from toppra import constraint

    path = ta.SplineInterpolator(chord_knots(q), q, bc_type="natural")
    v = np.asarray(robot.qd_max)  # rad/s
    a = np.radians(np.asarray(limits["acceleration_deg_s2"], dtype=float))
    t = np.asarray(limits["torque_nm"], dtype=float)
    colloc = constraint.DiscretizationType.Collocation
    cons = [
        constraint.JointVelocityConstraint(np.column_stack([-v, v])),
        constraint.JointAccelerationConstraint(np.column_stack([-a, a]), discretization_scheme=colloc),
        constraint.JointTorqueConstraint(
            lambda q, qd, qdd: robot.rnea(q, qd, qdd), np.column_stack([-t, t]), np.zeros(6), discretization_scheme=colloc
        ),
    ]
    instance = algo.TOPPRA(cons, path, gridpoints=np.linspace(0, 1, grid + 1), solver_wrapper="seidel")
    traj = instance.compute_trajectory(0, 0)
    assert traj is not None, "toppra found no parameterisation"
    return traj.duration


def test_retime_agrees_with_toppra_on_the_lift_s_path(robot):
    plan = m16ib.lift()
    fast = m16ib.retime(plan, limits=LIMITS, grid=400, dt=0.002)
    reference = toppra_duration(robot, np.asarray(plan.q), {**LIMITS}, 400)
    # The same grid, spline and constraints: the same optimum (to ~1e-7), then m16ib's output is
    # slowed by the least factor that keeps every sample within the limits between grid
    # points (here ~1e-4); the test allows 1e-3.
    assert abs(fast.duration - reference) / reference < 1e-3, (fast.duration, reference)
    assert fast.duration >= reference * (1 - 1e-6)


def test_retimed_output_meets_the_limits_at_every_sample(robot):
    plan = m16ib.lift()
    fast = m16ib.retime(plan, limits=LIMITS, grid=1000, dt=0.002)
    assert fast.duration < 2.0 and fast.dt <= 0.002
    tau = robot.rnea(fast.q, fast.qd, fast.qdd)  # recomputed from the output itself
    assert np.all(np.abs(tau) <= np.asarray(LIMITS["torque_nm"]) * (1 + 5e-3))
    assert np.all(np.abs(fast.qdd) <= np.radians(LIMITS["acceleration_deg_s2"]) * (1 + 5e-3))
    np.testing.assert_array_equal(fast.qd[0], np.zeros(6))
    np.testing.assert_array_equal(fast.qd[-1], np.zeros(6))


def test_the_shortest_cycloid_is_slower_than_topp_ra():
    cycloid = m16ib.lift(time="min", limits=LIMITS)
    fast = m16ib.retime(m16ib.lift(), limits=LIMITS, grid=1000)
    assert fast.duration <= cycloid.duration < 2 * fast.duration
    assert cycloid.summary_dict()["within_limits"]


def test_bad_retime_arguments_raise_value_error():
    plan = m16ib.lift()
    with pytest.raises(ValueError, match="limits"):
        m16ib.retime(plan, limits={"torque": [1] * 6})
    with pytest.raises(ValueError, match="static torque"):
        m16ib.retime(plan, limits={"torque_nm": [1000, 1, 1000, 1000, 1000, 1000]})
    with pytest.raises(ValueError, match="grid"):
        m16ib.retime(plan, grid=0)
    with pytest.raises(ValueError, match="limits"):
        m16ib.lift(limits=LIMITS)  # limits are for time="min"
