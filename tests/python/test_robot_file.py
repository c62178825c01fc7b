"""Robot.from_dh, Robot.from_file and the inertia check on load.

The DH tables are checked against formulas written here (the modified
convention's matrix product) and against the built-in preset; with Robotics
Toolbox for Python installed, against its Puma 560 (skipped without it)."""

import os
import warnings

import numpy as np
import pytest

import m16ib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLE = os.path.join(ROOT, "examples", "robots", "m16ib.json")


def test_the_shipped_file_is_the_built_in_robot():
    a, b = m16ib.Robot.from_file(EXAMPLE, payload=2.0), m16ib.Robot.m16ib(2.0)
    rng = np.random.default_rng(3)
    q, qd, qdd = rng.uniform(-1, 1, (20, 6)), rng.uniform(-2, 2, (20, 6)), rng.uniform(-5, 5, (20, 6))
    np.testing.assert_allclose(a.rnea(q, qd, qdd), b.rnea(q, qd, qdd), rtol=1e-12, atol=1e-12)
    assert a.inertia_warnings() == []


def rx(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rz(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def tr(x, y, z):
    m = np.eye(4)
    m[:3, 3] = [x, y, z]
    return m


ROWS = np.array([[0.0, 0.3, 0.2], [0.4, 0.0, -1.1], [0.3, 0.1, 0.9], [0.0, 0.5, -0.4], [0.1, 0.0, 1.2], [0.0, 0.1, 0.0]])


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_fk_is_the_product_of_the_conventions_matrices(convention):
    robot = m16ib.Robot.from_dh(ROWS, convention=convention)
    rng = np.random.default_rng(4)
    for q in rng.uniform(-2, 2, (10, 6)):
        t = np.eye(4)
        for (a, d, alpha), th in zip(ROWS, q, strict=False):
            if convention == "standard":
                t = t @ rz(th) @ tr(0, 0, d) @ tr(a, 0, 0) @ rx(alpha)
            else:
                t = t @ rx(alpha) @ tr(a, 0, 0) @ rz(th) @ tr(0, 0, d)
        np.testing.assert_allclose(robot.fk(q), t, atol=1e-12)


def test_non_physical_inertias_warn_or_raise():
    bad = [(1.0, [0, 0, 0], np.diag([0.1, 0.2, 0.1]))] * 6
    bad[1] = (1.0, [0, 0, 0], np.diag([0.1, 0.2, 0.5]))
    with pytest.warns(UserWarning, match=r"link 'link_2': inertia violates I_xx \+ I_yy ≥ I_zz: 0.1 \+ 0.2 = 0.3 < 0.5"):
        robot = m16ib.Robot.from_dh(ROWS, inertias=bad)
    assert len(robot.inertia_warnings()) == 1
    with pytest.raises(ValueError, match="link 'link_2'"):
        m16ib.Robot.from_dh(ROWS, inertias=bad, strict=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        m16ib.Robot.from_dh(ROWS, inertias=[(1.0, [0, 0, 0], np.diag([0.1, 0.2, 0.3]))] * 6)


def test_bad_tables_are_refused_by_name():
    with pytest.raises(ValueError, match="convention"):
        m16ib.Robot.from_dh(ROWS, convention="craig")
    with pytest.raises(ValueError, match="rows"):
        m16ib.Robot.from_dh(ROWS[:5])
    nan = ROWS.copy()
    nan[2, 1] = np.nan
    with pytest.raises(ValueError, match="joint 3"):
        m16ib.Robot.from_dh(nan)
    with pytest.raises(ValueError, match="joint 4: mass"):
        m16ib.Robot.from_dh(ROWS, inertias=[(1.0, [0, 0, 0], np.eye(3) * 0.1)] * 3 + [(-1.0, [0, 0, 0], np.eye(3))] + [(1.0, [0, 0, 0], np.eye(3) * 0.1)] * 2)


def test_a_bad_file_names_file_joint_and_key(tmp_path):
    text = open(EXAMPLE).read().replace('"mass": 25, ', "", 1)
    p = tmp_path / "bad.json"
    p.write_text(text)
    with pytest.raises(ValueError, match=r"bad.json: joint 3: `mass`: missing"):
        m16ib.Robot.from_file(p)


def test_puma560_against_robotics_toolbox():
    """Robotics Toolbox for Python's Puma 560 (standard DH, its own link inertias): FK and rne to 1e-10.

    Friction and rotor inertias off (they are the drives' business in m16ib). Not
    installed by scripts/test-python.sh (with its dependencies ~150 MB):
    `.venv/bin/pip install roboticstoolbox-python` to run it."""
    rtb = pytest.importorskip(
        "roboticstoolbox", reason="Robotics Toolbox for Python is absent (pip install roboticstoolbox-python)"
    )
    puma = rtb.models.DH.Puma560().nofriction(coulomb=True, viscous=True)
    for link in puma.links:
        link.Jm = 0.0
    rows = [[L.a, L.d, L.alpha, L.offset] for L in puma.links]
    inertias = [(L.m, np.asarray(L.r, float), np.asarray(L.I, float)) for L in puma.links]
    qlim = np.array([L.qlim for L in puma.links], float)
    # Its link 1 holds only I_zz = 0.35 (Armstrong's figures) and link 3 has I_yy > I_xx + I_zz:
    # no real body has either, and the load says so.
    with pytest.warns(UserWarning) as record:
        robot = m16ib.Robot.from_dh(rows, "standard", inertias, q_min=qlim[:, 0], q_max=qlim[:, 1], gravity=puma.gravity)
    messages = sorted(str(w.message) for w in record)
    assert [m.split(":")[0] for m in messages] == ["link 'link_1'", "link 'link_3'"], messages
    assert "I_zz + I_xx ≥ I_yy: 0.0125 + 0.066 = 0.0785 < 0.086" in messages[1]
    base, tool = puma.base.A, puma.tool.A
    rng = np.random.default_rng(5)
    for _ in range(20):
        q = rng.uniform(qlim[:, 0], qlim[:, 1]) * 0.9
        qd, qdd = rng.uniform(-2, 2, 6), rng.uniform(-5, 5, 6)
        t = np.linalg.inv(base) @ puma.fkine(q).A @ np.linalg.inv(tool)
        np.testing.assert_allclose(robot.fk(q), t, atol=1e-10)
        np.testing.assert_allclose(robot.rnea(q, qd, qdd), puma.rne(q, qd, qdd), rtol=0, atol=1e-10)
