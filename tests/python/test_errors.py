"""Every bad input is a ValueError whose message names the argument: never a
panic, a crash or a silent NaN."""

import math

import numpy as np
import pytest

import m16ib

Z = np.zeros(6)

BAD_ARRAYS = {
    "wrong length": [0.0] * 5,
    "scalar": 1.0,
    "3-d": np.zeros((2, 3, 6)),
    "NaN": [0, 0, math.nan, 0, 0, 0],
    "infinity": [0, 0, 0, math.inf, 0, 0],
    "strings": ["a"] * 6,
    "complex": np.ones(6, dtype=complex),
    "bool": np.ones(6, dtype=bool),
    "objects": [None] * 6,
    "ragged": [[0.0] * 6, [0.0] * 5],
}


def assert_names(exc_info, name):
    msg = str(exc_info.value)
    assert msg.startswith(f"{name}:") or f"invalid {name} " in msg, msg


@pytest.mark.parametrize("case", list(BAD_ARRAYS))
@pytest.mark.parametrize("arg", ["q", "qd", "qdd"])
def test_rnea_bad_array(robot, arg, case):
    args = {"q": Z, "qd": Z, "qdd": Z, arg: BAD_ARRAYS[case]}
    with pytest.raises(ValueError) as e:
        robot.rnea(**args)
    assert_names(e, arg)


@pytest.mark.parametrize("arg", ["q", "qd", "qdd"])
def test_rnea_non_finite_row_in_a_batch(robot, arg):
    for n in (10, m16ib.PARALLEL_THRESHOLD * 2):
        args = {name: np.zeros((n, 6)) for name in ("q", "qd", "qdd")}
        bad = args[arg].copy()
        bad[n - 3, 2] = np.nan
        bad[n - 2, 1] = np.inf
        args[arg] = bad
        with pytest.raises(ValueError, match=f"^{arg}: .*row {n - 3} ") as e:
            robot.rnea(**args)
        assert_names(e, arg)


def test_rnea_batch_names_the_lowest_bad_row_across_chunks(robot):
    """Chunks of a large batch are checked in parallel: the error is still the
    lowest bad row of all inputs, and the first input at fault on that row."""
    n = m16ib.PARALLEL_THRESHOLD * 2
    args = {name: np.zeros((n, 6)) for name in ("q", "qd", "qdd")}
    args["q"][n - 5, 0] = np.nan  # a later chunk
    args["qdd"][1500, 3] = np.inf  # the second chunk
    with pytest.raises(ValueError, match="^qdd: .*row 1500 "):
        robot.rnea(**args)
    args["qd"][1500, 0] = np.nan  # the same row: qd comes before qdd
    with pytest.raises(ValueError, match="^qd: .*row 1500 "):
        robot.rnea(**args)


@pytest.mark.parametrize("n, bad", [(2000, 500), (2000, 1500), (20000, 1500), (20000, 9000)])
def test_a_bad_input_row_is_named_before_a_lower_overflow(robot, n, bad):
    """A row whose finite inputs overflow does not hide a bad input further on,
    in the same chunk of the batch or another, on one thread or across the pool."""
    q, qd, qdd = np.zeros((n, 6)), np.zeros((n, 6)), np.zeros((n, 6))
    qdd[5] = 1e308  # row 5's torques overflow
    q[bad, 0] = np.nan
    with pytest.raises(ValueError, match=f"^q: .*row {bad} "):
        robot.rnea(q, qd, qdd)
    with pytest.raises(ValueError, match=f"^q: .*row {bad} "):
        robot.inverse_dynamics(q, qd, qdd)
    q[bad, 0] = 0.0
    with pytest.raises(ValueError, match="^rnea: .*row 5 "):
        robot.rnea(q, qd, qdd)


@pytest.mark.parametrize("arg", ["qd", "qdd"])
def test_rnea_mismatched_shapes(robot, arg):
    for q, other in [(np.zeros((4, 6)), np.zeros((5, 6))), (Z, np.zeros((1, 6))), (np.zeros((3, 6)), Z)]:
        args = {"q": q, "qd": q, "qdd": q, arg: other}
        with pytest.raises(ValueError, match=f"^{arg}: shape .* does not match q's") as e:
            robot.rnea(**args)
        assert_names(e, arg)


def test_rnea_overflow_is_an_error_not_a_nan(robot):
    with pytest.raises(ValueError, match="not finite"):
        robot.rnea(Z, np.full(6, 1e200), Z)
    with pytest.raises(ValueError, match="row 1 "):
        robot.rnea(np.zeros((3, 6)), np.array([Z, np.full(6, 1e200), Z]), np.zeros((3, 6)))


@pytest.mark.parametrize("case", list(BAD_ARRAYS))
@pytest.mark.parametrize("method", ["fk", "jacobian"])
def test_kinematics_bad_q(robot, method, case):
    with pytest.raises(ValueError) as e:
        getattr(robot, method)(BAD_ARRAYS[case])
    assert_names(e, "q")


@pytest.mark.parametrize("case", list(BAD_ARRAYS))
def test_inverse_dynamics_bad_q(robot, case):
    with pytest.raises(ValueError) as e:
        robot.inverse_dynamics(BAD_ARRAYS[case], Z, Z)
    assert_names(e, "q")


def start_pose(robot):
    return robot.fk(m16ib.REPORT_Q0)


