// `fracmap report` and `fracmap export --vtk` end to end: exit codes and files.
#include <sys/wait.h>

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
  EXPECT_TRUE(fs::is_regular_file(dir.file("vtk/particles_0001.vtk")));
  EXPECT_TRUE(fs::is_regular_file(dir.file("vtk/cracks.vtk")));
  EXPECT_EQ(fracmap(dir, "export --db s.db --vtk vtk"), 2);
  EXPECT_EQ(fracmap(dir, "export --db s.db --vtk vtk --run unknown"), 2);
}

}  // namespace
}  // namespace fracmap::report::test
