#!/usr/bin/env bash
# Installs what bench/vs_llvmpipe.py needs: Mesa's EGL + llvmpipe (Debian) and moderngl + numpy (pip).
set -euo pipefail
if ! python3 -c "import moderngl, numpy, PIL" 2>/dev/null || [ ! -e /usr/lib/x86_64-linux-gnu/dri/swrast_dri.so ]; then
  apt-get update -qq
  apt-get install -y -qq libegl1 libegl-mesa0 libgl1-mesa-dri libgbm1
  python3 -m pip install -q moderngl numpy pillow
fi
python3 -c "import moderngl; c = moderngl.create_standalone_context(backend='egl'); print(c.info['GL_RENDERER'])"
