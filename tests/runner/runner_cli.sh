#!/usr/bin/env bash
# `fracmap run` end to end, through the real binary, on tiny mechanical
# scenes (30 mm box, ~140 disks, no fluid) that run in about a second:
#   a) a 6-point study: all done, provenance filled, integrity_check ok
#   b) running it again computes nothing (same rows, same finished stamps)
#   e) one shared specimen is generated once; a corrupt cache file is regenerated
#      expand --db: statuses; a missing database stays missing
#   c) kill -9 mid-study, run again: the rest complete, nothing lost or doubled
#   f) status and query work while the study runs (separate processes)
#   d) one SIGINT: exit 130, running run recorded interrupted, rerun completes
#   g) -j1 -t1 and -j2 -t2 give the same rows per run id
#   h) --points runs a subset, the rest stay pending; a bad index is a usage error
set -u
fracmap="${1:?usage: runner_cli.sh FRACMAP}"
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"
work=$(mktemp -d)
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
cd "$work" || exit 1
q() { query_db "$1" "$2"; }
integrity() { q "$1" "PRAGMA integrity_check"; }

scene_overrides='
[overrides]
specimen.width_mm = 30
specimen.height_mm = 30
specimen.radius_min_mm = 0.8
borehole.radius_mm = 2
prefracture.distance_mm = 7
prefracture.half_length_mm = 5
prefracture.thickness_mm = 2
injection.enabled = false
'
# Six points sharing one specimen.
cat > six.toml <<EOF
[study]
name = "six"
scene = "zhou2008-lab"
fidelity = "fast"
seeds = [1]
$scene_overrides
[axes]
theta_deg = [30, 60, 90]
stress_MPa = [{ sigma_H = 10, sigma_h = 5 }, { sigma_H = 8, sigma_h = 5 }]
EOF
# Five seeds: five specimens, so every run pays a genesis (~1 s).
seeds_study() {
  cat <<EOF
[study]
name = "$1"
scene = "zhou2008-lab"
fidelity = "fast"
seeds = [1, 2, 3, 4, 5]
$scene_overrides
[axes]
theta_deg = [45]
EOF
}
seeds_study seeds > seeds.toml
# The same scene as six.toml at other stresses (same specimen, new run ids).
sed -e 's/name = "six"/name = "other"/' -e 's/sigma_H = 10, sigma_h = 5/sigma_H = 12, sigma_h = 5/' \
    -e 's/sigma_H = 8, sigma_h = 5/sigma_H = 12, sigma_h = 6/' six.toml > other.toml
sed -e 's/name = "six"/name = "third"/' -e 's/sigma_H = 10, sigma_h = 5/sigma_H = 14, sigma_h = 5/' \
    -e 's/sigma_H = 8, sigma_h = 5/sigma_H = 14, sigma_h = 6/' six.toml > third.toml

# --- a) a 6-point study --------------------------------------------------------
"$fracmap" run six.toml --db a.db > a.out 2> a.err
check "a: exit code" "$?" 0
check "a: runs done" "$(q a.db "SELECT count(*) FROM runs WHERE status = 'done'")" 6
check "a: provenance filled" "$(q a.db "SELECT count(*) FROM runs WHERE model_version <> '' AND
  git_commit <> '' AND compiler <> '' AND json_extract(libraries_json, '$.SQLite') IS NOT NULL AND
  json_extract(libraries_json, '$.oneTBB') IS NOT NULL AND host <> '' AND threads = 1 AND
  wall_s > 0 AND peak_memory_bytes > 0 AND steps > 0 AND particles > 0 AND
  started_utc IS NOT NULL AND finished_utc IS NOT NULL")" 6
check "a: study text verbatim" "$(q a.db "SELECT count(*) FROM runs r JOIN study_texts t ON
  t.text_id = r.study_text_id WHERE length(CAST(t.text AS BLOB)) = $(wc -c < six.toml)")" 6
check "a: points registered" "$(q a.db "SELECT count(*) FROM points WHERE study = 'six'")" 6
check "a: time series rows" "$(q a.db "SELECT count(DISTINCT run_id) FROM timeseries")" 6
check "a: integrity" "$(integrity a.db)" ok

