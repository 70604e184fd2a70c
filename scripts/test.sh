#!/usr/bin/env bash
# Installs what is missing, builds fracmap (warnings are errors) and runs the
# whole test suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh --with-browser
cmake -S . -B build/test -G Ninja -DCMAKE_BUILD_TYPE=Release -DFRACMAP_WERROR=ON >/dev/null
cmake --build build/test
ctest --test-dir build/test --output-on-failure -j "$(nproc)" "$@"
