"""m16ib.Drives and the motor figures: the motor torques of lift and dynamics
against the model written here in numpy (independently of the Rust code),
the summary dict against the CLI's summary.json, the rotor inertia in the
model (Robot.with_armature) against M + diag(N²J_m), and Pinocchio's
model.armature when the `pin` wheel is installed."""

import json

import numpy as np
import pytest

import m16ib
from conftest import REPO, run_cli

EXAMPLE = REPO / "examples" / "drives-m16ib-illustrative.json"


@pytest.fixture(scope="module")
def drives():
    return m16ib.Drives.from_json(EXAMPLE)


def assert_names(exc_info, *needles):
    msg = str(exc_info.value)
    for n in needles:
        assert n in msg, (n, msg)


def numpy_motor_torques(d, qd, qdd, tau):
    """τ_m of docs/motor-sizing.md's model, per sample and joint, in numpy (standstill: |ω_m| ≤ 1e-9 rad/s)."""
    n, eta = np.asarray(d.gear_ratio), np.asarray(d.efficiency)
    jm, b, tc = np.asarray(d.rotor_inertia_kgm2), np.asarray(d.viscous_nms_per_rad), np.asarray(d.coulomb_nm)
    w, a = n * qd, n * qdd
    load = np.where(tau * qd >= 0, tau / (n * eta), tau * eta / n)
    return jm * a + b * w + tc * np.where(np.abs(w) > 1e-9, np.sign(w), 0.0) + load, w


def test_the_example_file_and_keyword_arguments_give_the_same_drives(drives):
    data = json.loads(EXAMPLE.read_text())
    again = m16ib.Drives(**{k: v for k, v in data.items() if k != "comment"})
    for key in ("gear_ratio", "efficiency", "rotor_inertia_kgm2", "coulomb_nm", "max_speed_rpm"):
        np.testing.assert_allclose(getattr(again, key), data[key], rtol=1e-15)
        np.testing.assert_allclose(getattr(drives, key), data[key], rtol=1e-15)
    np.testing.assert_allclose(drives.armature, np.square(data["gear_ratio"]) * np.asarray(data["rotor_inertia_kgm2"]))
    ideal = m16ib.Drives([100] * 6, rated_torque_nm=[1, None, 2, None, 3, None])
    assert ideal.efficiency == [1.0] * 6 and ideal.rated_torque_nm == [1.0, None, 2.0, None, 3.0, None]


@pytest.mark.parametrize(
    "kwargs, needles",
    [
        (dict(gear_ratio=[100, 100, 0, 100, 100, 100]), ["gear_ratio", "joint 3"]),
        (dict(gear_ratio=[100] * 6, efficiency=[1, 1, 1, 1, 1, 1.1]), ["efficiency", "joint 6"]),
        (dict(gear_ratio=[100] * 6, rotor_inertia_kgm2=[0, -1, 0, 0, 0, 0]), ["rotor_inertia_kgm2", "joint 2"]),
        (dict(gear_ratio=[100] * 6, peak_torque_nm=[1, 1, 1, 1, 0, 1]), ["peak_torque_nm", "joint 5"]),
        (dict(gear_ratio=[100] * 5), ["gear_ratio"]),
        (dict(gear_ratio=[100] * 6, max_speed_rpm=[1, 1, 1, 1, 1]), ["max_speed_rpm", "6"]),
        (dict(gear_ratio=[100] * 6, coulomb_nm=[0, 0, 0, float("nan"), 0, 0]), ["coulomb_nm"]),
    ],
)
def test_bad_drives_raise_value_error_naming_key_and_joint(kwargs, needles):
    with pytest.raises(ValueError) as e:
        m16ib.Drives(**kwargs)
    assert_names(e, *needles)


def test_a_malformed_drives_file_names_file_line_and_key(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"gear_ratio": [100, 100, 100, 100, 100, 100],\n "gear_ratio": [1, 1, 1, 1, 1, 1]}')
    with pytest.raises(ValueError) as e:
        m16ib.Drives.from_json(bad)
    assert_names(e, "bad.json:2", "gear_ratio", "twice")
    with pytest.raises(OSError):
        m16ib.Drives.from_json(tmp_path / "missing.json")


def test_lift_and_dynamics_with_drives_give_the_model_s_motor_torques(drives):
    traj = m16ib.lift(drives=drives)
    assert traj.tau_motor.shape == (251, 6) and traj.speed_motor.shape == (251, 6)
    assert not traj.tau_motor.flags.writeable
    tau_m, w = numpy_motor_torques(drives, traj.qd, traj.qdd, traj.tau)
    np.testing.assert_allclose(traj.tau_motor, tau_m, rtol=1e-13, atol=1e-15)
    np.testing.assert_array_equal(traj.speed_motor, w)
    again = m16ib.dynamics(traj, rates="file", drives=drives)
    np.testing.assert_array_equal(again.tau_motor, traj.tau_motor)
    assert m16ib.lift().tau_motor is None and m16ib.lift().drives is None
    assert traj.drives.gear_ratio == drives.gear_ratio


