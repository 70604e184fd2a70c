#!/usr/bin/env bash
# Physically absurd runs end with a named status and reason (issue 19,
# engine/health.h), in `fracmap scene` and in the database `fracmap run`
# writes: 10^4 x the injection rate (overpressure), bonds that all break
# (specimen_disintegrated), a step budget too small (step_budget_exceeded).
set -u
fracmap="${1:?usage: absurd_runs.sh FRACMAP SCENES_DIR}"
dir="${2:?usage: absurd_runs.sh FRACMAP SCENES_DIR}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
# expect_scene NAME STATUS REASON-PART [fracmap scene options...]
expect_scene() {
  local scene=$1 status=$2 part=$3
  shift 3
  local out rc
  out=$("$fracmap" scene "$dir/$scene" --json "$@" 2>&1)
  rc=$?
  if [[ $rc -ne 1 ]]; then echo "FAIL $scene $*: exit $rc (expected 1)"; fail=1; fi
  if ! python3 - "$out" "$status" "$part" <<'PY'; then echo "FAIL $scene $*: $out"; fail=1; fi
import json, sys
r = json.loads(sys.argv[1])
assert r["status"] == sys.argv[2], r["status"]
assert sys.argv[3] in r["reason"], r["reason"]
print("ok:", r["status"], "-", r["reason"])
PY
}
expect_scene tiny_absurd_rate.toml overpressure "x (largest confining stress + bond tensile mean)"
expect_scene tiny_weak_bonds.toml specimen_disintegrated "of the bonds broken; the bound is 90%"
expect_scene tiny_lab.toml step_budget_exceeded "(budget 5000 steps)" --max-steps 5000

# The status reaches the database: failed, with the named cause as reason.
"$fracmap" run "$dir/tiny_absurd_rate.toml" --db "$tmp/r.db" >/dev/null 2>&1
got=$("$fracmap" query --db "$tmp/r.db" --format csv "SELECT status, substr(reason, 1, 12) FROM runs" 2>&1)
if ! grep -q "^failed,overpressure" <<<"$got"; then echo "FAIL run: runs row is '$got'"; fail=1; fi
[[ $fail -eq 0 ]] && echo "absurd runs named: overpressure, specimen_disintegrated, step_budget_exceeded; stored as failed"
exit $fail