# --- b) again: nothing computed --------------------------------------------------
fingerprint() {
  q "$1" "SELECT group_concat(run_id || ':' || status || ':' || finished_utc || ':' || attempts, ' ')
    FROM (SELECT * FROM runs ORDER BY run_id)"
  q "$1" "SELECT (SELECT count(*) FROM timeseries), (SELECT count(*) FROM cracks),
    (SELECT count(*) FROM snapshots), (SELECT count(*) FROM points)"
}
before=$(fingerprint a.db)
"$fracmap" run six.toml --db a.db > b.out 2> b.err
check "b: exit code" "$?" 0
check "b: summary" "$(grep -c '6 already done, 0 done now' b.out)" 1
check "b: rows and stamps unchanged" "$(fingerprint a.db)" "$before"

# --- e) specimen cache -----------------------------------------------------------
check "e: one genesis for six points" "$(grep -c '^specimens: 1 generated, 0 loaded' a.out)" 1
check "e: one cache file" "$(ls a.db.cache/specimens/*.bin | wc -l)" 1
printf 'not a specimen' > "$(ls a.db.cache/specimens/*.bin)"
"$fracmap" run other.toml --db a.db > e1.out 2> e1.err
check "e: corrupt file: exit code" "$?" 0
check "e: corrupt file regenerated" \
  "$(grep -c '^specimens: 1 generated, 0 loaded.*1 corrupt cache file' e1.out)" 1
"$fracmap" run third.toml --db a.db > e2.out 2> e2.err
check "e: regenerated file is loaded" "$(grep -c '^specimens: 0 generated, 1 loaded' e2.out)" 1
check "e: expand --db" "$("$fracmap" expand six.toml --db a.db | tail -n +2 | awk '{print $NF}' | sort -u)" done
check "e: expand --db, missing file" \
  "$("$fracmap" expand six.toml --db missing.db | tail -n +2 | awk '{print $NF}' | sort -u)" pending
check "e: missing file not created" "$(ls missing.db* 2>/dev/null | wc -l)" 0

# Waits until the study in DB has at least one done and one running run.
wait_mid_study() {
  local db=$1 pid=$2
  for _ in $(seq 1 600); do
    if [[ -f $db ]]; then
      local d r
      d=$(q "$db" "SELECT count(*) FROM runs WHERE status = 'done'" 2>/dev/null)
      r=$(q "$db" "SELECT count(*) FROM runs WHERE status = 'running'" 2>/dev/null)
      if [[ ${d:-0} -ge 1 && ${r:-0} -ge 1 ]]; then return 0; fi
    fi
    kill -0 "$pid" 2>/dev/null || return 1
    sleep 0.05
  done
  return 1
}

# --- c) kill -9 mid-study, f) readers while it runs ------------------------------
"$fracmap" run seeds.toml --db c.db -j1 > c1.out 2> c1.err &
pid=$!
if wait_mid_study c.db $pid; then
  "$fracmap" status --db c.db > f.out 2>&1
  check "f: status while running" "$?" 0
  "$fracmap" query --db c.db "SELECT run_id, status FROM runs" > /dev/null 2>&1
  check "f: query while running" "$?" 0
  kill -9 $pid
  wait $pid 2>/dev/null
  check "c: left running" "$(q c.db "SELECT count(*) FROM runs WHERE status = 'running'")" 1
  stamps="SELECT run_id || ' ' || finished_utc FROM runs WHERE status = 'done' ORDER BY run_id"
  q c.db "$stamps" > done_before.txt
  "$fracmap" run seeds.toml --db c.db -j1 > c2.out 2> c2.err
  check "c: rerun exit code" "$?" 0
  check "c: stale run noticed" "$(grep -c "1 run(s) left 'running'" c2.err)" 1
  check "c: all done" "$(q c.db "SELECT count(*) FROM runs WHERE status = 'done'")" 5
  check "c: no run lost or doubled" "$(q c.db "SELECT count(*), count(DISTINCT run_id) FROM runs")" 5,5
  check "c: one time series per run" \
    "$(q c.db "SELECT count(*), count(DISTINCT run_id) FROM timeseries")" 5,5
  q c.db "$stamps" > done_after.txt
  check "c: runs done before the kill untouched" \
    "$(comm -23 done_before.txt done_after.txt | wc -l) $(wc -l < done_before.txt)" "0 $(grep -c . done_before.txt)"
  check "c: killed run retried once" "$(q c.db "SELECT count(*) FROM runs WHERE attempts = 2")" 1
  check "c: integrity" "$(integrity c.db)" ok
