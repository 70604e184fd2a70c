#!/usr/bin/env bash
# `fracmap slurm` on a real single-node SLURM cluster started here: munged
# with the packaged key, slurmctld and slurmd on 127.0.0.1 from a slurm.conf
# generated in a temporary folder (accounting off), stopped by their pid
# files at the end. A tiny draft study of 6 points goes out as a job array
# of 3 tasks x 2 runs; task 2 is cancelled mid-run (scancel), `slurm status`
# reports it, `slurm resubmit` runs its runs again; the shards are merged
# and the main database equals, run by run, the one a local `fracmap run`
# makes; a second merge changes nothing. Then `submit --seeds 2` gives every
# cell a second seed (numbered in MAIN first); its shards merge into what a
# local `run --seeds 2` makes. Daemons that cannot start are a failure with
# the reason, never a skip.
set -u
fracmap="${1:?usage: slurm_cluster.sh FRACMAP TINY_SCENE}"
scene="${2:?usage: slurm_cluster.sh FRACMAP TINY_SCENE}"
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"
source "$(dirname "${BASH_SOURCE[0]}")/shard_dump.sh"
t_start=$SECONDS
die() { echo "FAIL: $*"; exit 1; }
for tool in munged slurmctld slurmd sbatch squeue scancel sinfo python3; do
  command -v "$tool" > /dev/null || die "$tool is not installed (scripts/install_deps.sh installs slurm-wlm and munge)"
done
[[ $(id -u) -eq 0 ]] || die "slurmd must run as root to start job steps; run this test as root"
key=/etc/munge/munge.key
[[ -r "$key" ]] || die "no readable munge key at $key (the munge package creates it)"

