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
if [ -z "${PHONG_BIN:-}" ]; then
  cargo build -q --locked -p phong-cli
  PHONG_BIN="$PWD/target/debug/phong"
fi
(cd crates/phong-py && VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH" maturin develop -q --locked)
PHONG_CLI="$PHONG_BIN" "$venv/bin/python" -m pytest -q -p no:cacheprovider crates/phong-py/tests