BAD_POSES = {
    "shape": np.eye(3),
    "NaN": np.full((4, 4), np.nan),
    "not a rotation": np.diag([2.0, 1.0, 1.0, 1.0]),
    "reflection": np.diag([-1.0, 1.0, 1.0, 1.0]),
    "last row": np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1.0]]),
    "strings": [["x"] * 4] * 4,
}


@pytest.mark.parametrize("case", list(BAD_POSES))
def test_ik_bad_pose(robot, case):
    with pytest.raises(ValueError) as e:
        robot.ik(BAD_POSES[case], m16ib.REPORT_Q0)
    assert not isinstance(e.value, m16ib.IkError)
    assert_names(e, "pose")


@pytest.mark.parametrize("case", list(BAD_ARRAYS))
def test_ik_bad_q0(robot, case):
    with pytest.raises(ValueError) as e:
        robot.ik(start_pose(robot), BAD_ARRAYS[case])
    assert_names(e, "q0")


@pytest.mark.parametrize(
    "name, value",
    [
        ("step", 0.0),
        ("step", 1.5),
        ("step", math.nan),
        ("null_space_gain", -1.0),
        ("max_iterations", 0),
        ("max_iterations", 2.5),
        ("max_iterations", -3),
        ("position_tolerance", 0.0),
        ("orientation_tolerance", math.inf),
        ("orientation_task", "sideways"),
        ("position_task", 7),
        ("step", "big"),
    ],
)
def test_ik_bad_options(robot, name, value):
    with pytest.raises(ValueError) as e:
        robot.ik(start_pose(robot), m16ib.REPORT_Q0, **{name: value})
    assert_names(e, name)
    with pytest.raises(ValueError) as e:
        m16ib.lift(**{name: value})
    assert_names(e, name)


def test_unknown_keyword_is_a_type_error(robot):
    with pytest.raises(TypeError, match="tolerance"):
        robot.ik(start_pose(robot), m16ib.REPORT_Q0, tolerance=1e-6)
    with pytest.raises(TypeError):
        m16ib.lift(speed=3.0)


@pytest.mark.parametrize(
    "name, value",
    [
        ("mass", -1.0),
        ("mass", math.nan),
        ("mass", "heavy"),
        ("height", -0.1),
        ("height", math.inf),
        ("time", 0.0),
        ("time", -5.0),
        ("dt", 0.0),
        ("dt", 0.03),  # 10 s is not a whole number of 0.03 s steps
        ("dt", 20.0),
        ("dt", [0.04]),
        ("start", (0.0, math.nan, 0.0)),
        ("start", (0.0, 0.0)),
        ("direction", (0.0, 0.0, 0.0)),
        ("direction", "up"),
        ("orientation", np.diag([1.0, 1.0, -1.0])),
        ("orientation", np.eye(4)),
        ("q0", np.zeros(5)),
        ("q0", [0, 0, 0, 0, 0, math.inf]),
        ("rates", "spline"),
        ("rates", 3),
    ],
)
def test_lift_bad_arguments(name, value):
    with pytest.raises(ValueError) as e:
        m16ib.lift(**{name: value})
    assert_names(e, name)


def test_lift_out_of_reach_is_an_ik_error():
    with pytest.raises(m16ib.IkError, match="path point"):
        m16ib.lift(start=(3.0, 0.0, 0.5))


@pytest.mark.parametrize("value", [-1.0, math.nan, math.inf, "two"])
def test_robot_bad_payload(value):
    with pytest.raises(ValueError) as e:
        m16ib.Robot.m16ib(payload=value)
    assert_names(e, "payload")


def test_robot_bad_payload_inertia():
    with pytest.raises(ValueError, match="inertia"):
        m16ib.Robot.m16ib(payload=1.0, payload_inertia=[[1, 2, 0], [0, 1, 0], [0, 0, 1]])
    with pytest.raises(ValueError) as e:
        m16ib.Robot.m16ib(payload=1.0, payload_com=[0, 0])
    assert_names(e, "payload_com")


@pytest.mark.parametrize("method", ["rnea", "inverse_dynamics", "fk"])
def test_too_large_a_batch_is_a_memory_error(robot, method):
    """A zero-copy view of 10^11 states cannot be copied or answered: MemoryError, no crash."""
    huge = np.broadcast_to(Z, (10**11, 6))
    args = (huge,) if method == "fk" else (huge, huge, huge)
    with pytest.raises(MemoryError):
        getattr(robot, method)(*args)


@pytest.mark.parametrize(
    "call, values",
    [
        (lambda r: m16ib.lift(rates=r), ["exact", "finite-difference", "finite-difference-filtered"]),
        (
            lambda r: m16ib.Robot.m16ib().ik(np.eye(4), Z, orientation_task=r),
            ["none", "along-tool-axis", "normal-to-tool-axis", "full"],
        ),
    ],
)
def test_a_bad_choice_lists_every_value(call, values):
    with pytest.raises(ValueError) as e:
        call("magic")
    msg = str(e.value)
    for v in values:
        assert f"'{v}'" in msg, msg


def test_choices_take_underscores_for_hyphens():
    a = m16ib.lift(rates="finite_difference_filtered", time=2.0)
    b = m16ib.lift(rates="finite-difference-filtered", time=2.0)
    np.testing.assert_array_equal(a.qd, b.qd)
