#!/usr/bin/env bash
# The fuzz campaign: runs each target for RUNS executions (default 10,000,000), one after
# another in one process (one core), starting from the checked-in seeds (fuzz/seeds/<target>, small files
# made by make_seeds.py) and the local corpus (fuzz/corpus/<target>, not checked in).
# Needs a nightly toolchain and `cargo install cargo-fuzz`; builds with cargo-fuzz's default
# (optimised, debug assertions on). MAX_SECONDS (default 0: no limit) caps each target's time;
# MAX_LEN (default 4096) caps the input size. A crash, timeout or out-of-memory input is left
# in fuzz/artifacts/<target>/: minimise it (`cargo +nightly fuzz tmin <target> <file>`) and
# add it to crates/phong/tests/fuzz_regressions/<target>/. Usage: bash fuzz/run.sh [TARGET...]
set -euo pipefail
cd "$(dirname "$0")"
runs=${RUNS:-10000000}
max_seconds=${MAX_SECONDS:-0}
max_len=${MAX_LEN:-4096}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(obj ply stl mtl texture gltf scene)
# Built once, then the binaries are run directly: `cargo fuzz run` rebuilds whenever a source
# file changed since, which would stall the campaign while the library is being edited.
# SKIP_BUILD=1 reuses the binaries already built.
[ "${SKIP_BUILD:-0}" = 1 ] || cargo +nightly fuzz build
bin="target/$(rustc +nightly -vV | sed -n 's/^host: //p')/release"
for target in "${targets[@]}"; do
  mkdir -p "corpus/$target" logs
  echo "== $target ($runs runs, max ${max_seconds}s, max_len $max_len) $(date -u +%FT%TZ)"
  status=0
  mkdir -p "artifacts/$target"
  "$bin/$target" -artifact_prefix="artifacts/$target/" "corpus/$target" "seeds/$target" \
    -runs="$runs" -max_total_time="$max_seconds" -max_len="$max_len" \
    -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    >"logs/$target.log" 2>&1 || status=$?
  grep -aE "^#[0-9]+.*DONE|stat::number_of_executed_units|stat::average_exec_per_sec|ERROR|panicked|SUMMARY|Test unit written" \
    "logs/$target.log" | tail -6
  echo "   corpus: $(find "corpus/$target" -type f | wc -l) files; exit $status"
done
