#!/usr/bin/env bash
# Rewrites the golden images of crates/phong/tests/golden/ and the lecture's figures
# (docs/images/lecture/, by scripts/lecture.sh) from the current renderer, then shows which
# changed. Review the changed images (and `target/golden-diff/` from the failing run) before
# committing them.
set -euo pipefail
cd "$(dirname "$0")/.."
PHONG_UPDATE_GOLDEN=1 cargo test -q -p phong --test integration golden
git status --short crates/phong/tests/golden/
bash scripts/lecture.sh > /dev/null
git status --short docs/images/lecture/
