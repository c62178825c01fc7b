#!/usr/bin/env bash
# Reference speed of Pinocchio's C++ dynamics on the M-16iB (the same URDF as m16ib
# exports), per call, for the ratios of docs/benchmarks.md.
#
#   scripts/bench-pinocchio.sh [--states N] [--runs R]
#
# Needs python3 (with venv and pip), g++ and cargo. It
#   1. creates the venv ${M16IB_BENCH_VENV:-target/bench-venv} if missing and
#      installs into it from PyPI the Pinocchio wheel `pin` (pinned below) and the
#      two header-only packages the wheel's C++ headers need but do not pull in
#      (Eigen, urdfdom_headers: both are only "build" extras of its dependencies);
#   2. builds target/release/m16ib if missing and writes the arm with a 2 kg
#      payload: `m16ib urdf --mass 2 -o target/bench-m16ib.urdf`;
#   3. compiles benches/pinocchio/bench.cpp against the wheel's headers and
#      libraries (g++ -O3 -march=native -DNDEBUG, flags below) twice: with the
#      algorithms compiled from the headers (lines `pinocchio NAME NS`) and with
#      the wheel's precompiled ones (lines `pinocchio-prebuilt NAME NS`). A binary
#      is rebuilt only when bench.cpp, the flags, g++ or the wheel change (the
#      first build takes about 4 minutes on 2 vCPUs; later runs take seconds);
#   4. runs both: per call ns of rnea, crba, aba, nonLinearEffects and
#      computeGeneralizedGravity, best of R passes over N states.
#
# Environment: M16IB_BENCH_VENV (venv path), M16IB_BENCH_PREBUILT=0 (skip the
# prebuilt variant), M16IB_BENCH_PYTHON=1 (also time the Python bindings). If the
# wheel lacks a header or library the C++ build needs, the script names what it
# looked for and times the Python bindings instead, labelled as such.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"

PIN_VERSION=4.1.0             # `pip index versions pin`: 4.1.0 was the newest, 2026-12-15
EIGEN_VERSION=3.4.1           # cmeel-eigen: what eigenpy's build extra asks for (>= 3.4.1)
URDFDOM_HEADERS_VERSION=3.0.0 # cmeel-urdfdom-headers: the wheel was built with 3.0.0

