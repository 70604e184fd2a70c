#!/usr/bin/env bash
# `fracmap labtest --test toughness` and `fracmap calibrate --seeds` on a
# small specimen: the JSON carries the toughness and the per-seed values.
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
out=$("$fracmap" calibrate "${small[@]}" --seeds 1,2 --iterations 1 --json) || true
python3 - "$out" <<'PY'
import json, sys
d = json.loads(sys.argv[1])
assert d["seeds"] == [1, 2], d
assert len(d["seed_tensile_strength_Pa"]) == 2, d
mean = sum(d["seed_tensile_strength_Pa"]) / 2
assert abs(mean - d["tensile_strength_Pa"]) <= 1e-9 * mean, d
PY
# A bad notch is a usage error.
if "$fracmap" labtest "${small[@]}" --test toughness --notch 0.9 >/dev/null 2>&1; then
  echo "--notch 0.9 accepted"; exit 1
fi
echo "labtest_cli: ok"
