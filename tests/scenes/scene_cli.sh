#!/usr/bin/env bash
# `fracmap scene --json` on a tiny coupled scene: the run completes, breaks
# bonds, conserves fluid mass and reports every documented field. With a
# third argument `analysis`, the same scene again with an [analysis] table
# (scene settings of the event types and the classification) must change
# exactly what those settings govern.
set -u
fracmap="${1:?usage: scene_cli.sh FRACMAP SCENE [analysis]}"
scene="${2:?}"
ts=$(mktemp)
alt=$(mktemp --suffix=.toml)
trap 'rm -f "$ts" "$alt"' EXIT
out=$("$fracmap" scene "$scene" --json --profile --timeseries "$ts")
rc=$?
fail=0
if [[ $rc -ne 0 ]]; then echo "exit $rc: $out"; exit 1; fi
for key in particles steps simulated_time_s wall_s breakdown_pressure_Pa max_pressure_Pa \
           injected_volume_m3 mass_balance_error energy_balance_error cracks_tensile cracks_shear \
           cracks_in_prefracture status class subtype metrics events_shear events_explosive \
           events_implosive mw_min mw_max profile_s; do
  if ! grep -q "\"$key\":" <<<"$out"; then echo "missing field $key"; fail=1; fi
done
python3 - "$out" <<'PY' || fail=1
import json, sys
r = json.loads(sys.argv[1])
assert r["status"] == "ok", r["status"]
assert r["cracks_tensile"] > 0, "the injection must break bonds"
assert r["max_pressure_Pa"] > 1e6, r["max_pressure_Pa"]
assert 0 < r["breakdown_pressure_Pa"] <= r["max_pressure_Pa"]
assert r["mass_balance_error"] < 1e-9, r["mass_balance_error"]
assert r["class"] in ("cross", "dilate", "arrest", "not_reached"), r["class"]
assert r["injected_volume_m3"] > 0
print("scene ok:", r["class"], r["cracks_tensile"], "tensile cracks,", r["particles"], "particles")
PY
# The time series CSV: header, rows, injected time increasing to the duration.
python3 - "$ts" <<'PY' || fail=1
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) > 2, len(rows)
t = [float(r["t_s"]) for r in rows]
assert t == sorted(t) and t[0] == 0.0, t[:3]
# Finite at every sample; suction (below 0) is physical without fluid.cavitation.
assert all(math.isfinite(float(r["injection_pressure_Pa"])) for r in rows)
print("timeseries ok:", len(rows), "rows to", t[-1], "s")
PY
if [[ "${3:-}" == analysis ]]; then
  # No source can pass a type threshold of 1 (|R| <= 1), so every event is
  # shear; the clustering, and so the event count, stays.
  { cat "$scene"; printf '\n[analysis]\ntype_threshold = 1\ndilate_min_tensile = 1000000000\n'; } >"$alt"
  out2=$("$fracmap" scene "$alt" --json) || { echo "analysis run failed: $out2"; fail=1; }
  python3 - "$out" "$out2" <<'PY' || fail=1
import json, sys
a, b = json.loads(sys.argv[1]), json.loads(sys.argv[2])
events = lambda r: r["events_shear"] + r["events_explosive"] + r["events_implosive"]
assert events(a) > 0, "the scene must give events"
assert events(b) == events(a), (events(a), events(b))
assert b["events_explosive"] == 0 and b["events_implosive"] == 0, b
assert b["cracks_tensile"] == a["cracks_tensile"], "analysis settings must not change the physics"
assert b["class"] != "dilate", b["class"]
print("analysis ok:", events(b), "events, all shear at type_threshold 1; class", a["class"], "->", b["class"])
PY
fi
# A missing scene file is an input error.
"$fracmap" scene /nonexistent/scene.toml >/dev/null 2>&1
[[ $? -eq 2 ]] || { echo "missing file: expected exit 2"; fail=1; }
exit $fail
