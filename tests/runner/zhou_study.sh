#!/usr/bin/env bash
# The shipped Zhou study (studies/zhou2008.toml) at the fastest fidelity
# (draft), through the real binary (issue 6):
#   12 runs, 12 outcomes in interaction_map; running it again computes
#   nothing; kill -9 mid-study, run again: the rest complete, no run
#   duplicated or lost, PRAGMA integrity_check ok; the report is rewritten.
set -u
fracmap="${1:?usage: zhou_study.sh FRACMAP STUDY}"
study="${2:?}"
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"
work=$(mktemp -d)
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
cd "$work" || exit 1
q() { query_db z.db "$1"; }

# First pass, killed once two runs are done.
"$fracmap" run "$study" --fidelity draft --db z.db -j 2 -t 1 > run1.out 2> run1.err &
pid=$!
for _ in $(seq 1 6000); do
  d=$(q "SELECT count(*) FROM runs WHERE status = 'done'" 2>/dev/null)
  [[ ${d:-0} -ge 2 ]] && break
  kill -0 $pid 2>/dev/null || break
  sleep 0.1
done
if kill -0 $pid 2>/dev/null; then
  kill -9 $pid
  wait $pid 2>/dev/null
  echo "killed with $(q "SELECT count(*) FROM runs WHERE status = 'done'") done"
else
  echo "FAIL: the study finished before it could be killed"; fail=1
fi
check "integrity after kill -9" "$(q "PRAGMA integrity_check")" ok

"$fracmap" run "$study" --fidelity draft --db z.db -j 2 -t 1 > run2.out 2> run2.err
check "second pass exit code" "$?" 0
check "12 runs, all done" "$(q "SELECT count(*) FROM runs WHERE status = 'done'")" 12
check "no run twice" "$(q "SELECT count(*) - count(DISTINCT run_id) FROM runs")" 0
check "12 rows in interaction_map" \
  "$(q "SELECT count(*) FROM interaction_map WHERE study = 'zhou2008@draft'")" 12
check "every row classified" \
  "$(q "SELECT count(*) FROM interaction_map WHERE class IN ('cross','dilate','arrest','undecided','not_reached')")" 12
check "run-level results of every run" \
  "$(q "SELECT count(*) FROM run_results WHERE breakdown_pressure_Pa > 0 AND max_pressure_Pa >= breakdown_pressure_Pa")" 12
check "3 x 4 cells" "$(q "SELECT count(DISTINCT theta_deg || '/' || sigma_Hmax_MPa || '/' || sigma_hmin_MPa) FROM interaction_map")" 12
check "report rewritten" "$(grep -c '^report: ' run2.out)" 1
ls z-report/*/index.html > /dev/null 2>&1 || { echo "FAIL: no report under z-report"; fail=1; }

stamps="SELECT run_id || ' ' || finished_utc FROM runs ORDER BY run_id"
q "$stamps" > before.txt
"$fracmap" run "$study" --fidelity draft --db z.db -j 2 -t 1 --no-report > run3.out 2> run3.err
check "third pass exit code" "$?" 0
check "third pass computes nothing" "$(grep -c ' 12 already done, 0 done now' run3.out)" 1
q "$stamps" > after.txt
check "rows unchanged" "$(cmp -s before.txt after.txt && echo same)" same
# classify: the stored cracks and band traces reproduce every stored class
# and pressurised fraction with the default thresholds; thresholds no crack
# count can meet leave no crossing or dilation. The database is not written.
check "a band trace per run" "$(q "SELECT count(*) FROM snapshots WHERE kind = 'band_trace'")" 12
check "rules stored" "$(q "SELECT count(*) FROM outcomes WHERE json_extract(metrics_json, '$.rules') = 'fracmap-classify-4'")" 12
q "SELECT run_id || ' ' || pressurised_fraction FROM outcomes" > fractions.txt
"$fracmap" classify --db z.db --study zhou2008@draft --json > same.json
check "classify exit code" "$?" 0
printf 'preset = "zhou2008-lab"\n[analysis]\ncross_min_cracks = 1000000000\ndilate_min_tensile = 1000000000\n' > strict.toml
"$fracmap" classify --db z.db --study zhou2008@draft --analysis strict.toml --json > strict.json
check "classify --analysis exit code" "$?" 0
# Other bins: the band is read again from the stored final pore field (the
# path runs before model 7 take); it must run and classify every run.
printf 'preset = "zhou2008-lab"\n[analysis]\nbin_diameters = 3\n' > bins.toml
"$fracmap" classify --db z.db --study zhou2008@draft --analysis bins.toml --json > bins.json
check "classify with other bins exit code" "$?" 0
check "classify with other bins: every run" "$(python3 -c 'import json,sys; print(sum(r["class"] is not None for r in json.load(open(sys.argv[1]))))' bins.json)" 12
python3 - same.json strict.json fractions.txt <<'PY' || fail=1
import json, sys
same, strict = (json.load(open(f)) for f in sys.argv[1:3])
stored = dict(line.split() for line in open(sys.argv[3]) if line.strip())
assert len(same) == 12 and len(strict) == 12, (len(same), len(strict))
for r in same:
    assert (r["class"], r["subtype"]) == (r["stored_class"], r["stored_subtype"]), r
    assert abs(r["pressurised_fraction"] - float(stored[r["run_id"]])) < 1e-12, r
assert all(r["class"] in ("arrest", "undecided", "not_reached") for r in strict), strict
print("classify ok:", sum(r["stored_class"] == "cross" for r in same), "crossings reproduced, none with strict thresholds")
PY
# A study that sets a threshold: classify uses each run's own, so its stored
# class comes back; the defaults give the plain rule.
cat > own.toml <<'EOF2'
[study]
name = "own"
scene = "zhou2008-lab"
fidelity = "draft"
seeds = [1]
[overrides]
injection.duration_s = 12
analysis.cross_min_cracks = 1000000000
[axes]
theta_deg = [90]
stress_MPa = [{ sigma_H = 10, sigma_h = 3 }]
EOF2
"$fracmap" run own.toml --db own.db --no-report > own.out 2>&1
check "own thresholds: run" "$?" 0
check "own thresholds: no crossing stored" "$(query_db own.db "SELECT class = 'cross' FROM outcomes")" 0
check "own thresholds: reproduced" \
  "$("$fracmap" classify --db own.db --study own | grep -c ' 0 changed')" 1
q "$stamps" > after2.txt
check "classify leaves the database as it was" "$(cmp -s before.txt after2.txt && echo same)" same
check "classify --study of no study: usage error" \
  "$("$fracmap" classify --db z.db --study nope > /dev/null 2>&1; echo $?)" 2

q "SELECT theta_deg, sigma_Hmax_MPa, sigma_hmin_MPa, class, subtype FROM interaction_map ORDER BY theta_deg, sigma_Hmax_MPa DESC, sigma_hmin_MPa"
exit $fail
