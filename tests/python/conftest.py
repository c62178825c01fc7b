import os
import pathlib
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


def releases_the_gil(make, n, attempts=3):
    """make(n) returns a call over n items (states, poses, substeps). The call is sized
    first: n doubles from the given value until one call takes at least 0.2 s, since the
    machine's scheduler alone can pause a thread for tens of milliseconds and a shorter
    call cannot tell a held GIL from a busy machine (a fixed size is too short on a fast
    machine and needlessly long on a slow one). Then the call runs in another thread
    while this thread keeps running Python, and this asserts that this thread's longest
    pause is much shorter than the call (so the call released the GIL). A pause that long
    is retried (up to `attempts` runs); a call that holds the GIL fails every one of
    them. Returns the threaded call's result."""
    import threading
    import time

    for _ in range(12):
        fn = make(n)
        t0 = time.perf_counter()
        fn()
        duration = time.perf_counter() - t0
        if duration >= 0.2:
            break
        n *= 2
    else:
        raise AssertionError(f"a call of size {n // 2} still took only {duration:.3f} s")
    pauses = []
    for _ in range(attempts):
        done = []
        worker = threading.Thread(target=lambda done=done: done.append(fn()))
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


def run_cli(*args, check=True):
    """Runs the `m16ib` binary and returns the finished process: $M16IB_CLI, else the one
    the test build made (target/ci/m16ib, built by ./test.sh and scripts/test-python.sh).
    With check (the default) the run must succeed."""
    cli = pathlib.Path(os.environ.get("M16IB_CLI") or REPO / "target" / "ci" / "m16ib")
    if not cli.is_file():
        pytest.skip(f"no m16ib binary at {cli}: run scripts/test-python.sh, or set M16IB_CLI")
    run = subprocess.run([str(cli)] + [str(a) for a in args], cwd=REPO, capture_output=True, text=True)
    if check:
        assert run.returncode == 0, run.stderr
    return run


def shared_testdata(name):
    """../shared/testdata/NAME beside the repository, or a skip when it is absent."""
    path = REPO.parent / "shared" / "testdata" / name
    if not path.exists():
        pytest.skip(f"{path} is absent (a user's clone has no ../shared)")
    return path
