"""Hostile input through Python: exceptions, never a segfault, an
abort, a NaN or a loop that Ctrl-C cannot stop."""

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import m16ib


def test_a_deeply_nested_urdf_raises_instead_of_crashing(tmp_path):
    # 20 000 levels segfaulted the interpreter (stack overflow in urdf-rs).
    p = tmp_path / "deep.urdf"
    p.write_text('<robot name="r">' + "<a>" * 20000 + "</a>" * 20000 + "</robot>")
    with pytest.raises(ValueError, match="nested deeper than 256"):
        m16ib.Robot.from_urdf(str(p))


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero here")
def test_an_endless_urdf_device_is_refused_before_it_is_read():
    with pytest.raises(OSError, match="not a regular file"):
        m16ib.Robot.from_urdf("/dev/zero")


def test_an_overflowing_mass_raises_naming_it():
    with pytest.raises(ValueError, match="mass"):
        m16ib.lift(mass=1e308)
    with pytest.raises(ValueError, match="payload"):
        m16ib.Robot.m16ib(payload=1e308)


def test_a_job_too_big_for_memory_raises_naming_dt():
    start = time.monotonic()
    with pytest.raises(ValueError, match=r"dt = 1e-6.*10000001 samples"):
        m16ib.lift(dt=1e-6)
    assert time.monotonic() - start < 5.0  # refused before anything is computed


def test_memory_the_system_refuses_is_a_memory_error():
    # Under an address-space limit a job within m16ib's own bound (3 million
    # samples, about 0.6 GB) cannot get its memory: MemoryError, and the
    # interpreter lives on.
    script = textwrap.dedent(
        """
        import resource, m16ib
        with open("/proc/self/statm") as f:
            used = int(f.read().split()[0]) * resource.getpagesize()
        resource.setrlimit(resource.RLIMIT_AS, (used + (300 << 20), resource.RLIM_INFINITY))
        try:
            m16ib.lift(dt=10 / 3_000_000)
        except MemoryError as e:
            print("MemoryError:", e)
        """
    )
    if not os.path.exists("/proc/self/statm"):
        pytest.skip("no /proc/self/statm here")
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("MemoryError: out of memory"), r.stdout + r.stderr


def test_a_payload_inertia_that_is_not_positive_semi_definite_raises():
    with pytest.raises(ValueError, match="positive semi-definite"):
        m16ib.Robot.m16ib(payload=2.0, payload_inertia=-np.eye(3))
    with pytest.raises(ValueError, match="positive semi-definite"):
        m16ib.Robot.m16ib(payload=2.0, payload_inertia=np.diag([1.0, 1.0, -0.1]))
    m16ib.Robot.m16ib(payload=2.0, payload_inertia=np.diag([0.1, 0.1, 0.0]))


@pytest.mark.skipif(not hasattr(signal, "SIGINT") or os.name != "posix", reason="needs POSIX signals")
def test_an_unreachable_ik_can_be_interrupted(robot):
    """Ctrl-C stops an IK that cannot converge. The key is pressed again every
    0.2 s until the call gives up, as a user would: a press that lands before the
    loop starts (while the arguments are read, on a slow machine) is taken by
    the interpreter there, and a single press timed at 0.3 s once went unseen in
    CI. Uninterrupted, the call would run about 20 s and fail without a
    KeyboardInterrupt; a handler of this test's own ignores presses after it."""
    far = np.eye(4)
    far[0, 3] = 10.0  # 10 m away: never converges
    armed = threading.Event()
    armed.set()

    def handler(signum, frame):
        if armed.is_set():
            raise KeyboardInterrupt

    stop = threading.Event()

    def press():
        while not stop.wait(0.2):
            os.kill(os.getpid(), signal.SIGINT)

    presser = threading.Thread(target=press, daemon=True)
    previous = signal.signal(signal.SIGINT, handler)
    start = time.monotonic()
    try:
        presser.start()
        with pytest.raises(KeyboardInterrupt):
            robot.ik(far, np.full(6, 0.1), max_iterations=3 * 10**7)
    finally:
        armed.clear()
        stop.set()
        presser.join()
        for _ in range(1000):  # let a press still pending reach the disarmed handler
            pass
        signal.signal(signal.SIGINT, previous)
    assert time.monotonic() - start < 10.0