work=$(mktemp -d /tmp/fracmap-slurm.XXXXXX)
chmod 755 "$work"
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/log"
chmod 755 "$work/munge"
stop_daemons() {
  local f pid
  # Jobs of this cluster (SLURM_CONF is ours) end before their daemons do.
  if [[ -s "$work/slurmctld.pid" ]]; then
    scancel --quiet --user="$(id -un)" 2> /dev/null
    for _ in $(seq 50); do
      [[ -z "$(squeue --noheader --format=%i 2> /dev/null)" ]] && break
      sleep 0.1
    done
  fi
  for f in slurmd slurmctld munged; do
    [[ -s "$work/$f.pid" ]] || continue
    pid=$(cat "$work/$f.pid")
    kill "$pid" 2> /dev/null
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2> /dev/null
  done
}
trap 'stop_daemons; rm -rf "$work"' EXIT
cd "$work" || exit 1
show_logs() { tail -n 15 "$work"/log/*.log; }

read -r ctld_port d_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
node=$(hostname -s)
cat > slurm.conf <<EOF2
ClusterName=fracmaptest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/munge.socket.2
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MailProg=/bin/true
ReturnToService=2
KillWait=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF2
export SLURM_CONF="$work/slurm.conf"

munged --force --socket="$work/munge/munge.socket.2" --key-file="$key" \
  --pid-file="$work/munged.pid" --seed-file="$work/munge/seed" --log-file="$work/log/munged.log" \
  || { show_logs; die "munged did not start"; }
slurmctld -c -f "$SLURM_CONF" || { show_logs; die "slurmctld did not start"; }
slurmd -f "$SLURM_CONF" || { show_logs; die "slurmd did not start"; }
for _ in $(seq 150); do
  [[ "$(sinfo --noheader --format=%T 2> /dev/null)" == idle ]] && break
  sleep 0.2
done
[[ "$(sinfo --noheader --format=%T 2> /dev/null)" == idle ]] ||
  { sinfo; show_logs; die "the node did not come up idle within 30 s"; }
echo "ok: single-node SLURM up in $((SECONDS - t_start)) s ($(sinfo --version))"

q() { query_db "$1" "$2"; }
# Waits until array job $1 has no task pending or running (at most $2 s).
wait_job() {
  local left
  for _ in $(seq $(($2 * 5))); do
    left=$(squeue --noheader --array --jobs="$1" --states=PENDING,RUNNING,CONFIGURING,COMPLETING --format=%i 2> /dev/null | wc -l)
    [[ $left -eq 0 ]] && return 0
    sleep 0.2
  done
  squeue --array; show_logs
  return 1
}

cat > six.toml <<EOF2
[study]
name = "six"
scene = "$scene"
fidelity = "draft"
seeds = [1]
[axes]
theta_deg = [30, 60, 90]
stress_MPa = [{ sigma_H = 2, sigma_h = 1 }, { sigma_H = 3, sigma_h = 1 }]
EOF2

# --- dry run: the script, nothing recorded ---------------------------------------
"$fracmap" slurm submit six.toml --db main.db --runs-per-task 2 --time 00:10:00 --dry-run > dry.sh 2> dry.err
check "dry run: exit code" "$?" 0
check "dry run: an array of 3 tasks" "$(grep -c '^#SBATCH --array=0-2$' dry.sh)" 1
check "dry run: time limit" "$(grep -c '^#SBATCH --time=00:10:00$' dry.sh)" 1
check "dry run: a shard per task" "$(grep -cF -- '--db "$shard".db --points "${points[$SLURM_ARRAY_TASK_ID]}"' dry.sh)" 1
check "dry run: no database" "$([[ -e main.db ]] && echo exists || echo none)" none
bash -n dry.sh
check "dry run: bash reads it" "$?" 0

# --- submit ------------------------------------------------------------------------
"$fracmap" slurm submit six.toml --db main.db --runs-per-task 2 > submit.out 2> submit.err
check "submit: exit code" "$?" 0
job=$(sed -n 's/^submitted job \([0-9]*\) .*/\1/p' submit.out)
[[ -n "$job" ]] || { cat submit.out submit.err; die "no job id"; }
check "submit: recorded" "$(q main.db "SELECT count(*) FROM slurm_submissions WHERE job_id = '$job' AND tasks = 3")" 1
check "submit: the runs each task owns" "$(q main.db "SELECT group_concat(n, ' ') FROM (SELECT count(*) AS n
  FROM slurm_task_runs GROUP BY task ORDER BY task)")" "2 2 2"
check "submit: exact commands" "$(q main.db "SELECT count(*) FROM slurm_tasks WHERE command LIKE '% run %six.toml%--points %'")" 3
check "submit: study registered" "$(q main.db "SELECT count(*) FROM points WHERE study = 'six'")" 6

# Task 2 waits for a free CPU; cancel it as soon as it runs.
state=""
for _ in $(seq 600); do
  state=$(squeue --noheader --array --jobs="${job}_2" --states=all --format=%T 2> /dev/null)
  [[ "$state" == RUNNING || "$state" == COMPLETED ]] && break
  sleep 0.1
done
check "task 2 running before the cancel" "$state" RUNNING
sleep 0.5
scancel "${job}_2"
echo "ok: task 2 cancelled at $((SECONDS - t_start)) s"
wait_job "$job" 120 || die "job $job did not finish in 120 s"
echo "ok: job $job over at $((SECONDS - t_start)) s"
"$fracmap" slurm status --db main.db > status1.out 2>&1
check "status: exit code" "$?" 0
check "status: tasks 0 and 1 done in their shards" "$(grep -c " job ${job}_[01]  done in shard" status1.out)" 4
# SLURM signals the script and fracmap together: the script may or may not
# live to write the exit code.
cancelled=$(grep -cE " job ${job}_2  failed: task (CANCELLED without an exit code|exit code [0-9]+ \(CANCELLED\)), log .*/${job}_2\.log" status1.out)
check "status: the cancelled task's runs failed, with the log" "$((cancelled >= 1))" 1
check "status: its other runs done in its shard" "$(grep -c " job ${job}_2  done in shard" status1.out)" "$((2 - cancelled))"

# --- resubmit ------------------------------------------------------------------------
"$fracmap" slurm resubmit --db main.db > resubmit.out 2> resubmit.err
check "resubmit: exit code" "$?" 0
job2=$(sed -n 's/^submitted job \([0-9]*\) .*/\1/p' resubmit.out)
[[ -n "$job2" ]] || { cat resubmit.out resubmit.err; die "no job id from resubmit"; }
check "resubmit: only the cancelled runs" "$(q main.db "SELECT count(*) FROM slurm_task_runs r JOIN
  slurm_submissions s USING (submission) WHERE s.job_id = '$job2' AND s.resubmit_of = 1")" "$cancelled"
wait_job "$job2" 120 || die "job $job2 did not finish in 120 s"
echo "ok: job $job2 over at $((SECONDS - t_start)) s"
"$fracmap" slurm status --db main.db > status2.out 2>&1
check "status: all done in shards" "$(tail -n 3 status2.out | grep -c 'submitted run(s):  merged 0  done in shard 6  running 0  pending 0  failed 0  lost 0')" 1

# --- merge and compare with a local run -------------------------------------------
"$fracmap" merge main.db.shards/*.db --db main.db > merge1.out 2>&1
check "merge: exit code" "$?" 0
check "merge: 6 runs" "$(tail -n 1 merge1.out | grep -c ': 6 run(s) merged, 0 skipped, 0 of ')" 1
"$fracmap" slurm status --db main.db > status3.out 2>&1
check "status: all merged" "$(grep -c 'submitted run(s):  merged 6 ' status3.out)" 1
"$fracmap" run six.toml --db local.db --no-report > local.out 2>&1
check "local run" "$?" 0
dump_results local.db > local.dump
dump_results main.db > main.dump
check "merged = local, run by run" "$(cmp -s local.dump main.dump && echo same || diff local.dump main.dump | head -5)" same
check "classes stored" "$(q main.db "SELECT count(*) FROM outcomes")" 6
dump_all main.db > before.dump
"$fracmap" merge main.db.shards/*.db --db main.db > merge2.out 2>&1
dump_all main.db > after.dump
check "merge again: nothing changes" "$(cmp -s before.dump after.dump && echo same)" same
check "merge again: all skipped" "$(tail -n 1 merge2.out | grep -c ': 0 run(s) merged, 6 skipped, 0 of ')" 1
"$fracmap" slurm submit six.toml --db main.db > again.out 2>&1
check "submit again: nothing to do" "$(grep -c '^nothing to submit' again.out)" 1

# --- the shared specimen cache --------------------------------------------------------
check "one specimen file, no temporary left" "$(ls main.db.cache/specimens | sed 's/^[0-9a-f]*\.bin$/KEY.bin/')" KEY.bin
check "tasks loaded it" "$(( $(grep -h '^specimens:' main.db.shards/*.log | grep -vc ' 0 loaded') >= 1 ))" 1
# --- --seeds 2: every cell gets a second seed, numbered in MAIN first ---------------
"$fracmap" slurm submit six.toml --db main.db --seeds 2 --runs-per-task 3 --dry-run > seeds_dry.sh 2> seeds_dry.err
check "seeds dry run: the 6 new points, 2 tasks" "$? $(sed -n '/^points=(/,/^)/p' seeds_dry.sh | tr -d ' \n')" \
  "0 points=(6,7,89,10,11)"
check "seeds dry run: nothing recorded" "$(q main.db "SELECT count(*) FROM points WHERE study = 'six'")" 6
"$fracmap" slurm submit six.toml --db main.db --seeds 2 --runs-per-task 3 > seeds.out 2> seeds.err
check "seeds: exit code" "$?" 0
job3=$(sed -n 's/^submitted job \([0-9]*\) .*/\1/p' seeds.out)
[[ -n "$job3" ]] || { cat seeds.out seeds.err; die "no job id for --seeds 2"; }
check "seeds: registered in MAIN before the tasks run" "$(q main.db "SELECT count(*) FROM points WHERE study = 'six'")" 12
check "seeds: the tasks own points 6-11" "$(q main.db "SELECT group_concat(point, ' ') FROM (SELECT r.point FROM
  slurm_task_runs r JOIN slurm_submissions s USING (submission) WHERE s.job_id = '$job3' ORDER BY r.point)")" \
  "6 7 8 9 10 11"
wait_job "$job3" 120 || die "job $job3 did not finish in 120 s"
echo "ok: job $job3 (--seeds 2) over at $((SECONDS - t_start)) s"
"$fracmap" merge main.db.shards/"$job3"_*.db --db main.db > merge3.out 2>&1
check "seeds: merge" "$? $(tail -n 1 merge3.out | grep -c ': 6 run(s) merged, 0 skipped, 0 of 2 ')" "0 1"
"$fracmap" run six.toml --db local.db --seeds 2 --no-report > local2.out 2>&1
check "seeds: local run --seeds 2" "$?" 0
dump_results local.db > local2.dump
dump_results main.db > main2.dump
check "seeds: merged = local run --seeds 2, run by run and number by number" \
  "$(cmp -s local2.dump main2.dump && echo same || diff local2.dump main2.dump | head -5)" same
check "seeds: 12 classes stored" "$(q main.db "SELECT count(*) FROM outcomes")" 12
"$fracmap" slurm submit six.toml --db main.db --seeds 2 > again2.out 2>&1
check "seeds: submit again: nothing to do" "$(grep -c '^nothing to submit' again2.out)" 1
echo "slurm_cluster: $((SECONDS - t_start)) s"
exit "$fail"
