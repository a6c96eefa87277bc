#!/usr/bin/env bash
# The comparisons with Mesa's llvmpipe that the test command runs: multisampling (SPEC §8)
# against GL_SAMPLES = 4 and against the mean of offset single-sample renders. Installs what is
# missing first: Debian's Mesa EGL/llvmpipe (apt-get, as root) and, in a venv under target/,
# moderngl, numpy and pillow.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash scripts/install_test_tools.sh mesa llvmpipe
venv=target/llvmpipe-venv
# The dev-profile binary ($PHONG_BIN, built when unset): the same bytes as a release build.
if [ -z "${PHONG_BIN:-}" ]; then
  cargo build --locked -q -p phong-cli
  PHONG_BIN=target/debug/phong
fi
args=(--phong "$PHONG_BIN")
if meshes=$(cargo run -q --locked -p phong-testdata 2>/dev/null); then
  args+=(--meshes "$meshes")
fi
"$venv/bin/python" tests/llvmpipe/msaa_parity.py "${args[@]}"
