#!/usr/bin/env bash
# Renders a fixed set of scenes with a `phong` binary, every shading mode, with and without
# every per-term image, and prints one checksum line per output file. Compare the lists of two
# builds to show that a change keeps the output bytes:
#   scripts/same_bytes.sh OLD/phong > old.txt; scripts/same_bytes.sh target/release/phong > new.txt
#   diff old.txt new.txt
# Scenes: the default scene, crates/phong/tests/scenes/*.toml, and bench/scenes/*.toml at 480x270
# (those need the shared meshes).
set -euo pipefail
phong=$(realpath "$1")
shift
extra=("$@")
cd "$(dirname "$0")/.."
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
scenes=(default crates/phong/tests/scenes/*.toml bench/scenes/*.toml)
for scene in "${scenes[@]}"; do
  name=$(basename "$scene" .toml)
  args=()
  [ "$scene" = default ] || args+=("$scene")
  case "$scene" in bench/*) args+=(--width 480 --height 270) ;; esac
  for shading in flat gouraud phong; do
    "$phong" render "${args[@]}" "${extra[@]}" --shading "$shading" -o "$out/$name-$shading.png" >/dev/null
    "$phong" render "${args[@]}" "${extra[@]}" --shading "$shading" --aov all -o "$out/$name-$shading-aov.png" >/dev/null
  done
done
# The default scene's fast path at full size, and Blinn.
"$phong" render "${extra[@]}" -o "$out/default-full.png" >/dev/null
"$phong" render "${extra[@]}" --specular blinn -o "$out/default-blinn.png" >/dev/null
(cd "$out" && sha256sum -- *.png | sort -k2)
