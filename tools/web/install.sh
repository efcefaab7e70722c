#!/usr/bin/env bash
# Installs the page's npm packages into tools/web/node_modules (uPlot for the
# charts; playwright-core and ajv for tests/monitor). Run at build/test time
# (tools/run-tests.sh); `hil monitor --http` serves them from disk, nothing
# is fetched at run time. playwright-core downloads no browser: the tests
# drive Debian's chromium (apt-get install chromium).
set -euo pipefail
cd "$(dirname "$0")"
if ! command -v npm >/dev/null 2>&1; then
  echo "tools/web/install.sh: npm not found (apt-get install npm); the page will show tables without charts, and its tests skip" >&2
  exit 0
fi
export PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1
# Versions are pinned in package.json and package-lock.json (committed).
npm install --no-audit --no-fund
