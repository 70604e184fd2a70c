// `fracmap export`: the CSV files restricted to one study (points with their
// axes, time series, cracks, the field tables) and the VTK XML pieces with
// their .pvd collection in injection seconds, parsed back from a hand-built
// database.
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "db/export.h"
#include "db/snapshot_payload.h"
#include "db/vtk_export.h"
#include "db/writer.h"
#include "tests/db/db_fixtures.h"

namespace fracmap::db {
namespace {

using test::cracks_for;
using test::make_run;
using test::make_study;
using test::read_bytes;
using test::run_id_for;
using test::TempDir;

// RFC 4180 rows (quoted fields may hold commas, quotes and newlines).
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
    } else if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') {
      row.push_back(field);
      field.clear();
      rows.push_back(row);
      row.clear();
      ++i;
    } else {
      field += c;
    }
  }
  return rows;
}

// A CSV file as header -> column index, and its data rows.
struct Csv {
  std::map<std::string, std::size_t> col;
  std::vector<std::vector<std::string>> rows;
  const std::string& at(std::size_t r, const std::string& name) const { return rows.at(r).at(col.at(name)); }
};
Csv read_csv(const std::string& path) {
  auto all = parse_csv(read_bytes(path));
  Csv c;
  EXPECT_FALSE(all.empty()) << path;
  if (all.empty()) return c;
  for (std::size_t i = 0; i < all[0].size(); ++i) c.col[all[0][i]] = i;
  c.rows.assign(all.begin() + 1, all.end());
  return c;
}

FieldRecord field_record() {
  FieldRecord f;
  f.fault_class = "cross";
  f.events = 7;
  f.events_shear = 4;
  f.events_explosive = 2;
  f.events_implosive = 1;
  f.events_with_mw = 2;
  f.shear_share = 4.0 / 7.0;
  f.mw_min = -0.5;
  f.mw_max = 0.25;
  f.b_mc = -0.5;
  f.b_events = 2;
  f.max_pressure_Pa = 7.0e7;
  f.injected_volume_m3 = 2.5;
  f.injection_start_s = 0.2;
  f.leaked_fluid_m3 = 0.5;
  f.leaked_share = 0.2;
  f.magnitudes = {{-0.5, 1, 2}, {0.2, 1, 1}};
  return f;
}

// Two studies: "a" (3 points, points 0 and 1 done, 1 with field results),
// "b" (2 points, point 0 done).
std::string two_studies(const TempDir& dir) {
  std::string path = dir.file("two.db");
  Writer w(path);
  w.register_study(make_study("a", 3));
  // b's stresses are one axis of tables, as `stress_MPa = [{ sigma_H = 13, sigma_h = 3 }]`.
  StudyRecord b = make_study("b", 2);
  for (auto& p : b.points) {
    p.axes_json = fmt::format(R"({{"stress_MPa":{{"sigma_H":13,"sigma_h":{}}},"seed":{}}})", 3 + p.index, p.index);
  }
  w.register_study(b);
  w.write_run(make_run(run_id_for("a", 0), 0));
  RunRecord field = make_run(run_id_for("a", 1), 1);
  field.field = field_record();
  w.write_run(std::move(field));
  w.write_run(make_run(run_id_for("b", 0), 3));
  w.close();
  return path;
}

