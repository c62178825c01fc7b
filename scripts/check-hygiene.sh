#!/usr/bin/env bash
# The house rules, as CI enforces them (.ci/run runs this before ./test.sh):
# the Markdown files' relative links, formatting, clippy with every warning an error (the lints of [workspace.lints]
# in Cargo.toml included), and documentation without broken links. Clippy and
# rustdoc run in the tests' `ci` profile and target/, so that they share the
# dependencies' compiled metadata.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/phase.sh
phase "links" python3 scripts/check-links.py
phase "fmt" cargo fmt --all --check
phase "clippy" cargo clippy --workspace --all-targets --profile ci --quiet -- -D warnings
phase "rustdoc" env RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --document-private-items --profile ci --quiet
echo "hygiene: links, fmt, clippy and doc clean"
