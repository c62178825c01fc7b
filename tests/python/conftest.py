import numpy as np
import pytest

import m16ib


@pytest.fixture(scope="session")
def robot():
    return m16ib.Robot.m16ib(payload=2.0)


@pytest.fixture(scope="session")
def traj():
    """The report's lift with every default."""
    return m16ib.lift()


@pytest.fixture
def rng():
    return np.random.default_rng(20240516)


def random_states(rng, robot, n):
    """n joint vectors uniformly inside the joint ranges (rad)."""
    return rng.uniform(robot.q_min, robot.q_max, size=(n, 6))
