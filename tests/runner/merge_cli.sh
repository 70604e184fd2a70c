#!/usr/bin/env bash
# `fracmap merge` end to end on a tiny draft study (4 points, ~1.5 s a run):
#   a) shards made by `fracmap run --points ... --db shard.db` (sharing one
#      specimen cache, two of them at once) merge into a
#      database equal, run by run, to the one a local run makes
#   b) merging the same shards again changes nothing
#   c) a shard of another model version is refused, nothing of it merged
#   d) a shard whose results differ for a run id already merged is refused
#      whole: its new runs are not merged either
#   e) a missing file and a file that is not a fracmap database are refused
#   f) `slurm submit --dry-run` and `slurm status` without a cluster, and a
#      main database that numbers the study otherwise than its file
#   g) `slurm submit --seeds 2` into that main database: its script, run task
#      by task as SLURM runs it, makes shards numbered as the main database,
#      which merge into what the same commands make locally
set -u
fracmap="${1:?usage: merge_cli.sh FRACMAP TINY_SCENE}"
scene="${2:?usage: merge_cli.sh FRACMAP TINY_SCENE}"
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"
source "$(dirname "${BASH_SOURCE[0]}")/shard_dump.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
q() { query_db "$1" "$2"; }

cat > tiny.toml <<EOF2
[study]
name = "tiny"
scene = "$scene"
fidelity = "draft"
seeds = [1]
[axes]
theta_deg = [60, 90]
stress_MPa = [{ sigma_H = 2, sigma_h = 1 }, { sigma_H = 3, sigma_h = 1 }]
EOF2

"$fracmap" run tiny.toml --db local.db --no-report > local.out 2>&1
check "local run" "$?" 0
# Three shards sharing one specimen cache, as the tasks of a job array do:
# two start together (each may make the specimen and write it), the third
# reads the file they left.
"$fracmap" run tiny.toml --db s1.db --points 2 --cache cache --no-report > s1.out 2>&1 &
pid1=$!
"$fracmap" run tiny.toml --db s2.db --points 3 --cache cache --no-report > s2.out 2>&1
check "shard 2" "$?" 0
wait "$pid1"
check "shard 1" "$?" 0
"$fracmap" run tiny.toml --db s0.db --points 0,1 --cache cache --no-report > s0.out 2>&1
check "shard 0" "$?" 0
check "shared cache: one file, no temporary left" "$(ls cache | sed 's/^[0-9a-f]*\.bin$/KEY.bin/')" KEY.bin
check "shared cache: shard 0 loaded it" "$(grep -c '^specimens: 0 generated, 1 loaded from cache' s0.out)" 1
echo "specimens made by the two concurrent shards: $(grep -h '^specimens:' s1.out s2.out | grep -c '1 generated')"
check "shard 0: 2 of 4 done" "$(q s0.db "SELECT count(*) FROM runs WHERE status = 'done'")" 2

# --- a) merged equals local ----------------------------------------------------
"$fracmap" merge s0.db s1.db s2.db --db merged.db > m1.out 2> m1.err
check "a: exit code" "$?" 0
check "a: summary" "$(tail -n 1 m1.out)" \
  "merge into merged.db: 4 run(s) merged, 0 skipped, 0 of 3 shard(s) refused"
check "a: study added once" "$(grep -c 'studies added: tiny' m1.out)" 1
scene_sql="FROM studies s JOIN study_texts t ON t.text_id = s.scene_text_id WHERE s.name = 'tiny'"
check "a: the study's scene file stored" "$(q local.db "SELECT length(CAST(t.text AS BLOB)) $scene_sql")" "$(wc -c < "$scene" | tr -d ' ')"
check "a: the study's scene file came with it" "$(q merged.db "SELECT hex(t.text) $scene_sql")" "$(q local.db "SELECT hex(t.text) $scene_sql")"
check "a: shard 0 leaves its 2 pending runs" "$(grep -c '^s0.db: 2 merged, 0 skipped (already in merged.db), 2 not done' m1.out)" 1
dump_results local.db > local.dump
dump_results merged.db > merged.dump
check "a: 4 done runs with results" "$(q merged.db "SELECT count(*) FROM runs r JOIN run_results USING (run_id) WHERE r.status = 'done'")" 4
check "a: outcomes stored" "$(q merged.db "SELECT count(*) FROM outcomes")" 4
check "a: the dump holds the 106 cracks" "$(grep -c ',tensile,\|,shear,' local.dump)" 106
check "a: merged = local, run by run" "$(cmp -s local.dump merged.dump && echo same || diff local.dump merged.dump | head -5)" same
check "a: provenance kept" "$(q merged.db "SELECT count(*) FROM runs WHERE host <> '' AND wall_s > 0 AND
  study = 'tiny' AND study_text_id IS NOT NULL AND attempts = 1")" 4
