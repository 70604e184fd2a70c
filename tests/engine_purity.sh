#!/usr/bin/env bash
# Fails if a file under engine/ includes an I/O, TOML, SQLite or CLI header.
set -u
root="${1:?usage: engine_purity.sh ROOT}"
bad=$(grep -rnE '#[[:space:]]*include[[:space:]]*[<"](iostream|fstream|cstdio|stdio\.h|toml\+\+/[^>"]*|toml\.hpp|sqlite3\.h|CLI/[^>"]*|CLI11\.hpp)[>"]' "$root/engine")
if [[ -n "$bad" ]]; then
  echo "engine/ must stay pure; forbidden includes:"
  echo "$bad"
  exit 1
fi
echo "engine/ is free of I/O, TOML, SQLite and CLI headers"
