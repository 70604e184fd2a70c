#!/usr/bin/env bash
# The fracmap command's exit codes: 0 success, 2 usage error.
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
exit $fail
