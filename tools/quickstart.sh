#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, and runs the
# main job — the multi-process DDS rig (plant, ingest, force controller, valve
# controller, tuner) on the default scenario — then prints the result table and
# draws the figures, passive against active. Outputs go to ./out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
bash tools/build.sh
mkdir -p out
bin=./build/bin
# The main job's rig: ISO 8608 class C at 72 km/h (configs/rigs/comfort.yaml says why).
rig="${1:-configs/rigs/comfort.yaml}"
scenario=configs/scenarios/iso8608_c.yaml  # the rig's scenario (used without the rig)

if [ -x "$bin/hil-launch" ] && [ -f "$rig" ]; then
  scenario=$("$bin/hil" launch "$rig" --print-scenario)
  echo
  echo "== hil launch $rig: every rig process separate, over Fast DDS =="
  # Exit 3 is a degraded run (it ran, but e.g. a process restarted): still
  # show the comparison, then end with that code. Anything else stops here.
  "$bin/hil" launch "$rig" --out out/active.csv --metrics out/active_metrics.json || launch_rc=$?
  if [ "${launch_rc:-0}" -ne 0 ] && [ "${launch_rc:-0}" -ne 3 ]; then exit "$launch_rc"; fi
  active_label="active (DDS rig)"
else
  # The distributed rig is not part of this build: say so, and run the very
  # same control stack in one process instead.
  echo
  echo "== the DDS rig (hil launch) is not built in this version: running $scenario in one process (hil sim) =="
  "$bin/hil" sim --config "$scenario" --out out/active.csv --metrics out/active_metrics.json
  active_label="active (hil sim)"
fi

echo
echo "== the same scenario, passive suspension, for comparison =="
"$bin/hil" sim --config "$scenario" --set controller.mode=passive --out out/passive.csv --metrics out/passive_metrics.json
"$bin/hil" plot out/passive.csv out/active.csv --label passive --label "$active_label" --out out/figures
echo
echo "== result: $active_label against passive, same road (ratio < 1: the active suspension is better) =="
"$bin/hil" table out/active_metrics.json out/passive_metrics.json --label "$active_label" --label passive
echo
echo "Results: out/active_metrics.json, out/passive_metrics.json, run CSVs in out/, figures in out/figures/"
if [ "${launch_rc:-0}" -eq 3 ]; then
  echo "The rig's result was 'degraded' (its reasons are in the summary above): exit code 3."
  exit 3
fi
