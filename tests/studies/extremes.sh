#!/usr/bin/env bash
# studies/extremes.toml end to end (issue 8): every run either completes
# with finite fields and closing mass and energy balances, or stops with a
# clear numerical reason; nothing non-finite is stored; none hangs (ctest
# TIMEOUT). Usage: extremes.sh FRACMAP STUDY
set -u
fracmap="${1:?usage: extremes.sh FRACMAP STUDY}"
study="${2:?}"
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
db="$work/extremes.db"
"$fracmap" run "$study" --db "$db" -j 2 -t 1 --no-report >"$work/out" 2>&1
rc=$?
if [[ $rc -ne 0 && $rc -ne 1 ]]; then
  echo "fracmap run exited $rc"; tail -20 "$work/out"; exit 1
fi
q() { query_db "$db" "$1"; }
points=$("$fracmap" expand "$study" --format json | python3 -c 'import json,sys; print(len(json.load(sys.stdin)["points"]))')
check "every point has a run" "$(q "SELECT count(*) FROM runs")" "$points"
check "every run ended (done or failed)" "$(q "SELECT count(*) FROM runs WHERE status NOT IN ('done','failed')")" "0"
check "failed runs say why" "$(q "SELECT count(*) FROM runs WHERE status='failed' AND (reason IS NULL OR reason='')")" "0"
check "done runs have an outcome" \
  "$(q "SELECT count(*) FROM runs r WHERE status='done' AND NOT EXISTS (SELECT 1 FROM outcomes o WHERE o.run_id=r.run_id)")" "0"
check "fluid mass closes (< 1e-9) on every done run" \
  "$(q "SELECT count(*) FROM outcomes o JOIN runs r USING (run_id) WHERE r.status='done' AND (mass_balance_error IS NULL OR abs(mass_balance_error) >= 1e-9)")" "0"
check "energy closes (< 5 %) on every done run" \
  "$(q "SELECT count(*) FROM outcomes o JOIN runs r USING (run_id) WHERE r.status='done' AND (energy_balance_error IS NULL OR abs(energy_balance_error) >= 0.05)")" "0"
check "finite pressures and volumes" \
  "$(q "SELECT count(*) FROM outcomes WHERE max_pressure_Pa IS NULL OR injected_volume_m3 IS NULL OR breakdown_pressure_Pa IS NULL")" "0"
check "finite time series" \
  "$(q "SELECT count(*) FROM timeseries WHERE injection_pressure_Pa IS NULL OR t_s IS NULL OR injected_volume_m3 IS NULL")" "0"
check "integrity" "$(q "PRAGMA integrity_check")" "ok"
echo "runs by status:"; q "SELECT status, count(*) FROM runs GROUP BY status"
q "SELECT r.run_id, r.status, r.reason FROM runs r WHERE r.status='failed'"
exit $fail
