#!/usr/bin/env bash
# `fracmap scene --json` on the field scene at the draft fidelity (issue
# 21): the run completes with the fluid mass kept to round-off, every field
# figure is present and finite, events are counted by type and tabulated by
# magnitude, and the half-lengths are positive. Then the same scene through
# `fracmap run` (docs/decisions/0026): the stored field_results and
# field_magnitudes rows are the figures `scene --json` printed, and `fracmap
# report` has the field section with its table against the record
# (studies/records/bonner.toml) holding those figures.
set -u
fracmap="${1:?usage: field_cli.sh FRACMAP SCENE}"
scene="${2:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out=$("$fracmap" scene "$scene" --json --cache "$tmp/cache") || { echo "scene failed: $out"; exit 1; }
echo "$out" > "$tmp/scene.json"
python3 - "$out" <<'PY'
import json, math, sys
r = json.loads(sys.argv[1])
assert r["status"] == "ok", (r["status"], r["reason"])
assert r["mass_balance_error"] < 1e-9, r["mass_balance_error"]
assert r["cracks_tensile"] > 0, "the injection must break bonds"
f = r["field"]
for k in ("shear_share", "b_value", "b_sigma", "b_mc", "b_events", "half_length_cracks_m",
          "half_length_events_m", "half_length_fluid_m", "events_beyond_fault", "fault_fluid_m3",
          "beyond_fault_fluid_m3", "leaked_fluid_m3", "leaked_share", "magnitudes"):
    assert k in f, "missing field." + k
n = r["events"]
assert n > 0, "no events"
assert r["events_shear"] + r["events_explosive"] + r["events_implosive"] == n
assert abs(f["shear_share"] - r["events_shear"] / n) < 1e-12
table = f["magnitudes"]
assert sum(b["count"] for b in table) == n, "the magnitude table holds every event"
assert table[0]["cumulative"] == n and all(a["cumulative"] >= b["cumulative"] for a, b in zip(table, table[1:]))
assert table[0]["mw"] <= r["mw_min"] + 0.05 and table[-1]["mw"] >= r["mw_max"] - 0.05
if f["b_value"] is None:
    assert f["b_events"] < 50, f["b_events"]  # too few events for a fit is said so
else:
    assert f["b_value"] > 0 and f["b_sigma"] > 0
assert f["half_length_cracks_m"] > 0 and f["half_length_events_m"] > 0
assert 0 <= f["events_beyond_fault"] <= n
# The leakage: its two regions add up, and its share is of the injected volume.
assert abs(f["leaked_fluid_m3"] - f["fault_fluid_m3"] - f["beyond_fault_fluid_m3"]) <= 1e-12 * max(1.0, abs(f["leaked_fluid_m3"]))
assert abs(f["leaked_share"] - f["leaked_fluid_m3"] / r["injected_volume_m3"]) <= 1e-12
for k, v in r.items():
    if isinstance(v, float):
        assert math.isfinite(v), k
print("field ok:", n, "events,", r["events_shear"], "shear; Mw", r["mw_min"], "to", r["mw_max"],
      "; half-lengths", f["half_length_cracks_m"], f["half_length_events_m"], f["half_length_fluid_m"], "m")
PY

# The same scene stored by the runner, then reported.
"$fracmap" run "$scene" --db "$tmp/f.db" -j 1 --cache "$tmp/cache" > "$tmp/run.log" 2>&1 || { cat "$tmp/run.log"; exit 1; }
"$fracmap" query --db "$tmp/f.db" --format json "SELECT * FROM field_runs" > "$tmp/rows.json" || exit 1
"$fracmap" query --db "$tmp/f.db" --format json "SELECT mw, count, cumulative FROM field_magnitudes ORDER BY bin" > "$tmp/bins.json" || exit 1
"$fracmap" query --db "$tmp/f.db" --format json "SELECT count(*) AS n FROM events" > "$tmp/events.json" || exit 1
"$fracmap" report --db "$tmp/f.db" -o "$tmp/rep" > "$tmp/report.log" 2>&1 || { cat "$tmp/report.log"; exit 1; }
python3 - "$tmp" <<'PY'
import html, json, math, os, re, sys
tmp = sys.argv[1]
r = json.load(open(os.path.join(tmp, "scene.json")))
f = r["field"]
def rows(name):
    data = json.load(open(os.path.join(tmp, name)))
    return data["rows"] if isinstance(data, dict) else data
