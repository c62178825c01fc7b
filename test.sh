#!/usr/bin/env bash
# Runs every test of the project: the Rust workspace (unit, integration, doc
# and CLI tests) in release mode, then the Python bindings' pytest suite
# (built into .venv first).
set -euo pipefail
cd "$(dirname "$0")"
cargo test --workspace --release
scripts/test-python.sh -q
