# Dumps of a database for comparisons (sourced; needs query_db).
# dump_results DB: every stored result, run by run, without provenance
# (host, wall time, timestamps differ between machines and runs).
dump_results() {
  local db="$1" t
  query_db "$db" "SELECT run_id, status, simulated_time_s, steps, particles, model_version, study
                  FROM runs ORDER BY run_id"
  query_db "$db" "SELECT study, idx, axes_json, run_id FROM points ORDER BY study, idx"
  for t in run_results outcomes cracks events timeseries; do
    query_db "$db" "SELECT * FROM $t ORDER BY run_id, 2"
  done
  query_db "$db" "SELECT run_id, seq, time_s, kind, encoding, hex(payload) FROM snapshots ORDER BY run_id, seq"
}
# dump_all DB: every row of every table.
dump_all() {
  local db="$1" t
  for t in $(query_db "$db" "SELECT name FROM sqlite_schema WHERE type = 'table' ORDER BY name"); do
    query_db "$db" "SELECT * FROM \"$t\" ORDER BY 1, 2"
  done
}
