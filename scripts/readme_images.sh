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
