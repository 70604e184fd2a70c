#!/usr/bin/env bash
# Installs the Debian packages fracmap needs, only when something is missing.
# Usage: scripts/install_deps.sh [--with-browser]
set -euo pipefail

pkgs=(cmake ninja-build g++ pkg-config git
      libeigen3-dev libsqlite3-dev libtbb-dev libfmt-dev libtomlplusplus-dev
      libgtest-dev libgmock-dev libcli11-dev libcairo2-dev fonts-dejavu-core libxml2-utils
      python3 sqlite3
      clang libclang-rt-dev  # the libFuzzer build of the readers (tests/fuzz/run_fuzz.sh)
      slurm-wlm munge)  # the single-node SLURM cluster of tests/runner/slurm_cluster.sh
if [[ "${1:-}" == "--with-browser" ]]; then
  pkgs+=(chromium)
fi

missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} == 0)); then
  exit 0
fi
echo "installing: ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
