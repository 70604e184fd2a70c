#!/usr/bin/env bash
# injection.until = "decided" (docs/decisions/0016): the tiny scene, 3 ms
# of injection, run once to its duration and once until decided. The
# decided run stops early, and since the class is the first evidence in
# time, it has the class, subtype and evidence times of the full run.
# (A scene without a pre-fracture cannot wait for a class: StudyUnits.)
set -u
fracmap="${1:?usage: until_decided.sh FRACMAP TINY_SCENE}"
scene="${2:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
sed 's/^duration_ms = .*/duration_ms = 3/; s/^snapshot_times_ms = .*/snapshot_times_ms = [0.6]/' "$scene" > "$work/full.toml"
{ cat "$work/full.toml"; } | sed 's/^duration_ms = 3/duration_ms = 3\nuntil = "decided"/' > "$work/decided.toml"
full=$("$fracmap" scene "$work/full.toml" --json) || { echo "full run failed: $full"; exit 1; }
decided=$("$fracmap" scene "$work/decided.toml" --json) || { echo "decided run failed: $decided"; exit 1; }
python3 - "$full" "$decided" <<'PY' || fail=1
import json, sys
a, b = json.loads(sys.argv[1]), json.loads(sys.argv[2])
assert a["status"] == b["status"] == "ok", (a["status"], b["status"])
assert a["class"] in ("cross", "dilate", "arrest"), "the scene must decide: " + a["class"]
assert a["decided_at_s"] is None, a["decided_at_s"]
t = b["decided_at_s"]
assert t is not None and t < 3e-3, t
assert b["metrics"]["settled"], b["metrics"]
assert (b["class"], b["subtype"]) == (a["class"], a["subtype"]), (a["class"], b["class"])
for k in ("decision_time_s", "time_reached_s", "dilation_time_s", "arrest_time_s"):
    assert b["metrics"][k] == a["metrics"][k], (k, a["metrics"][k], b["metrics"][k])
if a["class"] == "cross":
    assert b["metrics"]["breakout_time_s"] == a["metrics"]["breakout_time_s"]
assert b["steps"] < a["steps"], (a["steps"], b["steps"])
assert b["cracks_tensile"] <= a["cracks_tensile"]
assert b["mass_balance_error"] < 1e-9
print(f"until decided ok: {a['class']} ({a['subtype']}) at {a['metrics']['decision_time_s']} s; "
      f"stopped at {t} s, {b['steps']} of {a['steps']} steps")
PY
exit $fail
