#!/usr/bin/env bash
# Installs what bench/vs_llvmpipe.py and bench/scale.py need: Mesa's EGL + llvmpipe (Debian),
# moderngl + numpy + pillow and matplotlib (pip).
set -euo pipefail
if ! python3 -c "import moderngl, numpy, PIL, matplotlib" 2>/dev/null || [ ! -e /usr/lib/x86_64-linux-gnu/dri/swrast_dri.so ]; then
  apt-get update -qq
  apt-get install -y -qq libegl1 libegl-mesa0 libgl1-mesa-dri libgbm1
  python3 -m pip install -q moderngl numpy pillow matplotlib
fi
python3 -c "import moderngl; c = moderngl.create_standalone_context(backend='egl'); print(c.info['GL_RENDERER'])"
