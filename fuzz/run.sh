#!/usr/bin/env bash
# Runs every fuzz target for SECONDS each (default 60) with cargo-fuzz (needs a nightly
# toolchain and `cargo install cargo-fuzz`), starting from the checked-in seeds. A crash leaves
# its input in fuzz/artifacts/<target>/; make it a regression case in tests/fuzz_regressions.
set -euo pipefail
cd "$(dirname "$0")"
seconds=${1:-60}
for target in obj ply stl gltf scene; do
  mkdir -p "corpus/$target"
  echo "== $target (${seconds}s)"
  cargo +nightly fuzz run "$target" "corpus/$target" "seeds/$target" -- \
    -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 2>&1 | grep -E "^#[0-9]+.*(DONE|pulse)|Done|ERROR|panicked|crash-|SUMMARY" | tail -3
done