else
  echo "FAIL: c: never saw one run done and one running"; fail=1
fi

# --- d) one SIGINT ---------------------------------------------------------------
"$fracmap" run seeds.toml --db d.db -j1 > d1.out 2> d1.err &
pid=$!
if wait_mid_study d.db $pid; then
  kill -INT $pid
  wait $pid
  check "d: exit code after SIGINT" "$?" 130
  check "d: nothing left running" "$(q d.db "SELECT count(*) FROM runs WHERE status = 'running'")" 0
  check "d: running run recorded interrupted" \
    "$(q d.db "SELECT count(*) FROM runs WHERE status = 'interrupted' AND reason LIKE 'stopped by the user%'")" 1
  check "d: no new run started" "$(q d.db "SELECT count(*) FROM runs WHERE status = 'pending'")" \
    "$(( 5 - $(q d.db "SELECT count(*) FROM runs WHERE status IN ('done', 'interrupted')") ))"
  "$fracmap" run seeds.toml --db d.db -j1 > d2.out 2> d2.err
  check "d: rerun exit code" "$?" 0
  check "d: all done" "$(q d.db "SELECT count(*) FROM runs WHERE status = 'done'")" 5
  check "d: integrity" "$(integrity d.db)" ok
else
  echo "FAIL: d: never saw one run done and one running"; fail=1
fi

# --- g) determinism across -j and -t ---------------------------------------------
rows() {
  q "$1" "SELECT r.run_id, r.status, r.steps, r.particles, printf('%.17g', r.simulated_time_s) AS t,
    (SELECT count(*) FROM cracks c WHERE c.run_id = r.run_id) AS cracks,
    (SELECT group_concat(printf('%.17g %.17g %.17g %d %d', t.t_s, t.strain_J, t.kinetic_J,
       t.cracks_tensile, t.cracks_shear), ';') FROM timeseries t WHERE t.run_id = r.run_id) AS ts
    FROM runs r ORDER BY r.run_id"
}
"$fracmap" run six.toml --db g1.db -j1 -t1 > /dev/null 2>&1
check "g: -j1 -t1 exit code" "$?" 0
"$fracmap" run six.toml --db g2.db -j2 -t2 > /dev/null 2>&1
check "g: -j2 -t2 exit code" "$?" 0
check "g: threads recorded" "$(q g2.db "SELECT DISTINCT threads FROM runs")" 2
check "g: same rows per run id" "$(rows g2.db)" "$(rows g1.db)"
check "g: six runs compared" "$(rows g1.db | wc -l)" 6

# --- h) --points ------------------------------------------------------------------
"$fracmap" run six.toml --db h.db --points 1,4 --no-report > h1.out 2> h1.err
check "h: subset exit code" "$?" 0
check "h: subset done" "$(q h.db "SELECT sum(p.idx IN (1, 4)) || '/' || count(*) FROM points p
  JOIN runs r USING (run_id) WHERE r.status = 'done'")" 2/2
check "h: others pending" "$(q h.db "SELECT count(*) FROM runs WHERE status = 'pending'")" 4
check "h: summary" "$(grep -c '2 runs: 0 already done, 2 done now.*(4 more not selected by --points)' h1.out)" 1
"$fracmap" run six.toml --db h.db --points 6 > h2.out 2> h2.err
check "h: bad index exit code" "$?" 2
check "h: bad index message" "$(grep -c -- '--points 6: study six has no point 6; its points are 0-5' h2.err)" 1
"$fracmap" run six.toml --db h.db --no-report > h3.out 2> h3.err
check "h: the rest complete" "$(grep -c '6 runs: 2 already done, 4 done now' h3.out)" 1

exit $fail
