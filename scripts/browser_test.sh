#!/usr/bin/env bash
# The viewer's browser tests: `phong view` in headless Chromium (WebGL2 on SwiftShader), driven
# by playwright-core under node's test runner (tests/browser/). Installs what is missing first:
# Debian's chromium (only when /usr/bin/chromium is absent) and the npm packages (only when
# tests/browser/node_modules is absent); builds the dev-profile binary, which the other test
# steps build too (the same bytes as a release build; what the tests time is the browser, so a
# second, release build of the whole tree would only lengthen the run), unless PHONG_BIN names
# one. Prints the WebGL-vs-CPU PSNR table and the slider-to-frame latency. With
# arguments, runs those test files (and node --test flags) instead of all of them.
#
# Without arguments the files run two at a time (each starts its own server and browser, and
# one SwiftShader GPU process keeps about one core busy, so two use the two cores), then the
# files in ALONE one at a time with nothing beside them: those that hold the page to a time
# (main-thread task lengths) which another browser on the same cores would lengthen.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_test_tools.sh chromium npm
if [ -z "${PHONG_BIN:-}" ]; then
  cargo build --locked -q -p phong-cli
  export PHONG_BIN="$PWD/target/debug/phong"
fi
# The shared meshes, for the parity test on the bunny (skipped, and reported so, without them).
if meshes=$(cargo run -q --locked -p phong-testdata 2>/dev/null); then
  export PHONG_MESHES="$meshes"
fi
cd tests/browser
if [ $# -gt 0 ]; then
  exec node --test --test-concurrency=1 "$@"
fi
ALONE=(bigmesh.test.js)
# The longest files start first, so that the two lanes end close together.
FIRST=(parity.test.js page.test.js)
shared=()
for f in "${FIRST[@]}" *.test.js; do
  case " ${ALONE[*]} ${shared[*]} " in *" $f "*) ;; *) shared+=("$f") ;; esac
done
node --test --test-concurrency=2 "${shared[@]}"
[ ${#ALONE[@]} -eq 0 ] || node --test --test-concurrency=1 "${ALONE[@]}"
