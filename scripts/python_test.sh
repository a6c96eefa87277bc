#!/usr/bin/env bash
# The Python package's tests (crates/phong-py, issue 20): a venv with what
# crates/phong-py/requirements-test.txt names (maturin, NumPy, pytest, trimesh, Ray; from
# PyPI), the package built into it by `maturin develop` (the dev profile), the `phong` binary
# that the same-bytes tests compare against ($PHONG_BIN, built when unset), then pytest: the
# API, the errors, the bytes, and the batch engines on a real local Ray cluster. The venv is
# kept in target/python-venv between runs.
set -euo pipefail
cd "$(dirname "$0")/.."
venv="$PWD/target/python-venv"
bash scripts/install_test_tools.sh python
after_workspace_build=${PHONG_BIN:+yes}
if [ -z "${PHONG_BIN:-}" ]; then
  cargo build -q --locked -p phong-cli
  PHONG_BIN="$PWD/target/debug/phong"
fi
log=$(mktemp)
if ! (cd crates/phong-py && VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH" maturin develop --locked) >"$log" 2>&1; then
  cat "$log" >&2
  exit 1
fi
# After scripts/test.sh's `cargo test --workspace` (which sets PHONG_BIN) the library is built
# with the features this build selects, so maturin compiles only pyo3 and the bindings.
if [ -n "$after_workspace_build" ] && grep -q "Compiling phong v" "$log"; then
  echo "warning: maturin compiled the phong library again after the workspace's build: a shared dependency's features differ (see the list in crates/phong-py/Cargo.toml)" >&2
fi
rm -f "$log"
PHONG_CLI="$PHONG_BIN" "$venv/bin/python" -m pytest -q -p no:cacheprovider crates/phong-py/tests
