#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, and runs the
# main job — the multi-process DDS rig (plant, ingest, force controller, valve
# controller, tuner) on the default scenario — then prints the result and
# draws the figures. Outputs go to ./out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
bash tools/build.sh
mkdir -p out
rig="${1:-configs/rigs/default.yaml}"
echo
echo "== hil launch $rig (lockstep, every process separate, Fast DDS) =="
./build/bin/hil launch "$rig" --out out/rig_run.csv --metrics out/rig_metrics.json
echo
echo "== the same scenario in one process (hil sim), passive for comparison =="
scenario=$(./build/bin/hil launch "$rig" --print-scenario)
./build/bin/hil sim --config "$scenario" --set controller.mode=passive --out out/passive.csv --metrics out/passive_metrics.json
./build/bin/hil plot out/passive.csv out/rig_run.csv --label passive --label "active (rig)" --out out/figures
echo
echo "Results: out/rig_metrics.json, out/rig_run.csv, figures in out/figures/"