VENV="${M16IB_BENCH_VENV:-target/bench-venv}"
case "$VENV" in /*) ;; *) VENV="$ROOT/$VENV" ;; esac
PY="$VENV/bin/python"
OUT="$ROOT/target/bench-pinocchio"
URDF="$ROOT/target/bench-m16ib.urdf"
mkdir -p "$OUT"

# 1. The venv and the wheel.
if [ ! -x "$PY" ]; then
    python3 -m venv "$VENV"
fi
want="pin==$PIN_VERSION cmeel-eigen==$EIGEN_VERSION cmeel-urdfdom-headers==$URDFDOM_HEADERS_VERSION"
have=$("$PY" - <<'EOF' 2>/dev/null || true
from importlib.metadata import version, PackageNotFoundError
out = []
for name in ("pin", "cmeel-eigen", "cmeel-urdfdom-headers"):
    try:
        out.append(f"{name}=={version(name)}")
    except PackageNotFoundError:
        out.append(f"{name}==none")
print(" ".join(out))
EOF
)
if [ "$have" != "$want" ]; then
    echo "installing $want into $VENV" >&2
    "$PY" -m pip install --quiet --disable-pip-version-check $want
fi
SITE=$("$PY" -c 'import sysconfig; print(sysconfig.get_paths()["platlib"])')
PREFIX="$SITE/cmeel.prefix"

# 2. The robot.
if [ ! -x target/release/m16ib ]; then
    cargo build --release -p m16ib-cli
fi
target/release/m16ib urdf --mass 2 -o "$URDF" >&2

# The machine at the time of measuring, so that a reader can judge the figures.
machine() {
    local cpu family model
    cpu=$(grep -m1 '^model name' /proc/cpuinfo | sed 's/.*: //')
    family=$(grep -m1 '^cpu family' /proc/cpuinfo | sed 's/.*: //')
    model=$(grep -m1 '^model[[:space:]]*:' /proc/cpuinfo | sed 's/.*: //')
    echo "# $(date -u '+%Y-%m-%d %H:%M UTC'); $cpu (family $family model $model), $(nproc) vCPUs; load average $(cut -d' ' -f1-3 /proc/loadavg)"
}

python_level() {
    # Pinocchio's Python bindings, per call on one state: best of 5 timeit runs.
    "$PY" - "$URDF" <<'EOF'
import sys, timeit
import numpy as np
import pinocchio as pin

model = pin.buildModelFromUrdf(sys.argv[1])
data = model.createData()
rng = np.random.default_rng(20240616)
q = rng.uniform(-np.pi, np.pi, model.nq)
v = rng.uniform(-2, 2, model.nv)
a = rng.uniform(-5, 5, model.nv)
tau = rng.uniform(-5, 5, model.nv)
print(f"# Python level: pinocchio {pin.__version__} bindings, one state (numpy seed 20240616), timeit best of 5")
calls = {
    "rnea": lambda: pin.rnea(model, data, q, v, a),
    "crba": lambda: pin.crba(model, data, q),
    "aba": lambda: pin.aba(model, data, q, v, tau),
    "nonLinearEffects": lambda: pin.nonLinearEffects(model, data, q, v),
    "computeGeneralizedGravity": lambda: pin.computeGeneralizedGravity(model, data, q),
}
for name, f in calls.items():
    n = 20000
    best = min(timeit.repeat(f, number=n, repeat=5)) / n
    print(f"pinocchio-python {name} {best * 1e9:.1f}")
print("# gravity torques at q = 0 (N m):", " ".join(f"{x:.12g}" for x in pin.computeGeneralizedGravity(model, data, np.zeros(model.nq))))
EOF
}

# 3. What the C++ build needs from the wheel.
missing=()
for f in include/pinocchio/config.hpp include/pinocchio/parsers/urdf.hpp \
         include/pinocchio/algorithm/rnea.hpp include/eigen3/Eigen/Core \
         include/urdfdom_headers/urdf_model/model.h include/boost/variant.hpp \
         lib/libpinocchio_default.so lib/libpinocchio_parsers.so; do
    [ -e "$PREFIX/$f" ] || missing+=("$PREFIX/$f")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "# C++ build impossible: missing ${missing[*]}" >&2
    echo "# falling back to Python-level timings (not comparable with C++ figures)"
    machine
    python_level
    exit 0
fi

# -isystem: the headers' own warnings (GCC 12 false positives in Eigen) stay quiet.
# EIGEN_MAX_ALIGN_BYTES=16 and EIGEN_MALLOC_ALREADY_ALIGNED=1: the wheel is built
# for generic x86-64 (16-byte alignment, plain malloc); with -march=native Eigen
# would otherwise use 64-byte blocks of its own and free the library's as such.
# The BOOST_ and PINOCCHIO_URDFDOM_ defines are those of the wheel's CMake
# targets (lib/cmake/pinocchio/pinocchioTargets.cmake).
CXXFLAGS=(-std=c++17 -O3 -march=native -DNDEBUG -Wall -Wextra
    -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MALLOC_ALREADY_ALIGNED=1
    -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12
    -DPINOCCHIO_WITH_URDFDOM -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3
    -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0
    -isystem "$PREFIX/include" -isystem "$PREFIX/include/eigen3"
    -isystem "$PREFIX/include/urdfdom_headers")
LDFLAGS=(-L"$PREFIX/lib" -Wl,-rpath,"$PREFIX/lib" -lpinocchio_parsers -lpinocchio_default)

variants=(native)
[ "${M16IB_BENCH_PREBUILT:-1}" = 0 ] || variants+=(prebuilt)
pids=()
for variant in "${variants[@]}"; do
    extra=()
    [ "$variant" = prebuilt ] && extra=(-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION)
    key=$( { cat benches/pinocchio/bench.cpp; echo "${CXXFLAGS[*]} ${extra[*]} ${LDFLAGS[*]}";
             g++ --version; echo "$want"; } | sha256sum | cut -d' ' -f1)
    bin="$OUT/bench-$variant"
    if [ -x "$bin" ] && [ "$(cat "$bin.key" 2>/dev/null)" = "$key" ]; then
        continue
    fi
    echo "compiling $bin (a few minutes)" >&2
    rm -f "$bin" "$bin.key"
    ( g++ "${CXXFLAGS[@]}" "${extra[@]}" benches/pinocchio/bench.cpp -o "$bin" "${LDFLAGS[@]}" \
        >"$bin.log" 2>&1 && echo "$key" >"$bin.key" ) &
    pids+=($!)
done
failed=0
for pid in "${pids[@]}"; do wait "$pid" || failed=1; done
if [ "$failed" = 1 ]; then
    for variant in "${variants[@]}"; do
        [ -e "$OUT/bench-$variant.key" ] || { echo "g++ failed, $OUT/bench-$variant.log:" >&2; tail -n 40 "$OUT/bench-$variant.log" >&2; }
    done
    exit 1
fi

# 4. Run.
machine
echo "# g++ $(g++ -dumpfullversion) ${CXXFLAGS[*]:0:4} (+ the Eigen, Boost and urdfdom defines in the script)"
for variant in "${variants[@]}"; do
    "$OUT/bench-$variant" "$URDF" "$@"
done
if [ "${M16IB_BENCH_PYTHON:-0}" = 1 ]; then
    python_level
fi