def test_summary_dict_is_the_cli_s_summary_json(drives, tmp_path):
    traj = m16ib.lift(drives=drives)
    d = traj.summary_dict(dwell=5.0)
    run_cli("lift", "--drives", EXAMPLE, "--dwell", "5", "--no-mcap", "--no-plots", "--out", tmp_path)
    cli = json.loads((tmp_path / "lift.summary.json").read_text())
    assert d["command"] == "python" and cli["command"] == "lift"
    for key in ("joints", "motors", "exceeded", "points", "duration_s", "within_limits", "ik_iterations_max"):
        assert d[key] == cli[key], key
    # Its figures, from the arrays.
    for i in range(6):
        m = d["motors"]["joints"][i]
        assert m["peak_torque_nm"] == np.abs(traj.tau_motor[:, i]).max()
        assert m["peak_speed_rpm"] == pytest.approx(np.abs(traj.speed_motor[:, i]).max() * 60 / (2 * np.pi), rel=1e-12)
    assert "RMS cycle" in traj.summary(dwell=5.0)
    assert m16ib.lift().summary_dict()["motors"] is None


def test_the_rotors_enter_the_model_as_pinocchio_s_armature(robot, rng):
    a = np.array([0.9, 1.4, 0.5, 0.06, 0.05, 0.02])
    geared = robot.with_armature(a)
    np.testing.assert_array_equal(geared.armature, a)
    q = rng.uniform(robot.q_min, robot.q_max, size=(50, 6))
    qd, qdd = rng.normal(size=(50, 6)), rng.normal(size=(50, 6))
    np.testing.assert_allclose(geared.rnea(q, qd, qdd), robot.rnea(q, qd, qdd) + a * qdd, rtol=1e-12, atol=1e-9)
    m, m0 = geared.mass_matrix(q), robot.mass_matrix(q)
    np.testing.assert_allclose(m - m0, np.broadcast_to(np.diag(a), m.shape), atol=1e-12)
    tau = geared.rnea(q, qd, qdd)
    np.testing.assert_allclose(geared.forward_dynamics(q, qd, tau), qdd, rtol=1e-8, atol=1e-8)
    with pytest.raises(ValueError) as e:
        robot.with_armature([0, 0, -1, 0, 0, 0])
    assert_names(e, "armature", "joint 3")


