#!/usr/bin/env bash
# Runs `fracmap validate` on every tests/studies/broken/*.toml. Each must exit
# 2 (never crash) and print, for each of its leading lines
#   # expect: [FILE:]LINE:COL MESSAGE-PART
# a diagnostic "FILE:LINE:COL: ..." containing MESSAGE-PART. FILE defaults
# to the broken file itself and is otherwise relative to broken/.
set -u
fracmap="${1:?usage: broken_corpus.sh FRACMAP DIR}"
dir="${2:?usage: broken_corpus.sh FRACMAP DIR}/broken"
fail=0
count=0
for f in "$dir"/*.toml; do
  count=$((count + 1))
  err=$("$fracmap" validate "$f" 2>&1 >/dev/null)
  rc=$?
  if [[ $rc -ne 2 ]]; then
    echo "FAIL $f: exit $rc (expected 2)"; echo "$err"; fail=1; continue
  fi
  expects=0
  while IFS= read -r line; do
    [[ $line == "# expect: "* ]] || break
    expects=$((expects + 1))
    spec=${line#"# expect: "}
    loc=${spec%% *}
    msg=${spec#* }
    if [[ $loc == *:*:* ]]; then
      where="$dir/$loc"
    else
      where="$f:$loc"
    fi
    if ! grep -F -- "$where: " <<<"$err" | grep -qF -- "$msg"; then
      echo "FAIL $f: no diagnostic '$where: ...$msg...' in:"; echo "$err"; fail=1
    fi
  done < "$f"
  if [[ $expects -eq 0 ]]; then echo "FAIL $f: no '# expect:' line"; fail=1; fi
done
if [[ $count -lt 25 ]]; then echo "FAIL only $count broken files (want >= 25)"; fail=1; fi
[[ $fail -eq 0 ]] && echo "all $count broken files rejected at the expected line:col"
exit $fail
