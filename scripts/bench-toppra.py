"""Reference speed of toppra (Pham & Pham's TOPP-RA package) on the problem of the
criterion bench "retime (TOPP-RA, 1000-interval grid, ...)": the report's lift path
(natural cubic spline at chord-length knots), speed, acceleration and torque limits,
1000 grid intervals, seidel solver; torques from m16ib's rnea (as toppra's inverse
dynamics callback). After W warm-up calls of each, prints the best and the median
of R runs of m16ib.retime and of toppra, back to back and alternating, and the ratios.

    .venv/bin/python scripts/bench-toppra.py [--runs R] [--warmup W]

(in the .venv of scripts/test-python.sh, with the published build installed there:
.venv/bin/pip install --force-reinstall --no-deps --no-build-isolation ./crates/m16ib-py)
"""

import argparse
import os
import pathlib
import sys
import time

# One core each, as the figure is stated: OpenBLAS's worker threads (numpy's,
# which toppra calls) otherwise spin on the second vCPU after each call, and on this
# two-vCPU machine they took time from whichever call ran next.
for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests" / "python"))
import test_retime as T  # noqa: E402

import m16ib  # noqa: E402

# The figures are of the published wheel (`pip install ./crates/m16ib-py`, the `wheel`
# profile), not of the test suite's quicker build that scripts/test-python.sh installs.
if m16ib.BUILD_PROFILE != "wheel":
    sys.exit(
        f"m16ib here was built in the {m16ib.BUILD_PROFILE!r} profile; measure the published build: "
        "pip install --force-reinstall --no-deps ./crates/m16ib-py"
    )

ap = argparse.ArgumentParser()
ap.add_argument("--runs", type=int, default=15)
ap.add_argument("--warmup", type=int, default=3)
args = ap.parse_args()
robot, plan = m16ib.Robot(), m16ib.lift()
q = np.asarray(plan.q)
ours_f = lambda: m16ib.retime(plan, limits=T.LIMITS, grid=1000)  # noqa: E731
ref_f = lambda: T.toppra_duration(robot, q, T.LIMITS, 1000)  # noqa: E731


def timed(f):
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


# A process's first calls pay for page faults and cold caches (m16ib's first call here
# took about twice its later ones), so each side is warmed up first, as criterion does.
# Then two ways: back to back (R calls of one, then R of the other, each call after its
# own: what criterion measures), and alternating (each call after one of the other's,
# whose Python and numpy leave the caches and branch predictors cold for the next).
for _ in range(args.warmup):
    ours_f()
    ref_f()


def report(how, ours, ref):
    o, r = min(ours), min(ref)
    mo, mr = np.median(ours), np.median(ref)
    print(
        f"{how}, best of {args.runs}: m16ib.retime {o * 1e3:.3f} ms, toppra {r * 1e3:.3f} ms: {r / o:.1f}x; "
        f"medians {mo * 1e3:.3f} ms and {mr * 1e3:.3f} ms: {mr / mo:.1f}x"
    )


ours = [timed(ours_f) for _ in range(args.runs)]
ref = [timed(ref_f) for _ in range(args.runs)]
report("back to back", ours, ref)
ours, ref = [], []
for _ in range(args.runs):
    ours.append(timed(ours_f))
    ref.append(timed(ref_f))
report("alternating", ours, ref)
