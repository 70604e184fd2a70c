// Cells (a point without its seed) and stable numbers (docs/decisions/0019):
// the interaction_cells counts on a hand-built database, the long-form
// point_axes, the writer refusing to renumber, and version 5 numbering the
// cells of a version-4 file without touching its point numbers.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "db/reader.h"
#include "db/schema.h"
#include "db/writer.h"
#include "tests/db/db_fixtures.h"

namespace fracmap::db {
namespace {

using test::TempDir;

// Two cells (theta 30 and 90 at 13/3 MPa) x seeds 1-3: point i is cell i / 3, seed 1 + i % 3.
StudyRecord three_seed_study() {
  StudyRecord s{"seeds", "[study]\nname = \"seeds\"\nseeds = [1, 2, 3]\n", {}};
  for (std::int64_t i = 0; i < 6; ++i) {
    const double theta = i < 3 ? 30.0 : 90.0;
    const int seed = 1 + static_cast<int>(i % 3);
    s.points.push_back({i, i / 3,
                        fmt::format(R"({{"theta_deg":{},"viscosity_mPa_s":135}})", theta),
                        fmt::format("seeds-{}", i), test::scene_json(theta, 13, 3, 0.5, 2.0, seed)});
  }
  return s;
}

RunRecord run_with_class(const std::string& id, OutcomeClass cls) {
  RunRecord r = test::make_run(id, 0);
  r.outcomes.resize(1);
  r.outcomes[0].cls = cls;
  r.outcomes[0].subtype = cls == OutcomeClass::cross ? "single" : "";
  return r;
}

TEST(DbCells, InteractionCellsCountsEachCellsSeeds) {
  TempDir dir;
  const std::string path = dir.file("cells.db");
  {
    Writer w(path);
    w.register_study(three_seed_study()).get();
    // Cell 0: cross, cross, dilate. Cell 1: arrest, dilate and one run pending.
    const std::vector<std::pair<int, OutcomeClass>> done = {
        {0, OutcomeClass::cross}, {1, OutcomeClass::cross}, {2, OutcomeClass::dilate},
        {3, OutcomeClass::arrest}, {4, OutcomeClass::dilate}};
    for (const auto& [i, cls] : done) {
      const std::string id = fmt::format("seeds-{}", i);
      w.mark_running(id, "seeds", 1).get();
      w.write_run(run_with_class(id, cls)).get();
    }
    w.close();
  }
  Connection c = open_read_only(path);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM interaction_cells WHERE study = 'seeds'"), 2);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM points WHERE study = 'seeds' AND cell = 0"), 3);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM points WHERE study = 'seeds' AND cell = 1"), 3);
  Statement s(c, "SELECT cell, theta_deg, runs, n_classified, n_cross, n_dilate, n_arrest, "
                 "n_undecided, n_not_reached, n_pending, p_cross, p_dilate, p_arrest, majority, "
                 "agreement, axes_json FROM interaction_cells WHERE study = 'seeds' ORDER BY cell");
  ASSERT_TRUE(s.step());
  EXPECT_EQ(s.column_int(0), 0);
  EXPECT_DOUBLE_EQ(s.column_double(1), 30.0);
  EXPECT_EQ(s.column_int(2), 3);
  EXPECT_EQ(s.column_int(3), 3);
  EXPECT_EQ(s.column_int(4), 2);
  EXPECT_EQ(s.column_int(5), 1);
  EXPECT_EQ(s.column_int(6), 0);
  EXPECT_EQ(s.column_int(7), 0);
  EXPECT_EQ(s.column_int(8), 0);
  EXPECT_EQ(s.column_int(9), 0);
  EXPECT_DOUBLE_EQ(s.column_double(10), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.column_double(11), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.column_double(12), 0.0);
  EXPECT_EQ(s.column_text(13), "cross");
  EXPECT_DOUBLE_EQ(s.column_double(14), 2.0 / 3.0);
  EXPECT_EQ(s.column_text(15), R"({"theta_deg":30,"viscosity_mPa_s":135})");
  ASSERT_TRUE(s.step());
  EXPECT_EQ(s.column_int(0), 1);
  EXPECT_DOUBLE_EQ(s.column_double(1), 90.0);
  EXPECT_EQ(s.column_int(2), 3);
  EXPECT_EQ(s.column_int(3), 2);  // the pending run has no class
  EXPECT_EQ(s.column_int(5), 1);
  EXPECT_EQ(s.column_int(6), 1);
  EXPECT_EQ(s.column_int(9), 1);
  EXPECT_DOUBLE_EQ(s.column_double(12), 0.5);
  EXPECT_TRUE(s.column_is_null(13)) << "a tie has no majority";
  EXPECT_DOUBLE_EQ(s.column_double(14), 0.5);
  EXPECT_FALSE(s.step());
  // Every axis in long form, one row per point and axis.
  EXPECT_EQ(c.query_int("SELECT count(*) FROM point_axes WHERE study = 'seeds'"), 12);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM point_axes WHERE study = 'seeds' AND "
                        "axis = 'viscosity_mPa_s' AND value = 135"),
            6);
  EXPECT_EQ(c.query_int("SELECT count(DISTINCT cell) FROM point_axes WHERE study = 'seeds'"), 2);
}

