#!/usr/bin/env bash
# Study benchmark: wall time of a whole study (the Zhou matrix by default)
# at each fidelity, with the cores spent on concurrent runs (-j 2 -t 1) or on
# threads within a run (-j 1 -t 2). Prints figures; never fails on time.
#   bench/study_bench.sh [--fracmap BIN] [--study TOML] [--cache DIR] [FIDELITY ...]
# FIDELITY: draft (default), fast, standard, paper. Each fidelity runs the
# study twice in fresh databases under a temporary folder; the specimen
# cache is shared between them (default: a folder of its own, so the first
# layout pays for genesis: run once to warm it, or pass --cache).
# Lines printed, one per figure:
#   study_wall_s fidelity=<f> layout=<j2t1|j1t2> value=<s>
#   run_wall_s fidelity=<f> layout=<...> mean=<s> max=<s> runs=<n>
#   particles fidelity=<f> value=<largest run's count>
#   peak_memory_mb fidelity=<f> layout=<...> run_max=<MiB> study_process=<MiB>
set -euo pipefail

here="$(cd "$(dirname "$0")/.." && pwd)"
fracmap="${here}/build/test/cli/fracmap"
study="${here}/studies/zhou2008.toml"
cache=""
fidelities=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --fracmap) fracmap="$2"; shift 2 ;;
    --study) study="$2"; shift 2 ;;
    --cache) cache="$2"; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    draft|fast|standard|paper) fidelities+=("$1"); shift ;;
    *) echo "study_bench: unknown argument '$1' (valid: --fracmap BIN, --study TOML, --cache DIR, draft, fast, standard, paper)" >&2; exit 2 ;;
  esac
done
[[ ${#fidelities[@]} -eq 0 ]] && fidelities=(draft)
[[ -x "$fracmap" ]] || { echo "study_bench: no fracmap binary at $fracmap (build first or pass --fracmap)" >&2; exit 2; }
[[ -f "$study" ]] || { echo "study_bench: no study file $study" >&2; exit 2; }
command -v /usr/bin/time > /dev/null || { echo "study_bench: needs GNU time at /usr/bin/time (apt-get install time)" >&2; exit 2; }

work="$(mktemp -d /tmp/fracmap-study-bench.XXXXXX)"
trap 'rm -rf "$work"' EXIT
[[ -n "$cache" ]] || cache="${work}/cache"
mkdir -p "$cache"

q() { "$fracmap" query --db "$1" --format csv "$2" | tail -n +2 | tr -d '\r'; }

for f in "${fidelities[@]}"; do
  for layout in j2t1 j1t2; do
    j="${layout:1:1}"
    t="${layout:3:1}"
    db="${work}/${f}-${layout}.db"
    start=$(date +%s.%N)
    /usr/bin/time -f "%M" -o "${work}/rss" \
      "$fracmap" run "$study" --fidelity "$f" --db "$db" --cache "$cache" -j "$j" -t "$t" --no-report \
      > "${work}/${f}-${layout}.out" 2>&1 || { echo "study_bench: run failed, see below" >&2; tail -20 "${work}/${f}-${layout}.out" >&2; exit 1; }
    end=$(date +%s.%N)
    wall=$(echo "$end - $start" | bc -l)
    printf 'study_wall_s fidelity=%s layout=%s value=%.1f\n' "$f" "$layout" "$wall"
    IFS=, read -r runs mean max parts mem < <(q "$db" \
      "SELECT COUNT(*), AVG(wall_s), MAX(wall_s), MAX(particles), MAX(peak_memory_bytes) FROM runs")
    printf 'run_wall_s fidelity=%s layout=%s mean=%.1f max=%.1f runs=%s\n' "$f" "$layout" "$mean" "$max" "$runs"
    [[ "$layout" == j2t1 ]] && printf 'particles fidelity=%s value=%s\n' "$f" "$parts"
    printf 'peak_memory_mb fidelity=%s layout=%s run_max=%.1f study_process=%.1f\n' "$f" "$layout" \
      "$(echo "${mem:-0} / 1048576" | bc -l)" "$(echo "$(cat "${work}/rss") / 1024" | bc -l)"
  done
done
