#!/usr/bin/env bash
# The fracmap command's exit codes: 0 success, 1 runtime failure, 2 usage error.
set -u
fracmap="${1:?usage: cli_exit_codes.sh FRACMAP}"
fail=0
expect() {
  local want=$1; shift
  "$fracmap" "$@" >/dev/null 2>&1
  local got=$?
  if [[ $got -ne $want ]]; then echo "fracmap $*: exit $got, expected $want"; fail=1; fi
}
expect 0 --version
expect 0 --help
expect 2 --bogus
expect 2 no-such-subcommand
expect 2
# Streams that cannot be written (issue 19): an error in the exit code, never an abort.
got=$("$fracmap" --bogus 2>/dev/full >/dev/null; echo $?)
[[ $got -eq 2 ]] || { echo "fracmap --bogus 2>/dev/full: exit $got, expected 2"; fail=1; }
got=$("$fracmap" validate /nonexistent/study.toml 2>/dev/full >/dev/null; echo $?)
[[ $got -eq 2 ]] || { echo "fracmap validate missing 2>/dev/full: exit $got, expected 2"; fail=1; }
got=$("$fracmap" --version >/dev/full 2>/dev/null; echo $?)
[[ $got -eq 1 ]] || { echo "fracmap --version >/dev/full: exit $got, expected 1"; fail=1; }
# A --db in a folder that does not exist: exit 1 with a message, and no folder made.
study="$(dirname "${BASH_SOURCE[0]}")/../studies/zhou2008.toml"
gone="/tmp/fracmap-no-such-folder-$$"
got=$("$fracmap" run "$study" --db "$gone/sub/x.db" --no-report >/dev/null 2>&1; echo $?)
[[ $got -eq 1 ]] || { echo "fracmap run --db $gone/sub/x.db: exit $got, expected 1"; fail=1; }
[[ ! -e "$gone" ]] || { echo "fracmap run made $gone"; rm -rf "$gone"; fail=1; }
exit $fail