TEST(DbExport, StudyFilterKeepsOnlyItsPointsAndRuns) {
  TempDir dir;
  const std::string path = two_studies(dir);
  const std::string out = dir.file("a");
  std::vector<std::string> files = export_csv(path, out, "a");
  ASSERT_EQ(files.size(), 12u);  // nine tables and the three field tables
  for (const char* f : {"runs.csv", "run_results.csv", "outcomes.csv", "points.csv", "map.csv",
                        "cells.csv", "timeseries.csv", "cracks.csv", "events.csv",
                        "field_results.csv", "field_magnitudes.csv", "field_runs.csv"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(out + "/" + f)) << f;
  }
  // points.csv: the study's three points, each with its axes as columns.
  Csv points = read_csv(out + "/points.csv");
  ASSERT_EQ(points.rows.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(points.at(i, "study"), "a");
    EXPECT_EQ(points.at(i, "point"), std::to_string(i));
    EXPECT_EQ(points.at(i, "run_id"), run_id_for("a", static_cast<std::int64_t>(i)));
    EXPECT_EQ(points.at(i, "axis theta_deg"), std::to_string(30 * (1 + i % 3)));
    EXPECT_EQ(points.at(i, "axis seed"), std::to_string(i));
    EXPECT_EQ(points.at(i, "seed"), std::to_string(i));
    EXPECT_EQ(points.at(i, "status"), i < 2 ? "done" : "pending");
  }
  // runs.csv: a's three runs, none of b's.
  Csv runs = read_csv(out + "/runs.csv");
  ASSERT_EQ(runs.rows.size(), 3u);
  for (const auto& r : runs.rows) EXPECT_EQ(r.at(runs.col.at("run_id")).rfind("a-", 0), 0u);
  // Time series and cracks of a's done runs only: 5 samples and cracks_for(i) each.
  Csv ts = read_csv(out + "/timeseries.csv");
  EXPECT_EQ(ts.rows.size(), 2u * 5u);
  EXPECT_EQ(ts.at(3, "t_s"), "0.03");
  EXPECT_EQ(ts.at(3, "injection_pressure_Pa"), "3000000");
  Csv cracks = read_csv(out + "/cracks.csv");
  EXPECT_EQ(cracks.rows.size(), static_cast<std::size_t>(cracks_for(0) + cracks_for(1)));
  for (const auto& r : cracks.rows) EXPECT_EQ(r.at(cracks.col.at("run_id")).rfind("a-", 0), 0u);
  Csv events = read_csv(out + "/events.csv");
  EXPECT_EQ(events.rows.size(), 4u);
  // Cells: a's three cells, with the axis but not the seed as a column.
  Csv cells = read_csv(out + "/cells.csv");
  EXPECT_EQ(cells.rows.size(), 3u);
  EXPECT_EQ(cells.col.count("axis theta_deg"), 1u);
  EXPECT_EQ(cells.col.count("axis seed"), 0u);
  for (std::size_t i = 0; i < cells.rows.size(); ++i) EXPECT_EQ(cells.at(i, "study"), "a");
  Csv map = read_csv(out + "/map.csv");
  EXPECT_EQ(map.rows.size(), 3u);

  // b alone: its one done run, no field results, so no field files.
  const std::string outb = dir.file("b");
  files = export_csv(path, outb, "b");
  EXPECT_EQ(files.size(), 9u);
  EXPECT_FALSE(std::filesystem::exists(outb + "/field_results.csv"));
  Csv pb = read_csv(outb + "/points.csv");
  ASSERT_EQ(pb.rows.size(), 2u);
  EXPECT_EQ(pb.col.count("axis stress_MPa"), 0u);  // a column per key, no JSON in a cell
  EXPECT_EQ(pb.col.count("axis theta_deg"), 0u);   // a's axis is not b's
  EXPECT_EQ(pb.at(0, "axis stress_MPa.sigma_H"), "13");
  EXPECT_EQ(pb.at(1, "axis stress_MPa.sigma_h"), "4");
  EXPECT_EQ(read_csv(outb + "/cells.csv").at(1, "axis stress_MPa.sigma_h"), "4");
  EXPECT_EQ(read_csv(outb + "/cracks.csv").rows.size(), static_cast<std::size_t>(cracks_for(3)));
  // Everything: both studies.
  files = export_csv(path, dir.file("all"));
  EXPECT_EQ(files.size(), 12u);
  EXPECT_EQ(read_csv(dir.file("all/points.csv")).rows.size(), 5u);
  EXPECT_EQ(read_csv(dir.file("all/runs.csv")).rows.size(), 5u);
}

TEST(DbExport, UnknownStudyNamesTheStudiesThere) {
  TempDir dir;
  const std::string path = two_studies(dir);
  try {
    export_csv(path, dir.file("x"), "zhou");
    FAIL() << "no error for an unknown study";
  } catch (const ExportError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("study 'zhou' is not in"), std::string::npos) << what;
    EXPECT_NE(what.find("its studies: a, b"), std::string::npos) << what;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("x")));
}

