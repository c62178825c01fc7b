#!/usr/bin/env bash
# Runs every test of the project: the Rust workspace (unit, integration, doc and
# CLI tests), then the Python bindings' pytest suite. Both build in the `ci`
# profile (Cargo.toml: optimised, parallel code generation, incremental) into
# target/, and the Python package's build reuses the Rust tests' compiled crates.
#
#   ./test.sh               everything
#   ./test.sh rust | python one half
set -euo pipefail
cd "$(dirname "$0")"
source scripts/phase.sh
part=${1:-all}
case "$part" in all | rust | python) ;; *) echo "usage: $0 [rust|python]" >&2; exit 2 ;; esac
if [ "$part" = all ]; then
    # The Python environment (pip's downloads: network, not CPU) is set up beside the
    # Rust build; the Python half waits for it.
    scripts/test-python.sh --setup-only &
    setup=$!
    trap 'kill "$setup" 2>/dev/null || true' EXIT
fi
if [ "$part" != python ]; then
    phase "Rust build" cargo test --workspace --profile ci --no-run --quiet
    phase "Rust tests" cargo test --workspace --profile ci --quiet
fi
if [ "$part" = all ]; then
    wait "$setup"
    trap - EXIT
    M16IB_PYTHON_SET_UP=1 scripts/test-python.sh -q
elif [ "$part" = python ]; then
    scripts/test-python.sh -q
fi
