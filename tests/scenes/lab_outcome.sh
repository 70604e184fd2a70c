#!/usr/bin/env bash
# One end-to-end run of the laboratory scene (issue 5): the run completes,
# conserves fluid mass, and its pre-fracture gets the expected class.
# EXPECT is a class (cross, dilate, arrest, not_reached) or !CLASS.
set -u
fracmap="${1:?usage: lab_outcome.sh FRACMAP SCENE EXPECT}"
scene="${2:?}"
expect="${3:?}"
out=$("$fracmap" scene "$scene" --json)
rc=$?
if [[ $rc -ne 0 ]]; then echo "exit $rc: $out"; exit 1; fi
python3 - "$out" "$expect" <<'PY'
import json, sys
r, expect = json.loads(sys.argv[1]), sys.argv[2]
m = r["metrics"]
print(f"class {r['class']} ({r['subtype']}): reached {m['reached']} at {m['time_reached_s']} s, "
      f"far cracks {m['far_cracks']} reaching {m['far_reach_m']} m, tip cracks {m['tip_cracks']}, pressurised fraction "
      f"{m['pressurised_fraction']:.2f} at {m['pressurised_time_s']} s (final {m['final_pressurised_fraction']:.2f}), band tensile {m['band_tensile']} shear {m['band_shear']}; "
      f"breakdown {r['breakdown_pressure_Pa'] / 1e6:.2f} MPa, {r['cracks_tensile']} tensile and "
      f"{r['cracks_shear']} shear cracks, {r['wall_s']:.0f} s wall")
assert r["status"] == "ok", r["status"]
assert r["mass_balance_error"] < 1e-9, r["mass_balance_error"]
if expect.startswith("!"):
    assert r["class"] != expect[1:], f"class {r['class']}, expected anything but {expect[1:]}"
else:
    assert r["class"] == expect, f"class {r['class']}, expected {expect}"
PY
