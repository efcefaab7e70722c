#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite.
# The second command of the README's quick start; .ci/run calls it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
bash tools/build.sh
# Independent readers used by the rig's tests (MCAP decoding, the monitor
# page), from npm: only needed when the rig is built (-DHIL_WITH_RIG=ON).
if grep -q '^HIL_WITH_RIG:BOOL=ON' build/CMakeCache.txt 2>/dev/null; then
  for js in tools/js tools/web; do
    if [ -f "$js/install.sh" ]; then bash "$js/install.sh"; fi
  done
fi
jobs="${HIL_TEST_JOBS:-$(nproc)}"
# Multi-process tests use distinct DDS domain ids, so they may run in parallel.
# A failure also ends the output with a short digest of every failed test's
# assertion lines (tools/test-digest.sh): a log cut to its tail still says why.
ctest --test-dir build --output-on-failure -j "$jobs" --timeout 600 || {
  rc=$?
  bash tools/test-digest.sh build
  exit "$rc"
}
