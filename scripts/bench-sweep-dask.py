#!/usr/bin/env python3
"""The Dask path's overhead: m16ib.distributed.sweep on a LocalCluster of two worker
processes (one thread each) against the local m16ib.sweep on the same grid, in one process.

    .venv/bin/python scripts/bench-sweep-dask.py [--repeat 5]

Needs the m16ib wheel and dask[distributed] in the environment (scripts/test-python.sh
installs both). Prints best-of-N wall times and their ratios to the local sweep on two
threads measured in the same run (the machine is shared: only the ratios mean something).
"""

import argparse
import sys
import time

import numpy as np
from dask.distributed import Client, LocalCluster

import m16ib

# The figures are of the published wheel (`pip install ./crates/m16ib-py`, the `wheel`
# profile), not of the test suite's quicker build that scripts/test-python.sh installs.
if m16ib.BUILD_PROFILE != "wheel":
    sys.exit(
        f"m16ib here was built in the {m16ib.BUILD_PROFILE!r} profile; measure the published build: "
        "pip install --force-reinstall --no-deps ./crates/m16ib-py"
    )

GRIDS = {
    "small (410 points)": dict(mass="0:20:0.5", height="0.2,0.4", time="2:10:2"),
    "large (2050 points)": dict(mass="0:20:0.1", height="0.2,0.4", time="2:10:2"),
}


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            m16ib.distributed.sweep(client, mass=2, height=0.2, time=10)  # warm the workers
            for name, grid in GRIDS.items():
                local2, ref = best(lambda grid=grid: m16ib.sweep(**grid, jobs=2), args.repeat)
                local1, _ = best(lambda grid=grid: m16ib.sweep(**grid, jobs=1), args.repeat)
                dask, got = best(lambda grid=grid: m16ib.distributed.sweep(client, **grid), args.repeat)
                for k in ref:
                    np.testing.assert_array_equal(ref[k], got[k])
                n = len(ref["mass"])
                print(
                    f"{name}: local 2 threads {local2 * 1e3:.1f} ms ({local2 / n * 1e3:.3f} ms/point), "
                    f"local 1 thread {local1 * 1e3:.1f} ms ({local1 / local2:.2f}x), "
                    f"Dask LocalCluster 2 processes {dask * 1e3:.1f} ms ({dask / local2:.2f}x the local 2-thread sweep, "
                    f"overhead {(dask - local2) * 1e3:.1f} ms)"
                )


if __name__ == "__main__":
    main()