stored = rows("rows.json")
assert len(stored) == 1, stored
s = stored[0]
def close(a, b):
    return a == b or abs(a - b) <= 1e-9 * max(1.0, abs(a), abs(b))
expect = {"events": r["events"], "events_shear": r["events_shear"], "events_explosive": r["events_explosive"],
          "events_implosive": r["events_implosive"], "shear_share": f["shear_share"], "mw_min": r["mw_min"],
          "mw_max": r["mw_max"], "b_value": f["b_value"], "b_sigma": f["b_sigma"], "b_mc": f["b_mc"],
          "b_events": f["b_events"], "max_pressure_Pa": r["max_pressure_Pa"],
          "injected_volume_m3": r["injected_volume_m3"], "half_length_cracks_m": f["half_length_cracks_m"],
          "half_length_events_m": f["half_length_events_m"], "half_length_fluid_m": f["half_length_fluid_m"],
          "events_beyond_fault": f["events_beyond_fault"], "fault_fluid_m3": f["fault_fluid_m3"],
          "beyond_fault_fluid_m3": f["beyond_fault_fluid_m3"], "leaked_fluid_m3": f["leaked_fluid_m3"],
          "leaked_share": f["leaked_share"], "fault_class": r["class"], "status": "done"}
for k, v in expect.items():
    got = s[k]
    if isinstance(v, float) and got is not None:
        assert close(got, v), (k, got, v)
    else:
        assert got == v, (k, got, v)
bins = rows("bins.json")
assert [(b["mw"], b["count"], b["cumulative"]) for b in bins] == \
    [(b["mw"], b["count"], b["cumulative"]) for b in f["magnitudes"]] or \
    all(close(a["mw"], b["mw"]) and a["count"] == b["count"] and a["cumulative"] == b["cumulative"]
        for a, b in zip(bins, f["magnitudes"])), (bins, f["magnitudes"])
assert len(bins) == len(f["magnitudes"])
n_mw = rows("events.json")[0]["n"]
assert s["events_with_mw"] == n_mw, (s["events_with_mw"], n_mw)

page = open(os.path.join(tmp, "rep", "index.html"), encoding="utf-8").read()
assert "<h3 id=\"field-" in page and ">Field figures</h3>" in page, "no field section"
m = re.search(r'<table class="field-record">(.*?)</table>', page, re.S)
assert m, "no table against the record"
table = {}
for tr in re.findall(r"<tr>(.*?)</tr>", m.group(1), re.S):
    cells = [html.unescape(re.sub(r"<[^>]+>", "", c)) for c in re.findall(r"<t[dh][^>]*>(.*?)</t[dh]>", tr, re.S)]
    table[cells[0]] = cells[1:]
def row(name):
    assert name in table, (name, list(table))
    return table[name]
assert row("located events")[1].startswith("1066 (660 upper layer, 406 lower)"), row("located events")
assert row("located events")[2] == f"{n_mw} with a magnitude ({r['events']} clustered)", row("located events")
assert row("shear / explosive / implosive events")[2] == f"{r['events_shear']} / {r['events_explosive']} / {r['events_implosive']}"
assert row("Mw, smallest")[1:] == ["-0.93", f"{r['mw_min']:.2f}"], row("Mw, smallest")
assert row("Mw, largest")[1:] == ["1.15", f"{r['mw_max']:.2f}"], row("Mw, largest")
assert row("pressure, maximum")[0] == "MPa" and row("pressure, maximum")[1].startswith("below 77")
assert row("pressure, maximum")[2].startswith(f"{r['max_pressure_Pa'] / 1e6:.2f}"), row("pressure, maximum")
assert row("fault class")[2] == r["class"]
assert row("leaked through the fault")[2] == f"{f['leaked_fluid_m3']:.4g} ({100 * f['leaked_share']:.1f} %)", row("leaked through the fault")
assert row("injection time")[1:] == ["3", "3.00"], row("injection time")
for what in ("events", "sources", "largest", "magnitudes"):
    pngs = [p for p in os.listdir(os.path.join(tmp, "rep", "figures")) if "-field-" in p and p.endswith(f"-{what}.png")]
    assert pngs, f"no field figure {what}"
print("field stored and reported:", s["events"], "events,", s["leaked_fluid_m3"], "m^3/m leaked,", s["fault_class"])
PY
