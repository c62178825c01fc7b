#!/usr/bin/env bash
# Builds the m16ib Python package into .venv and runs its pytest suite.
#
#   scripts/test-python.sh [pytest args...]
#
# Needs only python3 (≥ 3.10, with venv and pip) and cargo: it creates .venv
# if missing, installs maturin, numpy and pytest from PyPI into it, builds and
# installs ./crates/m16ib-py exactly as a user would (`pip install`, release
# build), then runs `pytest tests/python`.
set -euo pipefail
cd "$(dirname "$0")/.."

VENV="${M16IB_VENV:-.venv}"
case "$VENV" in /*) ;; *) VENV="$PWD/$VENV" ;; esac
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
PY="$VENV/bin/python"
export PATH="$VENV/bin:$PATH"  # the build backend runs the venv's maturin
# A target dir of its own: maturin builds pyo3 with PYO3_BUILD_EXTENSION_MODULE set, plain
# cargo without, and sharing target/ would rebuild pyo3 at every switch.
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target/python}"
"$PY" -m pip install --quiet --upgrade pip
"$PY" -m pip install --quiet "maturin>=1.9,<2" numpy pytest
# The reference implementation of TOPP-RA (test-only: tests/python/test_retime.py).
"$PY" -m pip install --quiet "toppra==0.6.10"
# m16ib.distributed's test on a LocalCluster of two worker processes (the `dask` extra;
# about 15 MB of pure-Python wheels).
"$PY" -m pip install --quiet "dask[distributed]==2026.11.0"
# Sweep.to_pandas()'s test (pandas is optional for users: to_pandas() needs it).
"$PY" -m pip install --quiet "pandas==3.1.2"
# Optional reference: M16IB_PINOCCHIO=1 also installs Pinocchio (the `pin` wheel, ~500 MB
# with its dependencies) for the tests that compare against it; they skip without it.
if [ "${M16IB_PINOCCHIO:-0}" = 1 ]; then
    "$PY" -m pip install --quiet "pin==4.1.0"
fi
# --no-build-isolation: build with the maturin just installed instead of fetching it again.
"$PY" -m pip install --quiet --force-reinstall --no-deps --no-build-isolation ./crates/m16ib-py
exec "$PY" -m pytest tests/python "$@"
