#!/usr/bin/env bash
# Installs the Node.js test helpers of tools/js (independent MCAP / omgidl
# readers used by tests/recording) into tools/js/node_modules, exactly as
# package-lock.json pins them. tools/run-tests.sh calls this before ctest.
# Without npm it says so and does nothing: those tests then skip with a
# message. With npm, a failed install is an error.
set -euo pipefail
cd "$(dirname "$0")"
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  echo "tools/js/install.sh: node/npm not found: the MCAP reader tests will be skipped" >&2
  exit 0
fi
if [ -f package-lock.json ]; then
  npm ci --no-audit --no-fund
else
  npm install --no-audit --no-fund
fi