check "a: integrity" "$(q merged.db "PRAGMA integrity_check")" ok
check "a: foreign keys" "$(q merged.db "PRAGMA foreign_key_check" | wc -l)" 0
check "a: status reads it" "$("$fracmap" status --db merged.db | grep -c '^tiny  *4  *4 ')" 1

# --- b) again: nothing changes -------------------------------------------------
dump_all merged.db > before.dump
"$fracmap" merge s0.db s1.db s2.db --db merged.db > m2.out 2>&1
check "b: exit code" "$?" 0
check "b: summary" "$(tail -n 1 m2.out)" \
  "merge into merged.db: 0 run(s) merged, 4 skipped, 0 of 3 shard(s) refused"
dump_all merged.db > after.dump
check "b: the dump is not empty" "$(wc -l < before.dump | awk '$1 > 100 {print "long"}')" long
check "b: every row as it was" "$(cmp -s before.dump after.dump && echo same)" same

# --- c) another model version ----------------------------------------------------
cp s1.db other.db
sqlite3 other.db "UPDATE runs SET model_version = 'other-model' WHERE status = 'done'"
"$fracmap" merge other.db --db fresh.db > c.out 2> c.err
check "c: exit code" "$?" 1
check "c: reason" "$(grep -c "refused: other.db: 1 done run(s) of model version 'other-model'" c.err)" 1
check "c: nothing merged" "$(q fresh.db "SELECT count(*) FROM runs")" 0

# --- d) conflicting results: the shard is refused whole --------------------------
"$fracmap" merge s1.db --db fresh.db > d0.out 2>&1
check "d: fresh has one run" "$(q fresh.db "SELECT count(*) FROM runs WHERE status = 'done'")" 1
conflict_id=$(q s1.db "SELECT run_id FROM runs WHERE status = 'done'")
cp local.db conflict.db
sqlite3 conflict.db "UPDATE outcomes SET slip_m = slip_m + 1e-6 WHERE run_id = '$conflict_id'"
dump_all fresh.db > d_before.dump
"$fracmap" merge conflict.db --db fresh.db > d.out 2> d.err
check "d: exit code" "$?" 1
check "d: names the run" "$(grep -c "refused: conflict.db: 1 run(s) done in both with different results, first $conflict_id" d.err)" 1
dump_all fresh.db > d_after.dump
check "d: its 3 new runs not merged" "$(cmp -s d_before.dump d_after.dump && echo same)" same
# The same shard merges into a database without that run.
"$fracmap" merge conflict.db --db other_main.db > d2.out 2>&1
check "d: merges elsewhere" "$?" 0

# --- e) files that are not shards ------------------------------------------------
echo "not a database" > junk.db
"$fracmap" merge junk.db missing.db s1.db --db merged.db > e.out 2> e.err
check "e: exit code" "$?" 1
check "e: junk refused" "$(grep -c '^refused: junk.db: .*not a database' e.err)" 1
check "e: missing refused" "$(grep -c '^refused: missing.db: not found' e.err)" 1
check "e: the good one still read" "$(tail -n 1 e.out)" \
  "merge into merged.db: 0 run(s) merged, 1 skipped, 2 of 3 shard(s) refused"

# --- f) fracmap slurm without a cluster: the dry run and the errors ----------------
"$fracmap" slurm submit tiny.toml --db none.db --runs-per-task 3 --dry-run > f.sh 2> f.err
check "f: dry run exit code" "$?" 0
check "f: 4 runs in 2 tasks" "$(grep -c '^#SBATCH --array=0-1$' f.sh) $(sed -n '/^points=(/,/^)/p' f.sh | tr -d ' \n')" "1 points=(0,1,23)"
check "f: nothing created" "$(ls -d none.db* 2> /dev/null | wc -l)" 0
"$fracmap" slurm submit tiny.toml --db merged.db --dry-run > f2.out 2>&1
check "f: all done: nothing to submit" "$(grep -c '^nothing to submit' f2.out)" 1
"$fracmap" slurm status --db missing.db > /dev/null 2>&1
check "f: status of a missing database is an input error" "$?" 2
check "f: no submissions" "$("$fracmap" slurm status --db merged.db)" "no SLURM submissions recorded in $work/merged.db"
check "f: dry run with --seeds 2: 8 runs, the new seeds numbered 4-7" \
  "$("$fracmap" slurm submit tiny.toml --db none.db --seeds 2 --runs-per-task 4 --dry-run 2> /dev/null |
     sed -n '/^points=(/,/^)/p' | tr -d ' \n')" "points=(0,1,2,34,5,6,7)"
