#!/usr/bin/env bash
# Installs what is missing, builds fracmap in Release and runs the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DFRACMAP_BUILD_TESTS=OFF >/dev/null
cmake --build build/release --target fracmap
./build/release/cli/fracmap --version
