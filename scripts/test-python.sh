#!/usr/bin/env bash
# Builds the m16ib Python package into .venv and runs its pytest suite.
#
#   scripts/test-python.sh [pytest args...]
#   scripts/test-python.sh --setup-only   only the environment (./test.sh runs it
#                                         beside the Rust build)
#
# Needs only python3 (≥ 3.10, with venv and pip) and cargo: it creates .venv if
# missing, installs maturin, numpy, pytest and the test-only references from PyPI
# into it, installs ./crates/m16ib-py with pip as a user would, but built in the
# `ci` profile in target/ (the crates the Rust tests compiled are reused, not
# built again), and runs `pytest tests/python` with the `m16ib` binary of the same
# build (target/ci/m16ib) for the tests that run the command.
#
# The published wheel (`pip install ./crates/m16ib-py` without this script) is
# built in the `wheel` profile instead; the speed figures are of that build.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/phase.sh

VENV="${M16IB_VENV:-.venv}"
case "$VENV" in /*) ;; *) VENV="$PWD/$VENV" ;; esac
PY="$VENV/bin/python"
export PATH="$VENV/bin:$PATH" # the build backend runs the venv's maturin
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"

setup() {
    if [ ! -x "$PY" ]; then
        python3 -m venv "$VENV"
    fi
    "$PY" -m pip install --quiet --upgrade pip
    # maturin, numpy, pytest; toppra: the reference implementation of TOPP-RA
    # (tests/python/test_retime.py); dask[distributed]: m16ib.distributed's test on a
    # LocalCluster of two worker processes (the `dask` extra, ~15 MB of pure-Python
    # wheels); pandas: Sweep.to_pandas()'s test (optional for users); ruff: the lint
    # of every Python file (ruff.toml); mypy: its stubtest checks the type stubs
    # (_m16ib.pyi) against the built extension; rosbags (the pure-Python rosbag2 library) and
    # mcap-ros2-support (the MCAP project's ROS 2 decoder): the ROS 2 bags' round trips
    # (tests/python/test_ros2.py).
    "$PY" -m pip install --quiet "maturin>=1.9,<2" numpy pytest "toppra==0.6.10" \
        "dask[distributed]==2026.11.0" "pandas==3.1.2" "ruff==0.17.8" "mypy==2.5.0" \
        "rosbags==0.11.9" "mcap-ros2-support==0.6.0"
    # Optional reference: M16IB_PINOCCHIO=1 also installs Pinocchio (the `pin` wheel, ~500 MB
    # with its dependencies) for the tests that compare against it; they skip without it.
    if [ "${M16IB_PINOCCHIO:-0}" = 1 ]; then
        "$PY" -m pip install --quiet "pin==4.1.0"
    fi
}

wheel() {
    # The `m16ib` binary the CLI tests run: the Rust tests' own (a no-op after them).
    cargo test --workspace --profile ci --no-run --quiet
    # --no-build-isolation: build with the maturin just installed instead of fetching it
    # again; MATURIN_PEP517_ARGS: the `ci` profile instead of pyproject.toml's `wheel`.
    MATURIN_PEP517_ARGS="--profile ci" "$PY" -m pip install --quiet --force-reinstall --no-deps \
        --no-build-isolation ./crates/m16ib-py
}

if [ "${1:-}" = --setup-only ]; then
    phase "Python set-up" setup
    exit
fi
# M16IB_PYTHON_SET_UP=1: the environment is ready (./test.sh set it up beside the Rust build).
if [ "${M16IB_PYTHON_SET_UP:-0}" != 1 ]; then
    phase "Python set-up" setup
fi
phase "Python lint" "$VENV/bin/ruff" check --quiet .
phase "Python wheel" wheel
phase "stubtest" "$PY" -m mypy.stubtest m16ib --concise --mypy-config-file crates/m16ib-py/pyproject.toml
export M16IB_CLI="$CARGO_TARGET_DIR/ci/m16ib" M16IB_EXPECT_BUILD_PROFILE=ci
phase "pytest" "$PY" -m pytest tests/python "$@"