TEST(DbExport, FieldTablesCarryTheStoredFigures) {
  TempDir dir;
  const std::string path = two_studies(dir);
  export_csv(path, dir.file("f"), "a");
  Csv fr = read_csv(dir.file("f/field_results.csv"));
  ASSERT_EQ(fr.rows.size(), 1u);
  EXPECT_EQ(fr.at(0, "run_id"), run_id_for("a", 1));
  EXPECT_EQ(fr.at(0, "fault_class"), "cross");
  EXPECT_EQ(fr.at(0, "events"), "7");
  EXPECT_EQ(fr.at(0, "events_shear"), "4");
  EXPECT_EQ(fr.at(0, "mw_max"), "0.25");
  EXPECT_EQ(fr.at(0, "b_value"), "");  // none stored: empty, not 0
  EXPECT_EQ(fr.at(0, "max_pressure_Pa"), "70000000");
  EXPECT_EQ(fr.at(0, "leaked_share"), "0.2");
  Csv mag = read_csv(dir.file("f/field_magnitudes.csv"));
  ASSERT_EQ(mag.rows.size(), 2u);
  EXPECT_EQ(mag.at(0, "bin"), "0");
  EXPECT_EQ(mag.at(0, "mw"), "-0.5");
  EXPECT_EQ(mag.at(0, "cumulative"), "2");
  EXPECT_EQ(mag.at(1, "mw"), "0.2");
  Csv runs = read_csv(dir.file("f/field_runs.csv"));
  ASSERT_EQ(runs.rows.size(), 1u);
  EXPECT_EQ(runs.at(0, "study"), "a");
  EXPECT_EQ(runs.at(0, "point"), "1");
  EXPECT_EQ(runs.at(0, "events_implosive"), "1");
}

// What a .vtp piece declares and holds.
struct Piece {
  std::size_t points = 0, verts = 0, lines = 0;
  std::map<std::string, std::vector<double>> arrays;  // Name -> values
};
Piece parse_vtp(const std::string& path) {
  const std::string s = read_bytes(path);
  Piece p;
  EXPECT_EQ(s.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\"", 0), 0u) << path;
  std::smatch m;
  if (std::regex_search(s, m, std::regex("NumberOfPoints=\"(\\d+)\" NumberOfVerts=\"(\\d+)\" NumberOfLines=\"(\\d+)\""))) {
    p.points = std::stoul(m[1]);
    p.verts = std::stoul(m[2]);
    p.lines = std::stoul(m[3]);
  }
  const std::regex array("<DataArray type=\"[A-Za-z0-9]+\" Name=\"([a-z_]+)\"[^>]*>\n([^<]*)</DataArray>");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), array); it != std::sregex_iterator(); ++it) {
    std::vector<double> values;
    std::istringstream in((*it)[2].str());
    for (double x; in >> x;) values.push_back(x);
    p.arrays[(*it)[1].str()] = values;
  }
  EXPECT_NE(s.find("</VTKFile>"), std::string::npos) << path;
  return p;
}

engine::Snapshot snapshot(double time, std::size_t cracks) {
  engine::Snapshot s;
  s.time = time;
  s.x = {0.0, 0.01, 0.02};
  s.y = {0.0, 0.0, 0.01};
  s.radius = {0.001, 0.0015, 0.002};
  s.vx = {1.0, 0.0, -1.0};
  s.vy = {0.0, 2.0, 0.0};
  s.pressure = {5e6, 0.0, 1e6};
  s.in_band = {1, 0, 0};
  s.cracks = cracks;
  return s;
}

