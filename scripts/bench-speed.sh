#!/usr/bin/env bash
# The inverse-dynamics speed figures, each with its reference from the same run:
#
#   scripts/bench-speed.sh [--rounds R] [--python]
#
# Per round: `cargo bench --bench speed` in a default release build, then the
# same built with RUSTFLAGS="-C target-cpu=native" (in target/native). Each run
# times Pinocchio's C++ rnea right before and right after criterion
# (benches/speed.rs) and prints the ratios (every round is printed and kept in
# target/bench-speed.log; take the best). Pinocchio's binary is built first by
# scripts/bench-pinocchio.sh when it is missing (about 4 minutes, once).
#
# --python also runs benches/python_rnea.py in .venv (scripts/test-python.sh
# makes it), with the published build of the package installed there first
# (`pip install ./crates/m16ib-py`, the `wheel` profile: the test suite installs
# its quicker `ci` build) and Pinocchio's Python bindings from the bench venv
# (${M16IB_BENCH_VENV:-target/bench-venv}, same Python version needed).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
rounds=1
python=0
while [ $# -gt 0 ]; do
    case "$1" in
        --rounds) rounds="$2"; shift 2 ;;
        --python) python=1; shift ;;
        *) echo "usage: $0 [--rounds R] [--python]" >&2; exit 2 ;;
    esac
done

if [ ! -x target/bench-pinocchio/bench-native ] || [ ! -e target/bench-m16ib.urdf ]; then
    M16IB_BENCH_PREBUILT=0 scripts/bench-pinocchio.sh --runs 1 >/dev/null
fi

log="target/bench-speed.log"
: >"$log"
for r in $(seq "$rounds"); do
    for build in default native; do
        echo "# round $r, $build build; load average $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$log"
        if [ "$build" = native ]; then
            RUSTFLAGS="-C target-cpu=native" CARGO_TARGET_DIR="$ROOT/target/native" \
                cargo bench --bench speed 2>/dev/null | sed -n '/^speed figures/,$p' | tee -a "$log"
        else
            CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}" \
                cargo bench --bench speed 2>/dev/null | sed -n '/^speed figures/,$p' | tee -a "$log"
        fi
    done
done

if [ "$python" = 1 ]; then
    VENV="${M16IB_BENCH_VENV:-target/bench-venv}"
    site=$("$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["platlib"])')
    PATH="$ROOT/.venv/bin:$PATH" .venv/bin/python -m pip install --quiet --force-reinstall --no-deps \
        --no-build-isolation ./crates/m16ib-py
    echo "# Python: benches/python_rnea.py with Pinocchio from $site" | tee -a "$log"
    # The wheel's modules live under cmeel.prefix (a .pth file, which PYTHONPATH skips, points there).
    pyver=$("$VENV/bin/python" -c 'import sys; print(f"python{sys.version_info[0]}.{sys.version_info[1]}")')
    PYTHONPATH="$site/cmeel.prefix/lib/$pyver/site-packages:$site" .venv/bin/python benches/python_rnea.py | tee -a "$log"
fi
echo "# all of it in $log"
