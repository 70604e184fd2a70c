#!/usr/bin/env bash
# The estimate printed before a run and the --max-wall budget (issue 19,
# docs/decisions/0027), on the tiny scene (about 1.5 s a run):
#   a) scene --json: the estimate's particles within 25 % and its steps
#      within a factor 2 of the run's own
#   b) scene: injection.duration_s = 1e9 is refused before anything runs by
#      the default budget (exit 2, the estimate and the ways out named); a
#      budget that is not a time is an input error naming the valid forms
#   c) run: a study estimated above --max-wall is refused, nothing run, its
#      runs left pending; without the budget it runs
#   d) run: once a run of the study is measured, the estimate of the next
#      ones (at its rate per estimated particle-step) is within a factor 3 of
#      their wall time
set -u
fracmap="${1:?usage: estimate_cli.sh FRACMAP SCENES_DIR}"
dir="${2:?usage: estimate_cli.sh FRACMAP SCENES_DIR}"
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
q() { query_db "$1" "$2"; }
# within A B F: A and B positive and within a factor F of each other
within() { python3 -c 'import sys; a, b, f = map(float, sys.argv[1:]); print("yes" if a > 0 and b > 0 and max(a / b, b / a) <= f else f"no ({a:g} vs {b:g})")' "$@"; }

# --- a) the scene's estimate against its run -----------------------------------------
"$fracmap" scene "$dir/tiny_lab.toml" --json > a.json 2> a.err
check "a: exit code" "$?" 0
read -r particles est_particles steps est_steps wall est_wall < <(python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
e = r["estimate"]
print(r["particles"], e["particles"], r["steps"], e["steps"], r["wall_s"], e["wall_s"])' a.json)
check "a: particles within 25 %" "$(within "$particles" "$est_particles" 1.25)" yes
check "a: steps within a factor 2" "$(within "$steps" "$est_steps" 2)" yes
echo "a: particles $particles (estimated $est_particles), steps $steps (estimated $est_steps), wall $wall s (estimated $est_wall s at the stated rate)"
"$fracmap" scene "$dir/tiny_lab.toml" > a.out 2> a2.err
check "a: the estimate on stderr before the run" "$(grep -c '^estimate: 1 run(s), .* particle-steps (largest [0-9]* particles x [0-9]* steps), about [0-9:]* (.* s) on 1 x 1 thread(s) at 1.5e+06 particle-steps/s, the stated constant' a2.err)" 1

# --- b) an absurd duration is refused before it starts --------------------------------
sed 's/^duration_ms = 1.2$/duration_s = 1e9/' "$dir/tiny_lab.toml" > long.toml
grep -q '^duration_s = 1e9$' long.toml || { echo "FAIL: b: the scene was not changed"; exit 1; }
start=$SECONDS
"$fracmap" scene long.toml > b.out 2> b.err
check "b: refused: exit code 2" "$?" 2
check "b: at once" "$(( SECONDS - start < 10 ))" 1
check "b: names the estimate, the budget and the ways out" \
  "$(grep -c '^refused: long.toml is estimated at more than 30 000 years, above --max-wall 7-00:00:00: 1 run(s), .* particle-steps (largest .* steps), .* Nothing was run. .*(--max-wall HH:MM:SS, 0 for none)$' b.err)" 1
check "b: nothing on stdout" "$(wc -c < b.out)" 0
"$fracmap" scene "$dir/tiny_lab.toml" --max-wall 1:30 > /dev/null 2> b2.err
check "b: a budget that is not a time: exit code 2" "$?" 2
check "b: names the valid forms" "$(grep -c "max-wall '1:30': expected HH:MM:SS, D-HH:MM:SS or a number of seconds (0: no budget)" b2.err)" 1

# --- c) run: refused above the budget, nothing run --------------------------------------
cat > tiny.toml <<EOF2
[study]
name = "tiny"
scene = "$dir/tiny_lab.toml"
fidelity = "draft"
seeds = [1, 2, 3, 4]
EOF2
# Four seeds of one cell: each run makes its own specimen, as the first did
# when the rate was measured. About 12 s each at the stated rate.
"$fracmap" run tiny.toml --db e.db --no-report --max-wall 00:00:01 > c.out 2> c.err
check "c: refused: exit code 2" "$?" 2
check "c: names the estimate and the budget" \
  "$(grep -c '^refused: study tiny is estimated at [0-9:]*, above --max-wall 00:00:01: 4 run(s), .*Nothing was run (the study is registered, its runs pending)' c.err)" 1
check "c: nothing ran" "$(q e.db "SELECT group_concat(status) FROM (SELECT DISTINCT status FROM runs)")" pending
"$fracmap" run tiny.toml --db e.db --no-report --points 0 > c2.out 2> c2.err
check "c: under the default budget it runs" "$?" 0
check "c: the estimate printed first" "$(head -n 2 c2.err | grep -c '^estimate: 1 run(s), ')" 1

# --- d) the measured rate: estimate against the next runs' wall time --------------------
"$fracmap" run tiny.toml --db e.db --no-report --points 1,2,3 > d.out 2> d.err
check "d: exit code" "$?" 0
check "d: the rate measured in the database" "$(grep -c '^estimate: 3 run(s), .* estimated particle-steps/s measured over 1 done run(s) of this study$' d.err)" 1
est=$(sed -n 's/^estimate: .*, about [0-9:-]* (\([0-9.e+-]*\) s) on .*/\1/p' d.err)
took=$(sed -n 's/^study tiny: 3 runs: .*; \([0-9.]*\) s$/\1/p' d.out)
# A factor 3: the machine is shared, and one run's wall time varies by 2x
# under load (6.5 to 13.4 s for three seeds of this cell, decision 0027).
check "d: estimate within a factor 3 of the wall time" "$(within "$est" "$took" 3)" yes
echo "d: 3 runs estimated at $est s from the first run's rate, took $took s"
exit "$fail"