TEST(DbExport, VtkCollectionHasTheSnapshotsInjectionTimes) {
  TempDir dir;
  const std::string path = dir.file("vtk.db");
  {
    Writer w(path);
    w.register_study(make_study("v", 2));
    RunRecord r = make_run(run_id_for("v", 1), 1);  // 14 cracks at 0, 1, ... ms
    r.outcomes.front().metrics_json = R"({"injection_start_s":0.004})";
    r.snapshots.clear();
    SnapshotExtras with_bonds;
    with_bonds.bonds = {{0, 1}, {1, 2}};
    // Stored out of time order: the collection is in time order.
    r.snapshots.push_back(snapshot_record(snapshot(1.25, 9), {}));
    r.snapshots.push_back(snapshot_record(snapshot(0.5, 3), with_bonds));
    w.write_run(std::move(r));
    RunRecord cracks_only = make_run(run_id_for("v", 0), 0);
    cracks_only.snapshots.clear();  // no state snapshot: cracks only
    w.write_run(std::move(cracks_only));
    w.close();
  }
  const std::string out = dir.file("vtk");
  std::vector<std::string> files = export_vtk(path, run_id_for("v", 1), out);
  // Two snapshots: particles, fluid, cracks each, bonds for the first; cracks.vtp; run.pvd.
  ASSERT_EQ(files.size(), 3u + 1u + 3u + 1u + 1u);
  EXPECT_EQ(std::filesystem::path(files.back()).filename(), "run.pvd");
  const std::string pvd = read_bytes(out + "/run.pvd");
  EXPECT_EQ(pvd.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\"", 0), 0u) << pvd;
  const std::regex ds("<DataSet timestep=\"([^\"]+)\" group=\"\" part=\"(\\d)\" file=\"([^\"]+)\"/>");
  std::vector<std::tuple<double, int, std::string>> sets;
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), ds); it != std::sregex_iterator(); ++it) {
    sets.emplace_back(std::stod((*it)[1]), std::stoi((*it)[2]), (*it)[3].str());
  }
  const std::vector<std::tuple<double, int, std::string>> want = {
      {0.5, 0, "particles_0000.vtp"}, {0.5, 1, "bonds_0000.vtp"},  {0.5, 2, "fluid_0000.vtp"},
      {0.5, 3, "cracks_0000.vtp"},    {1.25, 0, "particles_0001.vtp"}, {1.25, 2, "fluid_0001.vtp"},
      {1.25, 3, "cracks_0001.vtp"}};
  EXPECT_EQ(sets, want);
  for (const auto& [t, part, file] : want) EXPECT_TRUE(std::filesystem::is_regular_file(out + "/" + file)) << file;
  EXPECT_FALSE(std::filesystem::exists(out + "/bonds_0001.vtp"));  // not stored then

  Piece p = parse_vtp(out + "/particles_0000.vtp");
  EXPECT_EQ(p.points, 3u);
  EXPECT_EQ(p.verts, 3u);
  EXPECT_EQ(p.arrays["radius"], (std::vector<double>{0.001, 0.0015, 0.002}));
  EXPECT_EQ(p.arrays["velocity"], (std::vector<double>{1, 0, 0, 0, 2, 0, -1, 0, 0}));
  EXPECT_EQ(p.arrays["in_band"], (std::vector<double>{1, 0, 0}));
  EXPECT_EQ(p.arrays["connectivity"], (std::vector<double>{0, 1, 2}));
  Piece b = parse_vtp(out + "/bonds_0000.vtp");
  EXPECT_EQ(b.lines, 2u);
  EXPECT_EQ(b.arrays["connectivity"], (std::vector<double>{0, 1, 1, 2}));
  EXPECT_EQ(b.arrays["offsets"], (std::vector<double>{2, 4}));
  Piece f = parse_vtp(out + "/fluid_0001.vtp");  // no domains: the pressurised particles
  EXPECT_EQ(f.points, 2u);
  EXPECT_EQ(f.arrays["pressure"], (std::vector<double>{5e6, 1e6}));
  // The cracks recorded by each snapshot's time; times since injection start.
  Piece c0 = parse_vtp(out + "/cracks_0000.vtp");
  EXPECT_EQ(c0.lines, 3u);
  EXPECT_EQ(c0.points, 6u);
  EXPECT_EQ(c0.arrays["time"], (std::vector<double>{0.0, 0.001, 0.002}));
  ASSERT_EQ(c0.arrays["injection_time"].size(), 3u);
  EXPECT_DOUBLE_EQ(c0.arrays["injection_time"][0], -0.004);
  EXPECT_DOUBLE_EQ(c0.arrays["injection_time"][2], 0.002 - 0.004);
  EXPECT_EQ(parse_vtp(out + "/cracks_0001.vtp").lines, 9u);
  Piece all = parse_vtp(out + "/cracks.vtp");
  EXPECT_EQ(all.lines, static_cast<std::size_t>(cracks_for(1)));
  EXPECT_EQ(all.arrays["type_shear"].size(), all.lines);

  // Cracks only: cracks.vtp, no collection.
  files = export_vtk(path, run_id_for("v", 0), dir.file("vtk0"));
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(parse_vtp(dir.file("vtk0/cracks.vtp")).lines, static_cast<std::size_t>(cracks_for(0)));
  EXPECT_FALSE(std::filesystem::exists(dir.file("vtk0/run.pvd")));
  EXPECT_THROW(export_vtk(path, "nope", dir.file("vtkx")), ExportError);
}

}  // namespace
}  // namespace fracmap::db
