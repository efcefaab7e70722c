#!/usr/bin/env bash
# After a failed ctest run: each failed test's GoogleTest failure lines (the
# "file:line: Failure" line and a few after it; the output's last lines when
# there is none: a timeout or a crash), short, at the very end of the output,
# where a CI log that keeps only its tail still shows why.
#   tools/test-digest.sh [build-dir] [lines-per-failure]
set -euo pipefail
build="${1:-build}"
per="${2:-12}"
log="$build/Testing/Temporary/LastTest.log"
[ -f "$log" ] || { echo "test-digest: no $log" >&2; exit 0; }
echo "==== failure digest (from $log) ===="
awk -v per="$per" '
  function flush(   i, j, shown) {
    if (name == "" || passed) return
    print "---- " name " (" status ")"
    shown = 0
    for (i = 0; i < n && shown < 48; ++i) {
      if (buf[i] ~ /: Failure$/) {
        for (j = i; j < n && j < i + per; ++j) { print "  " substr(buf[j], 1, 300); ++shown }
      }
    }
    if (shown == 0) for (i = (n > per ? n - per : 0); i < n; ++i) print "  " substr(buf[i], 1, 300)
  }
  / Testing: / { flush(); name = $3; n = 0; passed = 0; status = "failed"; next }
  /^Output:$/ { inside = 1; next }
  /^<end of output>$/ { inside = 0; next }
  inside { if ($0 !~ /^-+$/ || n > 0) buf[n++] = $0; next }
  /^Test Passed\./ { passed = 1; next }
  /^Test Failed|Timeout|Exception|aborted|SEGFAULT|Child killed/ { status = $0; next }
  END { flush() }
' "$log"
