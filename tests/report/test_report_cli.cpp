// `fracmap report` and `fracmap export --vtk` end to end: exit codes and files.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/report/report_fixtures.h"

namespace fracmap::report::test {
namespace {

namespace fs = std::filesystem;

int fracmap(const db::test::TempDir& dir, const std::string& args) {
  std::string cmd = fmt::format("cd '{}' && '{}' {} >out.txt 2>err.txt", dir.file(""),
                                FRACMAP_EXE, args);
  int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(ReportCli, ReportAndVtkExport) {
  db::test::TempDir dir;
  std::size_t runs = write_study(dir.file("s.db"));
  ASSERT_EQ(fracmap(dir, "report --db s.db --study mini -o rep"), 0)
      << db::test::read_bytes(dir.file("err.txt"));
  std::string html = db::test::read_bytes(dir.file("rep/index.html"));
  std::size_t symbols = 0;
  for (auto p = html.find("class=\"map-symbol\""); p != std::string::npos;
       p = html.find("class=\"map-symbol\"", p + 1)) {
    ++symbols;
  }
  EXPECT_EQ(symbols, runs);
  EXPECT_TRUE(fs::is_regular_file(dir.file("rep/figures/mini-map-1.png")));
  // Default folder beside the database.
  EXPECT_EQ(fracmap(dir, "report --db s.db"), 0);
  EXPECT_TRUE(fs::is_regular_file(dir.file("s-report/index.html")));
  EXPECT_EQ(fracmap(dir, "report --db s.db --study none"), 2);
  EXPECT_EQ(fracmap(dir, "report --db missing.db"), 2);
  EXPECT_EQ(fracmap(dir, fmt::format("export --db s.db --vtk vtk --run {}", point_run_id(0))), 0)
      << db::test::read_bytes(dir.file("err.txt"));
  EXPECT_TRUE(fs::is_regular_file(dir.file("vtk/particles_0001.vtp")));  // db/vtk_export.h
  EXPECT_TRUE(fs::is_regular_file(dir.file("vtk/cracks.vtp")));
  EXPECT_TRUE(fs::is_regular_file(dir.file("vtk/run.pvd")));
  EXPECT_EQ(fracmap(dir, "export --db s.db --vtk vtk"), 2);
  EXPECT_EQ(fracmap(dir, "export --db s.db --vtk vtk --run unknown"), 2);
}

// `fracmap compare`: the cells that changed class between a study and the
// same study at another fidelity (two crossings became arrests).
TEST(ReportCli, CompareListsTheCellsThatChangedClass) {
  db::test::TempDir dir;
  write_study(dir.file("s.db"), "mini");
  write_study(dir.file("s.db"), "mini@draft", "draft", {3, 4});
  ASSERT_EQ(fracmap(dir, "compare mini mini@draft --db s.db --figure diff.svg"), 0)
      << db::test::read_bytes(dir.file("err.txt"));
  const std::string out = db::test::read_bytes(dir.file("out.txt"));
  // 11 cells in both; failed and pending have no class; theta 60 at (10, 3) and (13, 3) changed.
  EXPECT_NE(out.find("11 cells in both, 8 with a class on both sides: 2 changed class; 0 only in "
                     "mini, 0 only in mini@draft"),
            std::string::npos)
      << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 13) << out;  // header, 11 cells, summary
  const std::string svg = db::test::read_bytes(dir.file("diff.svg"));
  std::size_t changed = 0;
  for (auto p = svg.find("data-changed=\"1\""); p != std::string::npos;
       p = svg.find("data-changed=\"1\"", p + 1)) {
    ++changed;
  }
  EXPECT_EQ(changed, 2u);
  EXPECT_NE(svg.find("data-a=\"cross\" data-b=\"arrest\" data-changed=\"1\""), std::string::npos);
  ASSERT_EQ(fracmap(dir, "compare mini mini@draft --db s.db --json"), 0);
  EXPECT_NE(db::test::read_bytes(dir.file("out.txt")).find("\"changed\":2,\"compared\":8"),
            std::string::npos);
  EXPECT_EQ(fracmap(dir, "compare mini none --db s.db"), 2);
  EXPECT_EQ(fracmap(dir, "compare mini mini@draft --db s.db --figure diff.txt"), 2);
}

}  // namespace
}  // namespace fracmap::report::test
