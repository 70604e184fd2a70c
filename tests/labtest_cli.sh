#!/usr/bin/env bash
# `fracmap labtest --test toughness`, `--test permeability` and `fracmap
# calibrate --seeds` on a small specimen: the JSON carries the toughness,
# the permeabilities and the per-seed values (UCS too: the lab sets have a
# UCS target).
set -euo pipefail
fracmap="${1:?usage: labtest_cli.sh FRACMAP}"
small=(--material lab --fidelity fast --width 0.08 --height 0.08)
out=$("$fracmap" labtest "${small[@]}" --test toughness --lateral 2 --json)
python3 - "$out" <<'PY'
import json, sys
d = json.loads(sys.argv[1])
assert d["status"] == "ok", d
assert d["fracture_toughness_Pa_m05"] > 0, d
assert abs(d["notch_half_length_m"] - 0.2 * 0.08) < 1e-12, d
assert "youngs_modulus_Pa" not in d, "only the toughness test was asked for"
PY
out=$("$fracmap" labtest "${small[@]}" --test permeability --sigma-x 8 --sigma-y 4 \
  --permeability-md 0.1 --json)
python3 - "$out" <<'PY'
import json, math, sys
d = json.loads(sys.argv[1])
assert d["status"] == "ok", d
for k in ("permeability_formula_m2", "permeability_m2", "permeability_x_m2", "permeability_y_m2",
          "unloaded_permeability_formula_m2", "unloaded_permeability_m2", "residual_aperture_m",
          "aperture_force_N", "permeability_md", "permeability_formula_md"):
    assert math.isfinite(d[k]) and d[k] > 0, (k, d)
assert abs(d["permeability_m2"] - 0.5 * (d["permeability_x_m2"] + d["permeability_y_m2"])) \
    <= 1e-12 * d["permeability_m2"], d
assert d["sigma_x_Pa"] == 8e6 and d["sigma_y_Pa"] == 4e6, d
assert abs(d["target_permeability_md"] - 0.1) < 1e-12, d
assert abs(d["wall_stress_x_Pa"] / 8e6 - 1) < 0.05, d
assert "youngs_modulus_Pa" not in d, "only the permeability test was asked for"
PY
out=$("$fracmap" calibrate "${small[@]}" --seeds 1,2 --iterations 1 --json) || true
python3 - "$out" <<'PY'
import json, sys
d = json.loads(sys.argv[1])
assert d["seeds"] == [1, 2], d
assert len(d["seed_tensile_strength_Pa"]) == 2, d
mean = sum(d["seed_tensile_strength_Pa"]) / 2
assert abs(mean - d["tensile_strength_Pa"]) <= 1e-9 * mean, d
# The lab set has a UCS target (28.5 MPa): each iteration measures UCS.
assert d["target_ucs_Pa"] == 28.5e6, d
assert len(d["seed_ucs_Pa"]) == 2, d
assert abs(sum(d["seed_ucs_Pa"]) / 2 - d["ucs_Pa"]) <= 1e-9 * d["ucs_Pa"], d
assert d["shear_ratio"] > 0, d
PY
# --ucs 0: no UCS target, so no compression test per iteration and the
# set's tau_c/sigma_c is kept.
out=$("$fracmap" calibrate "${small[@]}" --seeds 1 --iterations 2 --ucs 0 --json) || true
python3 - "$out" <<'PY'
import json, sys
d = json.loads(sys.argv[1])
assert d["target_ucs_Pa"] == 0 and d["seed_ucs_Pa"] == [], d
assert not d["ucs_limited"], d
assert abs(d["shear_ratio"] - 1.4412450294664132) < 1e-9, d
PY
# A bad notch is a usage error.
if "$fracmap" labtest "${small[@]}" --test toughness --notch 0.9 >/dev/null 2>&1; then
  echo "--notch 0.9 accepted"; exit 1
fi
echo "labtest_cli: ok"
