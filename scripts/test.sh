#!/usr/bin/env bash
# Every test of the project: formatting, lints, the library's and the CLI's tests.
# Tests that need the large shared meshes read them from $PHONG_MESHES or a shared/meshes folder
# above the checkout, and print "skipped" when they are absent.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test --workspace --locked
# The viewer in headless Chromium (installs chromium and the npm packages when missing).
bash scripts/browser_test.sh
