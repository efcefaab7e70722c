#!/usr/bin/env bash
# Configures and builds the project into ./build (Release with debug info).
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
if [ -f build/CMakeCache.txt ]; then generator=(); fi  # a tree keeps its generator
# The rig is built unless HIL_WITH_RIG=OFF is in the environment; re-configuring
# an existing tree is cheap and keeps it in step with that choice.
cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHIL_WITH_RIG="${HIL_WITH_RIG:-ON}" >/dev/null
cmake --build build -j "$(nproc)"
