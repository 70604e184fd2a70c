#!/usr/bin/env bash
# Every tests/studies/good/*.toml and the shipped studies validate and expand.
set -u
fracmap="${1:?usage: good_files.sh FRACMAP TESTDIR STUDIESDIR}"
fail=0
for f in "$2"/good/*.toml "$3"/*.toml; do
  for cmd in validate expand; do
    if ! out=$("$fracmap" $cmd "$f" 2>&1); then echo "FAIL fracmap $cmd $f:"; echo "$out"; fail=1; fi
  done
done
exit $fail
