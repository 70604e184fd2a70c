#!/usr/bin/env bash
# Installs what is missing, builds fracmap in Release and runs the main job:
# the Zhou study (studies/zhou2008.toml, fast fidelity) into fracmap.db, then
# its report (fracmap-report/zhou2008/index.html). A second call computes
# only what is missing. FRACMAP_JOBS sets the concurrent runs (default: cores).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DFRACMAP_BUILD_TESTS=OFF >/dev/null
cmake --build build/release --target fracmap
./build/release/cli/fracmap --version
./build/release/cli/fracmap run studies/zhou2008.toml --db fracmap.db -j "${FRACMAP_JOBS:-$(nproc)}" -t 1
