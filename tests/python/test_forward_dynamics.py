"""Robot.mass_matrix, nonlinear_effects, gravity_torques and forward_dynamics:
against rnea (the columns of M, h and g at zero rates and accelerations, ABA
inverting RNEA), batches against one-state calls bit for bit (above the
parallel threshold too), and every bad input a ValueError naming it."""


import numpy as np
import pytest

import m16ib
from conftest import random_states, releases_the_gil
from test_errors import BAD_ARRAYS, assert_names

Z = np.zeros(6)

# Each function's arguments, in order.
ARGS = {
    "mass_matrix": ("q",),
    "nonlinear_effects": ("q", "qd"),
    "gravity_torques": ("q",),
    "forward_dynamics": ("q", "qd", "tau"),
    "forward_dynamics_cholesky": ("q", "qd", "tau"),
}


def random_inputs(rng, robot, n):
    """q inside the joint ranges, rates and torques of realistic size (rad/s, N·m)."""
    q = random_states(rng, robot, n)
    return {"q": q, "qd": rng.normal(scale=2.0, size=(n, 6)), "tau": rng.normal(scale=200.0, size=(n, 6))}


def call(robot, name, inputs, k=None):
    args = [inputs[a] if k is None else inputs[a][k] for a in ARGS[name]]
    return getattr(robot, name)(*args)


def assert_same_bits(a, b):
    assert a.shape == b.shape and a.dtype == b.dtype == np.float64
    same = a.view(np.uint64) == b.view(np.uint64)
    assert same.all(), f"{(~same).sum()} values differ, first at {np.argwhere(~same)[0]}"


# --- against the Newton–Euler recursion ----------------------------------------


def test_mass_matrix_columns_are_rnea_differences(robot, rng):
    for q in random_states(rng, robot, 20):
        m = robot.mass_matrix(q)
        assert m.shape == (6, 6) and m.dtype == np.float64
        np.testing.assert_array_equal(m, m.T)  # symmetric to the bit
        g = robot.rnea(q, Z, Z)
        for i in range(6):
            col = robot.rnea(q, Z, np.eye(6)[i]) - g
            np.testing.assert_allclose(m[:, i], col, rtol=0, atol=1e-9 * np.abs(col).max())
        assert np.all(np.linalg.eigvalsh(m) > 0)  # positive definite


def test_mass_matrix_times_qdd_is_the_inertial_torque(robot, rng):
    inputs = random_inputs(rng, robot, 30)
    q, qd = inputs["q"], inputs["qd"]
    qdd = rng.normal(scale=3.0, size=(30, 6))
    m, h = robot.mass_matrix(q), robot.nonlinear_effects(q, qd)
    tau = np.einsum("kij,kj->ki", m, qdd) + h
    ref = robot.rnea(q, qd, qdd)
    np.testing.assert_allclose(tau, ref, rtol=0, atol=1e-9 * np.abs(ref).max())


def test_nonlinear_effects_and_gravity_are_rnea_at_rest(robot, rng):
    inputs = random_inputs(rng, robot, 40)
    q, qd = inputs["q"], inputs["qd"]
    zeros = np.zeros_like(q)
    assert_same_bits(robot.nonlinear_effects(q, qd), robot.rnea(q, qd, zeros))
    assert_same_bits(robot.gravity_torques(q), robot.rnea(q, zeros, zeros))
    assert_same_bits(robot.nonlinear_effects(q[3], qd[3]), robot.rnea(q[3], qd[3], Z))
    assert_same_bits(robot.gravity_torques(q[3]), robot.rnea(q[3], Z, Z))
    # With no rates h is g; the payload's weight counts.
    assert_same_bits(robot.nonlinear_effects(q, zeros), robot.gravity_torques(q))
    light = m16ib.Robot.m16ib(payload=0.0)
    assert np.abs(light.gravity_torques(q)[:, 1]).sum() < np.abs(robot.gravity_torques(q)[:, 1]).sum()


def test_forward_dynamics_inverts_rnea(robot, rng):
    inputs = random_inputs(rng, robot, 200)
    q, qd = inputs["q"], inputs["qd"]
    qdd = rng.normal(scale=5.0, size=(200, 6))
    tau = robot.rnea(q, qd, qdd)
    back = robot.forward_dynamics(q, qd, tau)
    assert back.shape == (200, 6)
    scale = np.abs(qdd).max(axis=1, keepdims=True)
    assert np.all(np.abs(back - qdd) <= 1e-9 * scale)
    for k in range(0, 200, 37):
        one = robot.forward_dynamics(q[k], qd[k], tau[k])
        assert one.shape == (6,)
        assert np.all(np.abs(one - qdd[k]) <= 1e-9 * scale[k])


