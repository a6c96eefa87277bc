#!/usr/bin/env bash
# Every test of the project: formatting, lints, the import-cycle check, the library's and the
# CLI's tests, the tests that need the large shared meshes (where they are found), the
# comparison with Mesa's llvmpipe, and the viewer in headless Chromium.
set -euo pipefail
cd "$(dirname "$0")/.."
# The packages of the later steps download and install beside the Rust build.
mkdir -p target
tools_log=target/install-test-tools.log
bash scripts/install_test_tools.sh >"$tools_log" 2>&1 &
tools=$!
trap 'kill "$tools" 2>/dev/null || true' EXIT
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --locked -- -D warnings
python3 scripts/check_cycles.py
cargo test --workspace --locked
# The binary that test built (for the CLI's tests) is what the later steps run: a `cargo build
# -p phong-cli` of its own would select other packages' features (pyo3's, NumPy's) and so
# rebuild the library and the CLI for nothing.
export PHONG_BIN="$PWD/target/debug/phong"
# The tests marked #[ignore = "needs the shared meshes"] run wherever the meshes are found
# ($PHONG_MESHES, or shared/meshes above the checkout).
# How many tests are marked as needing the meshes (the other ignored ones are only slow).
count=$(grep -rl --include='*.rs' 'ignore = "needs the shared meshes"' crates | xargs grep -c 'ignore = "needs the shared meshes"' | awk -F: '{n += $2} END {print n + 0}')
if meshes=$(cargo run -q --locked -p phong-testdata 2>/dev/null); then
  log=$(mktemp)
  cargo test --workspace --locked -- --ignored 2>&1 | tee "$log"
  ran=$(awk '/^test result:/ {n += $4} END {print n + 0}' "$log")
  rm -f "$log"
  echo "shared meshes found at $meshes: ran the $ran ignored tests ($count need the meshes, the others are slow ones)"
  # docs/spec.md is the shared folder's SPEC.md, kept in step.
  spec="$(dirname "$meshes")/SPEC.md"
  if [ -f "$spec" ] && ! cmp -s "$spec" docs/spec.md; then
    echo "docs/spec.md differs from $spec: copy the shared contract into the repository" >&2
    exit 1
  fi
else
  echo "shared meshes not found (set PHONG_MESHES): the $count tests that need them were not run"
fi
if ! wait "$tools"; then
  cat "$tools_log" >&2
  echo "installing the test tools failed (scripts/install_test_tools.sh, log above)" >&2
  exit 1
fi
# The Python package: API, errors, same bytes as the CLI, batches on a local Ray cluster.
bash scripts/python_test.sh
# Multisampling against Mesa's llvmpipe (installs Mesa's EGL and a venv when missing).
bash tests/llvmpipe/run.sh
# The viewer in headless Chromium (installs chromium and the npm packages when missing).
bash scripts/browser_test.sh
