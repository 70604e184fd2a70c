#!/usr/bin/env bash
# The largest field event's particle velocities at its moment
# (docs/decisions/0033): the report's caption gives the snapshot time that
# keeps a state within the event's window; the same scene run again with
# that time added to outputs.snapshot_times (a study's [overrides]) is a new
# run whose cracks and events are those of the first, bit for bit (snapshots
# change nothing the run computes), and whose largest-event figure then
# draws a state within the event.
set -u
fracmap="${1:?usage: field_snapshot.sh FRACMAP SCENE}"
scene="${2:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$fracmap" run "$scene" --db "$tmp/f.db" -j 1 --cache "$tmp/cache" > "$tmp/run.log" 2>&1 || { cat "$tmp/run.log"; exit 1; }
"$fracmap" report --db "$tmp/f.db" -o "$tmp/rep" > "$tmp/report.log" 2>&1 || { cat "$tmp/report.log"; exit 1; }
# The snapshot time the caption names, and the study that adds it.
python3 - "$tmp" "$scene" <<'PY' || exit 1
import json, os, re, sqlite3, sys
tmp, scene = sys.argv[1:3]
page = open(os.path.join(tmp, "rep", "index.html"), encoding="utf-8").read()
m = re.search(r"with ([-0-9.e+]+) added to its <code>outputs.snapshot_times</code>", page)
assert m, "the caption names no snapshot time (or the state already lies within the event)"
t = float(m.group(1))
db = sqlite3.connect(os.path.join(tmp, "f.db"))
(times,) = db.execute("SELECT json_extract(scene_json, '$.outputs.snapshot_times') FROM runs").fetchone()
times = sorted(json.loads(times) + [t])
with open(os.path.join(tmp, "again.toml"), "w") as f:
    f.write(f'[study]\nname = "again"\nscene = "{os.path.abspath(scene)}"\n'
            f'[overrides]\n"outputs.snapshot_times" = {json.dumps(times)}\n')
print("snapshot at", t, "s of injected time")
PY
"$fracmap" run "$tmp/again.toml" --db "$tmp/f.db" -j 1 --cache "$tmp/cache" > "$tmp/run2.log" 2>&1 || { cat "$tmp/run2.log"; exit 1; }
"$fracmap" report --db "$tmp/f.db" -o "$tmp/rep2" > "$tmp/report2.log" 2>&1 || { cat "$tmp/report2.log"; exit 1; }
python3 - "$tmp" "$scene" <<'PY'
import os, re, sqlite3, sys
tmp, scene = sys.argv[1:3]
first = os.path.splitext(os.path.basename(scene))[0]  # a scene file run as a study is named by its stem
db = sqlite3.connect(os.path.join(tmp, "f.db"))
runs = [db.execute("SELECT p.run_id FROM points p JOIN runs r ON r.run_id = p.run_id "
                   "WHERE p.study = ? AND r.status = 'done'", (s,)).fetchone()[0] for s in (first, "again")]
assert runs[0] != runs[1], runs
def rows(sql, run):
    return db.execute(sql, (run,)).fetchall()
for table, cols in (("cracks", "seq, time_s, x_m, y_m, angle_rad, size_m, energy_J, type, in_band, a, b, bond"),
                    ("events", "seq, time_s, x_m, y_m, duration_s, n_cracks, m11, m12, m22, m0_Nm_per_m, mw, type")):
    a, b = (rows(f"SELECT {cols} FROM {table} WHERE run_id = ? ORDER BY seq", r) for r in runs)
    assert a and a == b, f"{table} differ with a snapshot added"
(na, nb) = (db.execute("SELECT count(*) FROM snapshots WHERE run_id = ? AND kind = 'state'", (r,)).fetchone()[0] for r in runs)
assert nb == na + 1, (na, nb)
page = open(os.path.join(tmp, "rep2", "index.html"), encoding="utf-8").read()
sec = page[page.find('<section id="study-again">'):]
assert "lies within the event's window" in sec, "the added snapshot is not within the largest event"
print("same cracks and events; the largest event drawn from a state within it")
PY