def test_forward_dynamics_is_m_inverse_of_tau_minus_h(robot, rng):
    inputs = random_inputs(rng, robot, 20)
    q, qd, tau = inputs["q"], inputs["qd"], inputs["tau"]
    ref = np.linalg.solve(robot.mass_matrix(q), (tau - robot.nonlinear_effects(q, qd))[..., None])[..., 0]
    fd = robot.forward_dynamics(q, qd, tau)
    np.testing.assert_allclose(fd, ref, rtol=0, atol=1e-9 * np.abs(ref).max())


def test_the_ltdl_solve_equals_the_articulated_body_algorithm(robot, rng):
    """forward_dynamics_cholesky (M⁻¹(τ − h) by LTDL) against ABA and numpy's solve, and
    inverting rnea; one state and a batch row by row the same bits."""
    inputs = random_inputs(rng, robot, 200)
    q, qd, tau = inputs["q"], inputs["qd"], inputs["tau"]
    ltdl = robot.forward_dynamics_cholesky(q, qd, tau)
    assert ltdl.shape == (200, 6)
    aba = robot.forward_dynamics(q, qd, tau)
    np.testing.assert_allclose(ltdl, aba, rtol=0, atol=1e-10 * np.abs(aba).max())
    ref = np.linalg.solve(robot.mass_matrix(q), (tau - robot.nonlinear_effects(q, qd))[..., None])[..., 0]
    np.testing.assert_allclose(ltdl, ref, rtol=0, atol=1e-9 * np.abs(ref).max())
    qdd = rng.normal(scale=5.0, size=(200, 6))
    back = robot.forward_dynamics_cholesky(q, qd, robot.rnea(q, qd, qdd))
    assert np.all(np.abs(back - qdd) <= 1e-9 * np.abs(qdd).max(axis=1, keepdims=True))
    for k in range(0, 200, 37):
        np.testing.assert_array_equal(robot.forward_dynamics_cholesky(q[k], qd[k], tau[k]), ltdl[k])


def test_at_rest_under_gravity_torques_nothing_moves(robot, rng):
    q = random_states(rng, robot, 50)
    qdd = robot.forward_dynamics(q, np.zeros_like(q), robot.gravity_torques(q))
    assert np.abs(qdd).max() < 1e-9
    # With no torque at all the arm falls: joint 2 accelerates.
    falling = robot.forward_dynamics(q, np.zeros_like(q), np.zeros_like(q))
    assert np.abs(falling[:, 1]).max() > 1.0


# --- batches ------------------------------------------------------------------


@pytest.mark.parametrize("name", list(ARGS))
def test_batch_equals_one_state_calls(robot, rng, name):
    for n in (1, 3, 8, m16ib.PARALLEL_THRESHOLD + 5):  # one thread, then every core
        inputs = random_inputs(rng, robot, n)
        batch = call(robot, name, inputs)
        shape = (n, 6, 6) if name == "mass_matrix" else (n, 6)
        assert batch.shape == shape and batch.dtype == np.float64 and batch.flags.c_contiguous
        loop = np.array([call(robot, name, inputs, k) for k in range(n)])
        assert np.array_equal(batch, loop)
        assert_same_bits(batch, loop)


@pytest.mark.parametrize("name", list(ARGS))
def test_empty_batch(robot, name):
    out = call(robot, name, {a: np.zeros((0, 6)) for a in ARGS[name]})
    assert out.shape == ((0, 6, 6) if name == "mass_matrix" else (0, 6))


@pytest.mark.parametrize("name", list(ARGS))
def test_inputs_of_any_real_dtype_and_layout(robot, rng, name):
    inputs = random_inputs(rng, robot, 8)
    ref = call(robot, name, inputs)
    fortran = {a: np.asfortranarray(x) for a, x in inputs.items()}
    np.testing.assert_array_equal(call(robot, name, fortran), ref)
    lists = {a: x.tolist() for a, x in inputs.items()}
    np.testing.assert_array_equal(call(robot, name, lists), ref)
    np.testing.assert_array_equal(call(robot, name, inputs, 2), ref[2])
    strided = {a: np.repeat(x, 2, axis=0)[::2] for a, x in inputs.items()}
    np.testing.assert_array_equal(call(robot, name, strided), ref)


def test_mass_matrix_batch_is_symmetric_to_the_bit(robot, rng):
    m = robot.mass_matrix(random_states(rng, robot, m16ib.PARALLEL_THRESHOLD + 1))
    np.testing.assert_array_equal(m, np.swapaxes(m, 1, 2))


