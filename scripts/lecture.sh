#!/usr/bin/env bash
# Makes every figure of docs/lecture.md from docs/scenes/lecture.toml, and the viewer links
# beside them (viewer-links.txt, in the order the lecture shows them).
#
#   scripts/lecture.sh [OUT_DIR]      default OUT_DIR: docs/images/lecture
#
# PHONG names the binary to use; by default the debug build, built first. The figures are small
# (320×180 renders) so that the whole script takes seconds. Each figure's command is written
# under it in docs/lecture.md exactly as here (with phong for "$phong" and docs/images/lecture
# for "$out"); the CLI's test `lecture_figures_are_made_by_the_script_and_unchanged` runs this
# script and checks that, and that every figure is byte-identical to the committed one. After a
# deliberate change to the renderer's output, run this script and commit the new figures.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -z "${PHONG:-}" ]; then
  cargo build -q -p phong-cli
fi
phong=${PHONG:-target/debug/phong}
out=${1:-docs/images/lecture}
mkdir -p "$out"
links="$out/viewer-links.txt"
: > "$links.tmp"
# The `phong view --port 8765` address of a scene (with --set edits) showing an image.
link() { "$phong" view-url docs/scenes/lecture.toml "$@" >> "$links.tmp"; }
quiet() { "$@" > /dev/null; }

# 1. Effects of lighting: pixel colours only, and pixel colours and lighting.
quiet "$phong" render docs/scenes/lecture.toml --aov unlit -o "$out"/effects.png
link --show unlit

# 2. Phong's reflection model: the three terms alone and summed.
quiet "$phong" sweep docs/scenes/lecture.toml --terms -o "$out"/terms.png
link

# 3. Ambient reflection, A = Ia·ka: the lights off, the ambient intensity raised.
quiet "$phong" sweep docs/scenes/lecture.toml --set 'lights[0].intensity=0' --set 'lights[1].intensity=0' --vary 'ambient.intensity=0.2,0.5,1' -o "$out"/ambient.png
link --show ambient

# 4. Diffuse reflection, D = Ip·kd·max(L·n, 0): one light moving from overhead to grazing.
quiet "$phong" plot falloff -o "$out"/falloff.png
quiet "$phong" sweep docs/scenes/lecture.toml --set 'lights[1].intensity=0' --set 'objects[0].material.ks=0' --vary 'lights[0].position=[0,5,0],[-3,3,0],[-5,0,0]' -o "$out"/diffuse.png
link --set 'lights[1].intensity=0' --show diffuse

# 5. Specular reflection, S = Ip·ks·max(V·R, 0)^n with R = 2(L·n)n − L: the highlight follows the light.
quiet "$phong" sweep docs/scenes/lecture.toml --set 'lights[1].intensity=0' --vary 'lights[0].position=[-4,3,3],[0,3,4],[4,3,3]' -o "$out"/specular.png
link --set 'lights[1].intensity=0' --show specular

# 6. Shininess: n = 1, 5 and 50, and the lobes max(cos α, 0)^n.
quiet "$phong" sweep docs/scenes/lecture.toml --vary 'objects[0].material.shininess=1,5,50' -o "$out"/shininess.png
quiet "$phong" plot lobe -o "$out"/lobe.png
link --show specular

# 7. Attenuation: 1/d² against the window max(1 − (d/r)², 0).
quiet "$phong" plot attenuation docs/scenes/lecture.toml --set 'lights[1].attenuation={model="inverse_square"}' -o "$out"/attenuation-plot.png
quiet "$phong" sweep docs/scenes/lecture.toml --set 'lights[1].intensity=0' --vary 'lights[0].attenuation={model="inverse_square"},{model="window",radius=12}' -o "$out"/attenuation.png
link --set 'lights[1].intensity=0'

# 8. Several lights, summed: each light alone and both.
quiet "$phong" sweep docs/scenes/lecture.toml --vary 'lights[0].intensity=0,1' --vary 'lights[1].intensity=0,1' -o "$out"/lights.png
link

# 9. Shading: where the model is evaluated.
quiet "$phong" sweep docs/scenes/lecture.toml --set 'objects[0].resolution=16' --vary 'render.shading=flat,gouraud,phong' -o "$out"/shading.png
link --set 'objects[0].resolution=16' --set 'render.shading=gouraud'

# 10. The depth buffer.
quiet "$phong" render docs/scenes/lecture.toml --aov depth -o "$out"/zbuffer.png
link --show depth

# 11. Obstruction: a point may be hidden from a light by another object.
quiet "$phong" sweep docs/scenes/lecture.toml --vary 'render.shadows=none,map' -o "$out"/shadows.png
link --set 'render.shadows=map' --show shadow

# 12. The whole scene, turning.
quiet "$phong" turntable docs/scenes/lecture.toml --set 'render.shadows=map' --frames 24 --width 240 --height 135 -o "$out"/turntable.gif
link --set 'render.shadows=map'

mv "$links.tmp" "$links"
echo "wrote the lecture's figures to $out"
