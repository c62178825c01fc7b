"""m16ib.Payload: a real payload (mass, centre of mass, inertia) on the flange.
Its static torques against the point mass at its centre (the inertia does not
act at rest), its dynamic share against J_ωᵀ R I Rᵀ J_ω q̈ written here from the
Jacobian, and bad payloads refused by name."""

import numpy as np
import pytest

import m16ib

# The example of docs/robots.md: a 0.1 m cube of 2 kg hanging 0.05 m below the flange.
CUBE = dict(mass=2.0, com=[0.0, 0.0, 0.05], inertia=np.diag([2.0 * 0.1**2 / 6] * 3))


def test_a_payload_object_equals_the_keyword_form(rng):
    p = m16ib.Payload(**CUBE)
    a = m16ib.Robot.m16ib(payload=p)
    b = m16ib.Robot.m16ib(payload=2.0, payload_com=CUBE["com"], payload_inertia=CUBE["inertia"])
    q = rng.uniform(a.q_min, a.q_max, size=(20, 6))
    qd, qdd = rng.normal(size=(20, 6)), rng.normal(size=(20, 6))
    np.testing.assert_array_equal(a.rnea(q, qd, qdd), b.rnea(q, qd, qdd))
    np.testing.assert_array_equal(m16ib.Robot.m16ib(payload=0.0).with_payload(p).rnea(q, qd, qdd), a.rnea(q, qd, qdd))
    assert p.mass == 2.0 and p.com.tolist() == CUBE["com"]


def test_its_inertia_acts_only_in_motion(rng):
    p = m16ib.Payload(**CUBE)
    with_i = m16ib.Robot.m16ib(payload=p)
    point = m16ib.Robot.m16ib(payload=m16ib.Payload(2.0, com=CUBE["com"]))
    for _ in range(20):
        q = rng.uniform(with_i.q_min, with_i.q_max)
        z = np.zeros(6)
        np.testing.assert_allclose(with_i.rnea(q, z, z), point.rnea(q, z, z), atol=1e-12)
        # At rest, q̈ alone: the inertia adds J_ωᵀ (R I Rᵀ) J_ω q̈ (angular rows of the Jacobian).
        qdd = rng.normal(size=6)
        jw = with_i.jacobian(q)[:3]
        r = with_i.fk(q)[:3, :3]
        extra = jw.T @ (r @ CUBE["inertia"] @ r.T) @ (jw @ qdd)
        np.testing.assert_allclose(with_i.rnea(q, z, qdd) - point.rnea(q, z, qdd), extra, atol=1e-12)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(mass=-1.0), "mass"),
        (dict(mass=2.0, com=[0, 0]), "com"),
        (dict(mass=2.0, inertia=np.diag([-1.0, 1.0, 1.0])), "payload"),
        (dict(mass=2.0, inertia=[[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]), "payload"),
    ],
)
def test_bad_payloads_are_refused(kwargs, name):
    with pytest.raises(ValueError, match=name):
        m16ib.Payload(**kwargs)
    with pytest.raises(ValueError, match="Payload carries"):
        m16ib.Robot.m16ib(payload=m16ib.Payload(1.0), payload_com=[0, 0, 0.1])