@pytest.mark.parametrize("name", ["mass_matrix", "forward_dynamics"])
def test_batch_releases_the_gil(robot, rng, name):
    """While a large batch runs in another thread, this thread keeps running
    Python: its longest pause is much shorter than the call."""
    def make(n):
        inputs = random_inputs(rng, robot, n)
        return lambda: call(robot, name, inputs)

    assert releases_the_gil(make, 100_000).shape[0] >= 100_000


# --- bad inputs ---------------------------------------------------------------


@pytest.mark.parametrize("case", list(BAD_ARRAYS))
@pytest.mark.parametrize("name, arg", [(f, a) for f, args in ARGS.items() for a in args])
def test_bad_array(robot, name, arg, case):
    args = {a: Z for a in ARGS[name]}
    args[arg] = BAD_ARRAYS[case]
    with pytest.raises(ValueError) as e:
        getattr(robot, name)(*args.values())
    assert_names(e, arg)


@pytest.mark.parametrize("name, arg", [(f, a) for f, args in ARGS.items() for a in args])
def test_non_finite_row_in_a_batch(robot, name, arg):
    for n in (10, m16ib.PARALLEL_THRESHOLD * 2):
        args = {a: np.zeros((n, 6)) for a in ARGS[name]}
        bad = args[arg].copy()
        bad[n - 3, 2] = np.nan
        bad[n - 2, 1] = np.inf
        args[arg] = bad
        with pytest.raises(ValueError, match=f"^{arg}: .*row {n - 3} ") as e:
            getattr(robot, name)(*args.values())
        assert_names(e, arg)


@pytest.mark.parametrize("name, arg", [(f, a) for f, args in ARGS.items() for a in args[1:]])
def test_mismatched_shapes(robot, name, arg):
    for q, other in [(np.zeros((4, 6)), np.zeros((5, 6))), (Z, np.zeros((1, 6))), (np.zeros((3, 6)), Z)]:
        args = {a: q for a in ARGS[name]}
        args[arg] = other
        with pytest.raises(ValueError, match=f"^{arg}: shape .* does not match q's") as e:
            getattr(robot, name)(*args.values())
        assert_names(e, arg)


def test_forward_dynamics_overflow_is_an_error_not_a_nan(robot):
    huge = np.full(6, 1e200)
    with pytest.raises(ValueError, match="^forward_dynamics: .*not finite"):
        robot.forward_dynamics(Z, huge, Z)
    with pytest.raises(ValueError, match="^forward_dynamics: .*row 1 "):
        robot.forward_dynamics(np.zeros((3, 6)), np.array([Z, huge, Z]), np.zeros((3, 6)))
    n = m16ib.PARALLEL_THRESHOLD + 10
    qd = np.zeros((n, 6))
    qd[n - 4] = huge
    with pytest.raises(ValueError, match=f"^forward_dynamics: .*row {n - 4} "):
        robot.forward_dynamics(np.zeros((n, 6)), qd, np.zeros((n, 6)))
    with pytest.raises(ValueError, match="^nonlinear_effects: .*not finite"):
        robot.nonlinear_effects(Z, huge)
    with pytest.raises(ValueError, match="^forward_dynamics_cholesky: .*row 1 "):
        robot.forward_dynamics_cholesky(np.zeros((3, 6)), np.array([Z, huge, Z]), np.zeros((3, 6)))


@pytest.mark.parametrize("name", list(ARGS))
def test_too_large_a_batch_is_a_memory_error(robot, name):
    """A zero-copy view of 10^11 states cannot be copied or answered: MemoryError, no crash."""
    huge = np.broadcast_to(Z, (10**11, 6))
    with pytest.raises(MemoryError):
        getattr(robot, name)(*[huge] * len(ARGS[name]))


def no_inertia_urdf(path):
    """Six continuous joints, links without <inertial>: kinematics only."""
    links = "".join(f"<link name='l{i}'/>" for i in range(7))
    joints = "".join(
        f"<joint name='j{i}' type='continuous'><parent link='l{i - 1}'/><child link='l{i}'/>"
        f"<origin xyz='0 0 0.1'/><axis xyz='0 {i % 2} {1 - i % 2}'/></joint>"
        for i in range(1, 7)
    )
    path.write_text(f"<robot name='bare'>{links}{joints}</robot>")
    return path


@pytest.mark.parametrize("name", list(ARGS))
def test_a_robot_without_inertia_has_no_dynamics(tmp_path, name):
    robot = m16ib.Robot.from_urdf(no_inertia_urdf(tmp_path / "bare.urdf"))
    assert robot.fk(Z).shape == (4, 4)
    with pytest.raises(ValueError, match="inertial"):
        getattr(robot, name)(*[Z] * len(ARGS[name]))
