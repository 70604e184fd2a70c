#!/usr/bin/env bash
# Builds the libFuzzer targets of the study and scene readers with clang in a
# build folder of their own (cmake/fuzz.cmake), then runs each for a bounded
# time on the seed corpus (studies/, tests/studies/, tests/scenes/). Fails on
# any crash, sanitizer report, timeout, out-of-memory or exception other than
# the readers' InputError (libFuzzer exits non-zero and leaves the input in
# BUILD/artifacts/). Prints executions and coverage per target.
# Usage: run_fuzz.sh SRC_DIR BUILD_DIR [SECONDS_PER_TARGET]   (default 30)
# FRACMAP_FUZZ_JOBS sets the build's parallelism (default 2).
set -euo pipefail
src="$(cd "${1:?usage: run_fuzz.sh SRC_DIR BUILD_DIR [SECONDS]}" && pwd)"
build="${2:?usage: run_fuzz.sh SRC_DIR BUILD_DIR [SECONDS]}"
seconds="${3:-30}"
if ! command -v clang++ >/dev/null; then
  echo "FAIL clang++ not found: scripts/install_deps.sh installs clang and libclang-rt-dev"; exit 1
fi
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DFRACMAP_FUZZ=ON -DFRACMAP_WERROR=ON -DFRACMAP_BUILD_TESTS=OFF -DFRACMAP_BUILD_BENCH=OFF \
  "${launcher[@]}" >/dev/null
cmake --build "$build" -j "${FRACMAP_FUZZ_JOBS:-2}" --target fuzz_study fuzz_scene >/dev/null

# Relative scene files of the seeds resolve here (studies/ and broken/included/).
export FRACMAP_FUZZ_BASE="$build/base"
rm -rf "$build/base" "$build/artifacts"
mkdir -p "$build/base/included" "$build/artifacts"
cp "$src"/studies/*.toml "$build/base/"
cp "$src"/tests/studies/broken/included/*.toml "$build/base/included/"

seeds=("$src/studies" "$src/tests/studies" "$src/tests/scenes")
fail=0
for target in fuzz_study fuzz_scene; do
  corpus="$build/corpus/$target"   # new inputs land here; the seed folders stay untouched
  rm -rf "$corpus"; mkdir -p "$corpus"
  log="$build/$target.log"
  rc=0
  "$build/tests/fuzz/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=16384 -print_final_stats=1 -dict="$src/tests/fuzz/toml.dict" \
    -artifact_prefix="$build/artifacts/$target-" "$corpus" "${seeds[@]}" >"$log" 2>&1 || rc=$?
  done_line=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -1 || true)
  execs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+)/\1/p' "$log" | tail -1)
  echo "$target: ${execs:-?} executions in ${seconds} s; ${done_line:-no DONE line}"
  if [[ $rc -ne 0 ]]; then
    echo "FAIL $target exited $rc; inputs: $(ls "$build/artifacts" | grep "^$target-" | tr '\n' ' ')"
    grep -E -A30 'ERROR: |runtime error|terminate called|deadly signal' "$log" | head -60 || tail -40 "$log"
    fail=1
  fi
done
exit $fail