def test_pinocchio_with_armature_gives_the_same_torques(robot, rng, tmp_path):
    pin = pytest.importorskip("pinocchio", reason="Pinocchio (pip install pin) is not installed")
    d = m16ib.Drives([145, 145, 137, 85, 88, 57], rotor_inertia_kgm2=[1.2e-3, 2e-3, 1.2e-3, 2.9e-4, 2.9e-4, 1.5e-4])
    urdf = tmp_path / "m16ib.urdf"
    run_cli("urdf", "--mass", "2", "-o", urdf)
    model = pin.buildModelFromUrdf(str(urdf))
    model.armature = np.asarray(d.armature)
    data = model.createData()
    geared = robot.with_armature(d.armature)
    for _ in range(50):
        q = rng.uniform(robot.q_min, robot.q_max)
        qd, qdd = rng.normal(size=6), rng.normal(size=6)
        ref = pin.rnea(model, data, q, qd, qdd)
        np.testing.assert_allclose(geared.rnea(q, qd, qdd), ref, rtol=1e-10, atol=1e-9)
        np.testing.assert_allclose(geared.mass_matrix(q), pin.crba(model, data, q), rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(
            geared.forward_dynamics(q, qd, ref), pin.aba(model, data, q, qd, ref), rtol=1e-8, atol=1e-8
        )


def test_simulate_with_drives_keeps_the_plan(drives):
    sim = m16ib.simulate(m16ib.lift(), drives=drives)
    assert np.abs(sim.err).max() < 1e-6
    plan = m16ib.lift()
    np.testing.assert_allclose(sim.tau, plan.tau + np.asarray(drives.armature) * plan.qdd, atol=1e-2)


def numpy_reducer_lives(d, traj, dwell):
    """Each reducer's life (h) in numpy from the trajectory's arrays: Nabtesco's RV formula
    K·(N_0/N_m)·(T_0/T_m)^(10/3) and Harmonic Drive's L_n·(n_N/n_in)·(T_N/T_av)³ (docs/motor-sizing.md),
    the integrals by numpy's trapezoid rule; None where the joint does not move."""
    t, lives = np.arange(len(traj.q)) * traj.dt, []
    rpm = 2 * np.pi / 60
    for i in range(6):
        n = np.abs(traj.qd[:, i])
        n[d.gear_ratio[i] * n <= 1e-9] = 0.0
        torque = np.abs(traj.tau[:, i])
        travel = np.trapezoid(n, t)
        if travel == 0.0:
            lives.append(None)
            continue
        p = 10 / 3 if d.reducer_type[i] == "rv" else 3.0
        tm = (np.trapezoid(n * torque**p, t) / travel) ** (1 / p)
        if tm <= 1e-9:  # rounding noise: no load, no life (docs/reducer-life.md)
            lives.append(None)
            continue
        rated_speed = d.reducer_rated_speed_rpm[i] * rpm
        if d.reducer_type[i] == "rv":
            life = d.reducer_rated_life_h[i] * rated_speed / (travel / t[-1]) * (d.reducer_rated_torque_nm[i] / tm) ** p
        else:
            n_in = d.gear_ratio[i] * travel / (t[-1] + dwell)
            life = d.reducer_rated_life_h[i] * rated_speed / n_in * (d.reducer_rated_torque_nm[i] / tm) ** 3
        lives.append(life)
    return lives


def test_reducer_lives_agree_with_numpy_and_the_cli(drives, tmp_path):
    assert drives.reducer_type == ["rv", "rv", "rv", "harmonic", "harmonic", "harmonic"]
    data = json.loads(EXAMPLE.read_text())
    np.testing.assert_allclose(drives.reducer_rated_speed_rpm, data["reducer_rated_speed_rpm"], rtol=1e-15)
    assert drives.reducer_average_torque_nm == data["reducer_average_torque_nm"]
    traj = m16ib.lift(drives=drives)
    d = traj.summary_dict(dwell=5.0, service=(16, 240))
    r = d["reducers"]
    for i, life in enumerate(numpy_reducer_lives(drives, traj, 5.0)):
        got = r["joints"][i]["life_h"]
        if life is None:
            assert got is None and r["joints"][i]["life_reason"] in ("the joint does not move", "the joint carries no load while it moves")
        else:
            assert got == pytest.approx(life, rel=1e-9), i
    run_cli("lift", "--drives", EXAMPLE, "--dwell", "5", "--service", "16,240", "--no-mcap", "--no-plots", "--out", tmp_path)
    cli = json.loads((tmp_path / "lift.summary.json").read_text())
    assert r == cli["reducers"]
    assert "years at 16" in traj.summary(dwell=5.0, service=(16, 240))
    with pytest.raises(ValueError, match="service"):
        traj.summary_dict(service=(25, 240))
    with pytest.raises(ValueError, match="life-target"):
        traj.summary_dict(life_target=0.0)
    assert m16ib.lift(drives=m16ib.Drives([100] * 6)).summary_dict()["reducers"] is None


@pytest.mark.parametrize(
    "kwargs, needles",
    [
        (dict(reducer_type=["rv"] * 5 + ["cyclo"]), ["reducer_type", "joint 6"]),
        (dict(reducer_type="rvrvrv"), ["reducer_type"]),
        (dict(reducer_type=["rv"] + [None] * 5), ["reducer_rated_torque_nm", "joint 1", "all four"]),
        (dict(reducer_peak_torque_nm=[1, 1, 0, 1, 1, 1]), ["reducer_peak_torque_nm", "joint 3"]),
        (dict(reducer_rated_life_h=[1, 1, 1, 1, 1, float("inf")]), ["reducer_rated_life_h"]),
    ],
)
def test_bad_reducer_figures_raise_value_error_naming_key_and_joint(kwargs, needles):
    with pytest.raises(ValueError) as e:
        m16ib.Drives([100] * 6, **kwargs)
    assert_names(e, *needles)


def test_the_sweep_s_shortest_reducer_life_is_the_single_lifts(drives):
    table = m16ib.sweep(mass="2,8", height=0.2, time="5,10", drives=drives, dwell=1.0)
    assert len(table["mass"]) == 4
    for k in range(4):
        traj = m16ib.lift(mass=table["mass"][k], height=0.2, time=table["time"][k], drives=drives)
        joints = traj.summary_dict(dwell=1.0)["reducers"]["joints"]
        life, joint = min((j["life_h"], j["joint"]) for j in joints if j["life_h"] is not None)
        assert table["min_reducer_life_h"][k] == life and table["min_reducer_life_joint"][k] == joint, k
    # Heavier and faster wears the reducers out sooner.
    assert table["min_reducer_life_h"][2] < table["min_reducer_life_h"][1]
    assert "min_reducer_life_h" not in m16ib.sweep(mass=2, height=0.2, time=10, drives=m16ib.Drives([100] * 6))
