"""Speed of m16ib.Robot.rnea from Python.

    .venv/bin/python benches/python_rnea.py [--states N] [--calls M]

Measures (best of several repeats):
  * rnea over N = 1,000,000 states in one call, in ns per state;
  * the same over 10,000 states in one call, to set beside the Rust batch's
    per-state time of the same run of scripts/bench-speed.sh (criterion's
    `speed/rnea_batch_10k_2_thread`: both use both cores);
  * the per-call time for one state ((6,) arrays), in ns per call;
  * the same per-call time of Pinocchio's `pinocchio.rnea` on the same arm,
    when `pinocchio` is importable (pip install pin, in a throwaway venv: it is
    no dependency of this project), with the largest torque difference as a
    cross-check of the two implementations.
"""

import argparse
import os
import platform
import sys
import time
import timeit

import numpy as np

import m16ib

# The figures are of the published wheel (`pip install ./crates/m16ib-py`, the `wheel`
# profile), not of the test suite's quicker build that scripts/test-python.sh installs.
if m16ib.BUILD_PROFILE != "wheel":
    sys.exit(
        f"m16ib here was built in the {m16ib.BUILD_PROFILE!r} profile; measure the published build: "
        "pip install --force-reinstall --no-deps ./crates/m16ib-py"
    )


def best_ns(stmt, number, repeat=7, timer=time.perf_counter):
    """Best time of one call of `stmt` (ns), over `repeat` runs of `number` calls."""
    return min(timeit.repeat(stmt, number=number, repeat=repeat, timer=timer)) / number * 1e9


def cpu_ns(stmt, number, repeat=7):
    """As best_ns, in CPU time of this process (all its threads): robust to other
    processes sharing the cores, where wall time is not."""
    return best_ns(stmt, number, repeat, timer=time.process_time)


def pinocchio_model(pin, robot):
    """The M-16iB as a Pinocchio model: revolute z joints at the DH frames F_1 … F_6,
    link i's inertia (given in F_{i+1}) moved into joint i's frame, the block at O_7."""
    masses = [39.0, 27.0, 25.0, 15.0, 2.5, 0.5]
    rho = [[0.07, -0.26, 0], [0.35, 0, 0], [0.05, 0, 0.02], [0, -0.35, 0], [0, 0, 0], [0, 0, 0.05]]
    inertia = [[3.1, 3.0, 3.0], [0.3, 2.9, 3.0], [1.1, 1.1, 1.1], [3.0, 0.3, 3.0], [0.8, 0.8, 0.1], [0.2, 0.2, 0.1]]

    def member(a, b, alpha):  # Tz(b)·Tx(a)·Rx(α): F_{i+1} in joint i's frame at θ_i = 0
        c, s = np.cos(alpha), np.sin(alpha)
        return pin.SE3(np.array([[1, 0, 0], [0, c, -s], [0, s, c]]), np.array([a, 0, b]))

    model = pin.Model()
    parent, placement = 0, pin.SE3.Identity()
    for i, (a, b, alpha) in enumerate(robot.dh):
        joint = model.addJoint(parent, pin.JointModelRZ(), placement, f"joint{i + 1}")
        m = member(a, b, alpha)
        r = m.rotation
        body = pin.Inertia(masses[i], r @ np.array(rho[i]), r @ np.diag(inertia[i]) @ r.T)
        model.appendBodyToJoint(joint, body, pin.SE3.Identity())
        parent, placement = joint, m
    block = pin.Inertia(robot.payload, placement.translation, np.zeros((3, 3)))
    model.appendBodyToJoint(parent, block, pin.SE3.Identity())
    return model


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--states", type=int, default=1_000_000)
    ap.add_argument("--calls", type=int, default=200_000)
    args = ap.parse_args()

    print(f"m16ib {m16ib.__version__}, numpy {np.__version__}, Python {platform.python_version()}")
    print(f"machine: {platform.machine()}, {os.cpu_count()} logical CPUs (a batch uses them all), "
          f"load average {os.getloadavg()[0]:.2f} (wall times need an idle machine)")

    robot = m16ib.Robot.m16ib(payload=2.0)
    rng = np.random.default_rng(1)
    n = args.states
    q = rng.uniform(robot.q_min, robot.q_max, size=(n, 6))
    qd = rng.uniform(-robot.qd_max, robot.qd_max, size=(n, 6))
    qdd = rng.normal(scale=5.0, size=(n, 6))

    robot.rnea(q, qd, qdd)  # warm up the thread pool and the pages
    batch = best_ns(lambda: robot.rnea(q, qd, qdd), number=1) / n
    batch_cpu = cpu_ns(lambda: robot.rnea(q, qd, qdd), number=1) / n
    print(f"rnea, {n} states in one call: {batch:8.1f} ns/state wall, {batch_cpu:8.1f} ns/state CPU (all threads)")
    m = min(n, 10_000)
    q5, qd5, qdd5 = q[:m].copy(), qd[:m].copy(), qdd[:m].copy()
    batch5 = best_ns(lambda: robot.rnea(q5, qd5, qdd5), number=5, repeat=20) / m
    print(f"rnea, {m} states in one call: {batch5:8.1f} ns/state wall")

    q1, qd1, qdd1 = q[0].copy(), qd[0].copy(), qdd[0].copy()
    single = best_ns(lambda: robot.rnea(q1, qd1, qdd1), number=args.calls)
    single_cpu = cpu_ns(lambda: robot.rnea(q1, qd1, qdd1), number=args.calls)
    print(f"rnea, one state per call:     {single:8.1f} ns/call wall,  {single_cpu:8.1f} ns/call CPU")
    fk = cpu_ns(lambda: robot.fk(q1), number=args.calls)
    print(f"fk, one state per call:       {fk:8.1f} ns/call CPU")

    try:
        import pinocchio as pin
    except ImportError:
        print("pinocchio: not importable here (pip install pin in a throwaway venv to compare)")
        return
    model = pinocchio_model(pin, robot)
    data = model.createData()
    pin_single = best_ns(lambda: pin.rnea(model, data, q1, qd1, qdd1), number=args.calls)
    pin_cpu = cpu_ns(lambda: pin.rnea(model, data, q1, qd1, qdd1), number=args.calls)
    print(f"pinocchio {pin.__version__} rnea, one state per call: {pin_single:8.1f} ns/call wall, {pin_cpu:8.1f} ns/call CPU")
    print(f"ratio: m16ib rnea one call {pin_single / single:.2f}x faster than pinocchio.rnea (wall), {pin_cpu / single_cpu:.2f}x (CPU)")
    k = min(n, 10_000)
    diff = max(np.abs(pin.rnea(model, data, q[j], qd[j], qdd[j]) - robot.rnea(q[j], qd[j], qdd[j])).max()
               for j in range(k))
    print(f"largest |tau_pinocchio - tau_m16ib| over {k} states: {diff:.3e} N·m")


if __name__ == "__main__":
    main()
