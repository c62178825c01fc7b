#!/usr/bin/env bash
# Runs every test of the project: the Rust workspace (unit, integration, doc
# and CLI tests) in release mode.
set -euo pipefail
cd "$(dirname "$0")"
cargo test --workspace --release