TEST(DbCells, NumbersOnceGivenStay) {
  TempDir dir;
  const std::string path = dir.file("numbers.db");
  Writer w(path);
  StudyRecord s = three_seed_study();
  w.register_study(s).get();
  // Dropping a point and registering again keeps the others' numbers.
  StudyRecord fewer = s;
  fewer.points.erase(fewer.points.begin() + 1);
  w.register_study(fewer).get();
  // The same run under another number, or a cell's scene under another cell, is refused.
  StudyRecord renumbered = s;
  renumbered.points[0].index = 9;
  EXPECT_THROW(w.register_study(renumbered).get(), Error);
  StudyRecord recelled = s;
  recelled.points[3].cell = 0;
  EXPECT_THROW(w.register_study(recelled).get(), Error);
  EXPECT_THROW(w.close(), Error);  // it reports the two refused registrations
  Reader r(path);
  const StudyNumbering n = r.numbering("seeds");
  ASSERT_EQ(n.points.size(), 5u);  // the refused registrations rolled back whole
  EXPECT_EQ(n.points[0].point, 0);
  EXPECT_EQ(n.points[1].point, 2);
  EXPECT_EQ(n.points[1].seed, 3);
  EXPECT_EQ(n.points[4].cell, 1);
  EXPECT_EQ(n.point_of_run.at("seeds-1"), 1);  // remembered though not in the study now
  EXPECT_EQ(n.next_point, 6);
  EXPECT_EQ(n.next_cell, 2);
  const auto cells = r.cells_of_scenes(
      "seeds", {test::scene_json(90, 13, 3, 0.5, 2.0, 7), test::scene_json(60, 13, 3, 0.5, 2.0, 1)});
  EXPECT_EQ(cells[0], 1);  // any seed of cell 1
  EXPECT_EQ(cells[1], std::nullopt);
}

TEST(DbCells, Version5NumbersTheCellsOfAnOlderFile) {
  TempDir dir;
  const std::string path = dir.file("v4.db");
  {
    Connection v4 = open_for_write(path, {1000, 4});
    v4.exec("INSERT INTO study_texts(text_id, text) VALUES (1, 'x')");
    v4.exec("INSERT INTO studies VALUES ('old', 1, 'now', 'now')");
    // Points numbered as version 4 did, seeds fastest: (theta 60: 1, 2), (theta 30: 1, 2).
    const std::vector<std::pair<double, int>> pts = {{60, 1}, {60, 2}, {30, 1}, {30, 2}};
    for (std::size_t i = 0; i < pts.size(); ++i) {
      Statement run(v4, "INSERT INTO runs(run_id, scene_json, created_utc) VALUES (?1, ?2, 'now')");
      run.bind(1, fmt::format("old-{}", i))
          .bind(2, test::scene_json(pts[i].first, 10, 3, 0.5, 2.0, pts[i].second))
          .run();
      Statement pt(v4, "INSERT INTO points VALUES ('old', ?1, ?2, ?3)");
      pt.bind(1, static_cast<std::int64_t>(i))
          .bind(2, fmt::format(R"({{"theta_deg":{}}})", pts[i].first))
          .bind(3, fmt::format("old-{}", i))
          .run();
    }
  }
  Connection c = open_for_write(path);
  EXPECT_EQ(c.query_int("PRAGMA user_version"), schema_version());
  EXPECT_EQ(c.query_text("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(c.query_text("SELECT group_concat(idx || ':' || cell || ':' || run_id, ' ') FROM "
                         "(SELECT * FROM points ORDER BY idx)"),
            "0:0:old-0 1:0:old-1 2:1:old-2 3:1:old-3");
  EXPECT_EQ(c.query_int("SELECT count(*) FROM point_numbers WHERE study = 'old'"), 4);
  EXPECT_EQ(c.query_text("SELECT axes_json FROM cells WHERE study = 'old' AND cell = 1"),
            R"({"theta_deg":30})");
  EXPECT_EQ(c.query_int("SELECT sum(runs) FROM interaction_cells WHERE study = 'old'"), 4);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM interaction_map WHERE cell = 1 AND point = 3"), 1);
}

}  // namespace
}  // namespace fracmap::db
