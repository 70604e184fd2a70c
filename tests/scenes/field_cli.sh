#!/usr/bin/env bash
# `fracmap scene --json` on the field scene at the draft fidelity (issue
# 21): the run completes with the fluid mass kept to round-off, every field
# figure is present and finite, events are counted by type and tabulated by
# magnitude, and the half-lengths are positive.
set -u
fracmap="${1:?usage: field_cli.sh FRACMAP SCENE}"
scene="${2:?}"
out=$("$fracmap" scene "$scene" --json) || { echo "scene failed: $out"; exit 1; }
python3 - "$out" <<'PY'
import json, math, sys
r = json.loads(sys.argv[1])
assert r["status"] == "ok", (r["status"], r["reason"])
assert r["mass_balance_error"] < 1e-9, r["mass_balance_error"]
assert r["cracks_tensile"] > 0, "the injection must break bonds"
f = r["field"]
for k in ("shear_share", "b_value", "b_sigma", "b_mc", "b_events", "half_length_cracks_m",
          "half_length_events_m", "half_length_fluid_m", "events_beyond_fault", "magnitudes"):
    assert k in f, "missing field." + k
n = r["events"]
assert n > 0, "no events"
assert r["events_shear"] + r["events_explosive"] + r["events_implosive"] == n
assert abs(f["shear_share"] - r["events_shear"] / n) < 1e-12
table = f["magnitudes"]
assert sum(b["count"] for b in table) == n, "the magnitude table holds every event"
assert table[0]["cumulative"] == n and all(a["cumulative"] >= b["cumulative"] for a, b in zip(table, table[1:]))
assert table[0]["mw"] <= r["mw_min"] + 0.05 and table[-1]["mw"] >= r["mw_max"] - 0.05
if f["b_value"] is None:
    assert f["b_events"] < 50, f["b_events"]  # too few events for a fit is said so
else:
    assert f["b_value"] > 0 and f["b_sigma"] > 0
assert f["half_length_cracks_m"] > 0 and f["half_length_events_m"] > 0
assert 0 <= f["events_beyond_fault"] <= n
for k, v in r.items():
    if isinstance(v, float):
        assert math.isfinite(v), k
print("field ok:", n, "events,", r["events_shear"], "shear; Mw", r["mw_min"], "to", r["mw_max"],
      "; half-lengths", f["half_length_cracks_m"], f["half_length_events_m"], f["half_length_fluid_m"], "m")
PY