check "f: still nothing created" "$(ls -d none.db* 2> /dev/null | wc -l)" 0
# A main database that numbered the study otherwise (its file had only theta
# 90, so those points are 0-1 there and 2-3 in tiny.toml): the tasks get the
# main database's numbers, whatever order the file has now.
sed 's/^theta_deg = \[60, 90\]/theta_deg = [90]/' tiny.toml > tiny90.toml
"$fracmap" run tiny90.toml --db renum.db --no-report > renum.out 2>&1
check "f: the renumbered main database" "$?" 0
"$fracmap" slurm submit tiny.toml --db renum.db --dry-run > f3.sh 2> f3.err
check "f: numbered otherwise: submitted with its numbers" "$? $(sed -n '/^points=(/,/^)/p' f3.sh | tr -d ' \n')" \
  "0 points=(23)"
check "f: the shards start from the numbering" "$(grep -c '^  cp -- .*/renum.db.shards/submit-1-[0-9]*\.points\.db' f3.sh)" 1

# --- g) --seeds into that database, the tasks run as SLURM runs them --------------
# Without sbatch in PATH the submission fails after writing the main
# database's points, the numbering database and the script; each array task
# is then that script with SLURM's two variables set.
PATH=/nonexistent "$fracmap" slurm submit tiny.toml --db renum.db --seeds 2 --runs-per-task 3 > g.out 2> g.err
check "g: no sbatch: runtime error" "$? $(grep -c 'cannot run sbatch' g.err)" "1 1"
check "g: 4 seeds added" "$(grep -c '^4 point(s) added by --seeds 2' g.err)" 1
check "g: main database numbers: seed 2 after the file's new cells" \
  "$(q renum.db "SELECT group_concat(point || ':' || seed, ' ')
     FROM (SELECT DISTINCT point, seed FROM interaction_map WHERE study = 'tiny' ORDER BY point)")" "0:1 1:1 2:1 3:1 4:2 5:2 6:2 7:2"
script=$(ls renum.db.shards/submit-1-*.sh)
check "g: 6 runs in 2 tasks" "$(sed -n '/^points=(/,/^)/p' "$script" | tr -d ' \n')" "points=(2,3,45,6,7)"
for task in 0 1; do
  SLURM_ARRAY_JOB_ID=77 SLURM_ARRAY_TASK_ID=$task bash "$script" > "task$task.log" 2>&1
  check "g: task $task" "$? $(cat renum.db.shards/77_$task.exit)" "0 0"
done
check "g: a shard numbers as the main database" \
  "$(q renum.db.shards/77_1.db "SELECT group_concat(idx || ':' || run_id) FROM (SELECT * FROM points ORDER BY idx)")" \
  "$(q renum.db "SELECT group_concat(idx || ':' || run_id) FROM (SELECT * FROM points WHERE study = 'tiny' ORDER BY idx)")"
check "g: task 1 ran its three points" "$(q renum.db.shards/77_1.db "SELECT group_concat(idx, ' ') FROM (SELECT p.idx FROM runs r
  JOIN points p USING (run_id) WHERE r.status = 'done' ORDER BY p.idx)")" "5 6 7"
"$fracmap" merge renum.db.shards/77_*.db --db renum.db > g_merge.out 2>&1
check "g: merge" "$? $(tail -n 1 g_merge.out)" "0 merge into renum.db: 6 run(s) merged, 0 skipped, 0 of 2 shard(s) refused"
# The same history locally: theta 90, then the whole file with --seeds 2.
"$fracmap" run tiny90.toml --db renum_local.db --no-report > g_l1.out 2>&1 &&
  "$fracmap" run tiny.toml --db renum_local.db --seeds 2 --no-report > g_l2.out 2>&1
check "g: local runs" "$?" 0
dump_results renum_local.db > renum_local.dump
dump_results renum.db > renum.dump
check "g: merged = local, run by run and number by number" \
  "$(cmp -s renum_local.dump renum.dump && echo same || diff renum_local.dump renum.dump | head -5)" same
"$fracmap" merge s1.db --db merged.db --help | grep -q "idempotent\|twice changes nothing"
check "help text" "$?" 0
exit "$fail"
