#!/usr/bin/env bash
# Regenerates the README's pictures with the release build of the CLI.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q -p phong-cli
phong=target/release/phong
out=docs/images
mkdir -p "$out"
"$phong" render -o "$out/default.png"
"$phong" render -o "$out/terms.png" --width 480 --height 270 --aov ambient,diffuse,specular,unlit,normal,depth
for s in flat gouraud phong; do
  "$phong" render -o "$out/shading-$s.png" --width 480 --height 270 --shading "$s"
done
# Shadows: none, shadow maps, exact rays.
for m in none map ray; do
  "$phong" render -o "$out/shadows-$m.png" --width 480 --height 270 --shadows "$m"
done
# Materials and textures from mesh files (Spot, a six-material cube) and from the scene.
"$phong" render docs/scenes/materials.toml -o "$out/materials.png"

# Anti-aliasing: a crop of the default scene at 1 and 4 samples, each pixel drawn 4×4 (pillow,
# from the venv tests/llvmpipe/run.sh makes).
venv=target/llvmpipe-venv
[ -x "$venv/bin/python" ] || { python3 -m venv "$venv" && "$venv/bin/pip" install -q pillow; }
tmp_aa=$(mktemp -d)
for n in 1 4; do
  "$phong" render --samples "$n" -o "$tmp_aa/aa-$n.png" >/dev/null
  "$venv/bin/python" -c "
import sys
from PIL import Image
im = Image.open(sys.argv[1]).crop((300, 150, 420, 240))
im.resize((im.width * 4, im.height * 4), Image.NEAREST).save(sys.argv[2])
" "$tmp_aa/aa-$n.png" "$out/aa-$n.png"
done
rm -r "$tmp_aa"

# The viewer's screenshots (installs chromium and the npm packages of tests/browser when missing).
bash scripts/install_test_tools.sh chromium npm
PHONG_BIN="$PWD/$phong" node tests/browser/screenshots.js "$out"

# Simplification: the bunny at 100%, 10% and 1% of its triangles, in each shading mode.
meshes=$(cargo run -q -p phong-testdata) || { echo "the shared meshes were not found (set PHONG_MESHES)" >&2; exit 1; }
if [ -f "$meshes/bunny.ply" ]; then
  tmp=$(mktemp -d)
  cp "$meshes/bunny.ply" "$tmp/bunny-100.ply"
  "$phong" simplify "$meshes/bunny.ply" -o "$tmp/bunny-10.ply" --ratio 0.1 --samples 0 >/dev/null
  "$phong" simplify "$meshes/bunny.ply" -o "$tmp/bunny-1.ply" --ratio 0.01 --samples 0 >/dev/null
  for pct in 100 10 1; do
    for s in flat gouraud phong; do
      "$phong" render --mesh "$tmp/bunny-$pct.ply" --shading "$s" --width 320 --height 240 \
        -o "$out/simplify-$pct-$s.png" >/dev/null
    done
  done
  rm -r "$tmp"
else
  echo "$meshes/bunny.ply not found" >&2
  exit 1
fi
