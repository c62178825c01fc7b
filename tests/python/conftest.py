import os
import pathlib
import shutil
import subprocess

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


def releases_the_gil(fn, attempts=3):
    """Times fn(), then runs it again in another thread while this thread keeps
    running Python, and asserts that this thread's longest pause is much
    shorter than the call (so the call released the GIL). Returns the threaded
    call's result.

    The call should take about half a second (at least 0.1 s): the machine's scheduler alone can pause a
    thread for tens of milliseconds, so a shorter call cannot tell a held GIL
    from a busy machine. A pause that long is retried (up to `attempts` runs);
    a call that holds the GIL fails every one of them."""
    import threading
    import time

    t0 = time.perf_counter()
    fn()
    duration = time.perf_counter() - t0
    assert duration >= 0.1, f"the call takes {duration:.3f} s; give it more work (about 0.5 s)"
    pauses = []
    for _ in range(attempts):
        done = []
        worker = threading.Thread(target=lambda: done.append(fn()))
        # The clock starts before start(): a worker that takes the GIL at once and
        # keeps it stalls this thread inside start() already.
        last, pause = time.perf_counter(), 0.0
        worker.start()
        while worker.is_alive():
            now = time.perf_counter()
            pause, last = max(pause, now - last), now
        worker.join()
        if pause < 0.5 * duration:
            return done[0]
        pauses.append(pause)
    raise AssertionError(f"this thread paused {pauses} s beside a {duration:.3f} s call")


REPO = pathlib.Path(__file__).resolve().parents[2]


def run_cli(*args):
    """Runs the `m16ib` CLI ($M16IB_CLI, or through cargo) and returns the finished process."""
    cli = os.environ.get("M16IB_CLI")
    cmd = [cli] if cli else ["cargo", "run", "--release", "-q", "-p", "m16ib-cli", "--"]
    if not cli and shutil.which("cargo") is None:
        pytest.skip("no cargo to run the CLI")
    run = subprocess.run(cmd + [str(a) for a in args], cwd=REPO, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return run


def shared_testdata(name):
    """../shared/testdata/NAME beside the repository, or a skip when it is absent."""
    path = REPO.parent / "shared" / "testdata" / name
    if not path.exists():
        pytest.skip(f"{path} is absent (a user's clone has no ../shared)")
    return path
