#!/usr/bin/env bash
# What the test steps after the Rust ones need from outside the repository, each installed only
# where it is missing. Parts, all of them without arguments:
#   chromium  Debian's chromium (apt-get, as root)
#   mesa      Mesa's EGL and llvmpipe (apt-get, as root)
#   python    target/python-venv with crates/phong-py/requirements-test.txt (PyPI)
#   llvmpipe  target/llvmpipe-venv with moderngl, numpy, pillow (PyPI)
#   npm       the browser tests' packages in tests/browser/node_modules
# The Debian packages go in one apt run (dpkg takes one at a time). scripts/test.sh runs this
# beside the Rust build, which waits on the processors while this waits on the network; each
# later step runs it again for its own part (a quick check when all is there).
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p target
[ $# -gt 0 ] || set -- chromium mesa python llvmpipe npm
wants() {
  local part
  for part in "${parts[@]}"; do [ "$part" = "$1" ] && return 0; done
  return 1
}
parts=("$@")

packages=()
if wants chromium && [ ! -x /usr/bin/chromium ]; then
  packages+=(chromium)
fi
if wants mesa && { [ ! -e /usr/lib/x86_64-linux-gnu/dri/swrast_dri.so ] || ! ldconfig -p | grep -q libEGL.so.1; }; then
  packages+=(libegl1 libegl-mesa0 libgl1-mesa-dri libgbm1)
fi
if [ ${#packages[@]} -gt 0 ]; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${packages[@]}" >/dev/null
fi

if wants python; then
  venv=target/python-venv
  [ -x "$venv/bin/python" ] || "${PYTHON:-python3}" -m venv "$venv"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check -r crates/phong-py/requirements-test.txt
fi

if wants llvmpipe; then
  venv=target/llvmpipe-venv
  if ! "$venv/bin/python" -c "import moderngl, numpy, PIL" 2>/dev/null; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q --disable-pip-version-check moderngl numpy pillow
  fi
fi

if wants npm && [ ! -d tests/browser/node_modules ]; then
  (cd tests/browser && npm ci --no-audit --no-fund --silent)
fi
