# Shared helpers of the shell tests (sourced). Needs $fracmap.
fail=0
check() {  # check DESCRIPTION ACTUAL EXPECTED
  if [[ "$2" != "$3" ]]; then
    echo "FAIL: $1: got '$2', expected '$3'"
    fail=1
  else
    echo "ok: $1"
  fi
}
# query_db DB SQL: the rows of SQL as CSV, without the header.
query_db() { "$fracmap" query --db "$1" --format csv "$2" | tail -n +2 | tr -d '\r'; }
