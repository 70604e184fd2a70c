#!/usr/bin/env bash
# A field study whose `scene` is a scene file, not a preset (docs/decisions/
# 0033): `fracmap run` stores the scene file verbatim beside the study
# (schema 8), and `fracmap report` finds the preset it starts from
# (bonner-field) and draws the field section with its table against the
# record. A database whose study lost its scene file (as one registered
# before schema 8) gets a note instead of a silent omission, and running the
# study once more stores the file without running anything again.
set -u
fracmap="${1:?usage: field_scene_file.sh FRACMAP SCENE}"
scene="${2:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/scenes"
cp "$scene" "$tmp/scenes/slice.toml"
cat > "$tmp/slice.toml" <<'EOF'
[study]
name = "slice"
scene = "scenes/slice.toml"
EOF
"$fracmap" run "$tmp/slice.toml" --db "$tmp/f.db" -j 1 --cache "$tmp/cache" > "$tmp/run.log" 2>&1 || { cat "$tmp/run.log"; exit 1; }
"$fracmap" report --db "$tmp/f.db" -o "$tmp/rep" > "$tmp/report.log" 2>&1 || { cat "$tmp/report.log"; exit 1; }
python3 - "$tmp" "$scene" first <<'PY'
import os, re, sqlite3, sys
tmp, scene, stage = sys.argv[1:4]
db = sqlite3.connect(os.path.join(tmp, "f.db"))
(text,) = db.execute("SELECT t.text FROM studies s JOIN study_texts t ON t.text_id = s.scene_text_id "
                     "WHERE s.name = 'slice'").fetchone()
assert text == open(scene, encoding="utf-8").read(), "the stored scene file is not the file verbatim"
(n,) = db.execute("SELECT count(*) FROM field_runs WHERE study = 'slice' AND status = 'done'").fetchone()
assert n == 1, n
page = open(os.path.join(tmp, "rep", "index.html"), encoding="utf-8").read()
assert '<h3 id="field-slice">Field figures</h3>' in page, "no field section for a scene-file study"
assert "The scene <code>bonner-field</code> is a field slice" in page
m = re.search(r'<table class="field-record">(.*?)</table>', page, re.S)
assert m and "1066 (660 upper layer, 406 lower)" in m.group(1), "no table against the record"
print("scene file stored and the field section drawn")
# As a database from before schema 8: the study without its scene file.
db.execute("UPDATE studies SET scene_text_id = NULL WHERE name = 'slice'")
db.commit()
PY
[ $? -eq 0 ] || exit 1
"$fracmap" report --db "$tmp/f.db" -o "$tmp/rep2" > "$tmp/report2.log" 2>&1 || { cat "$tmp/report2.log"; exit 1; }
grep -q 'registered before schema version 8' "$tmp/rep2/index.html" || { echo "no note for the missing scene file"; exit 1; }
! grep -q '<table class="field-record">' "$tmp/rep2/index.html" || { echo "a record table without a known preset"; exit 1; }
# Running it once more registers the file again and runs nothing.
"$fracmap" run "$tmp/slice.toml" --db "$tmp/f.db" -j 1 --cache "$tmp/cache" > "$tmp/run2.log" 2>&1 || { cat "$tmp/run2.log"; exit 1; }
grep -q '1 already done, 0 done now' "$tmp/run2.log" || { cat "$tmp/run2.log"; echo "the second run ran again"; exit 1; }
"$fracmap" report --db "$tmp/f.db" -o "$tmp/rep3" > "$tmp/report3.log" 2>&1 || { cat "$tmp/report3.log"; exit 1; }
grep -q '<table class="field-record">' "$tmp/rep3/index.html" || { echo "the field section did not come back"; exit 1; }
echo "old study: noted, then stored again without a run"
