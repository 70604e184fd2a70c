#pragma once
// Shared helpers for the database tests: a scratch directory, scene JSON in
// the shape documented in db/scene_json.h, records with known row counts,
// and a file hash to prove readers leave the bytes alone.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "db/records.h"
#include <sqlite3.h>

#include "db/sqlite.h"

namespace fracmap::db::test {

inline constexpr double kPi = 3.14159265358979323846;

// A fresh directory under the system temp dir, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? fmt::format("{}_{}", info->test_suite_name(), info->name()) : "db";
    path_ = std::filesystem::temp_directory_path() /
            fmt::format("fracmap_{}_{}", name, static_cast<long>(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string read_bytes(const std::string& path) {
  std::error_code ec;
  auto size = std::filesystem::file_size(path, ec);
  if (ec) return {};
  std::string bytes(static_cast<std::size_t>(size), '\0');
  std::ifstream in(path, std::ios::binary);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return bytes;
}

// FNV-1a 64 of the file's bytes (and its size, so an empty file differs
// from a missing one).
inline std::string file_hash(const std::string& path) {
  std::string bytes = read_bytes(path);
  std::uint64_t h = 1469598103934665603ULL;
  for (char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return fmt::format("{:016x}/{}", h, bytes.size());
}

inline std::string scene_json(double theta_deg, double sigma_H_MPa, double sigma_h_MPa,
                              double alpha = 0.5, double beta = 2.0, int seed = 1,
                              const char* fidelity = "fast") {
  return fmt::format(
      R"({{"fidelity":"{}","prefractures":[{{"aperture_ratio":{},"distance":0.04,)"
      R"("strength_ratio":{},"theta":{}}}],"sigma_H":{},"sigma_h":{},)"
      R"("specimen":{{"radius_min":0.002,"seed":{}}}}})",
      fidelity, beta, alpha, theta_deg * kPi / 180.0, sigma_H_MPa * 1e6, sigma_h_MPa * 1e6, seed);
}

inline std::string run_id_for(const std::string& study, std::int64_t i) {
  return fmt::format("{}-{:04d}", study, i);
}

// A study of n points, theta cycling 30/60/90 and four stress pairs.
inline StudyRecord make_study(const std::string& name, std::int64_t n) {
  StudyRecord s{name, fmt::format("[study]\nname = \"{}\"\n# {} points\n", name, n), {}};
  const double pairs[4][2] = {{13, 3}, {10, 3}, {10, 5}, {8, 5}};
  for (std::int64_t i = 0; i < n; ++i) {
    double theta = 30.0 * static_cast<double>(1 + i % 3);
    const double* p = pairs[(i / 3) % 4];
    // Twelve cells (theta x pair), point i at seed i.
    s.points.push_back({i, i % 12, fmt::format(R"({{"theta_deg":{},"seed":{}}})", theta, i),
                        run_id_for(name, i),
                        scene_json(theta, p[0], p[1], 0.5, 2.0, static_cast<int>(i))});
  }
  return s;
}

// Row counts a record built by make_run has, so tests can check them.
inline std::int64_t cracks_for(std::int64_t i) { return 1 + (i % 7) * 13; }

inline RunRecord make_run(const std::string& run_id, std::int64_t i) {
  RunRecord r;
  r.run_id = run_id;
  r.status = RunStatus::done;
  r.timings = {1.5 + static_cast<double>(i), 3.0, 1000 + i, 3000};
  r.provenance = {"fracmap-model-1", "abc123", "GCC 12.2.0", {{"SQLite", "3.40.1"}, {"fmt", "9.1"}},
                  "testhost", 2, 123456789};
  OutcomeRecord o;
  o.cls = i % 2 ? OutcomeClass::cross : OutcomeClass::arrest;
  o.subtype = i % 2 ? "single" : "";
  o.induced_cracks_beyond = i;
  o.reach_beyond_m = 0.01;
  o.strands = 1;
  o.reach_time_s = 0.5;
  o.max_pressure_Pa = 12e6;
  o.injected_volume_m3 = 3e-6;
  o.cracks_tensile = cracks_for(i);
  o.metrics_json = R"({"threshold_m":0.005})";
  r.outcomes.push_back(o);
  for (std::int64_t k = 0; k < cracks_for(i); ++k) {
    engine::Crack c{};
    c.time = 0.001 * static_cast<double>(k);
    c.x = 0.01;
    c.y = -0.02;
    c.angle = 0.3;
    c.size = 0.002;
    c.energy = 1e-3;
    c.a = static_cast<std::uint32_t>(k);
    c.b = static_cast<std::uint32_t>(k + 1);
    c.bond = static_cast<std::uint32_t>(k);
    c.type = k % 3 ? engine::CrackType::tensile : engine::CrackType::shear;
    c.in_band = k % 5 == 0;
    r.cracks.push_back(c);
  }
  EventRecord e;
  e.time_s = 0.1;
  e.n_cracks = 2;
  e.n_tensile = 1;
  e.n_shear = 1;
  e.m11 = 1e3;
  e.m0_Nm_per_m = 1e3;
  e.mw = (2.0 / 3.0) * std::log10(1e3) - 6.0;
  r.events = {e, e};
  for (int k = 0; k < 5; ++k) {
    TimeSample t;
    t.t_s = 0.01 * k;
    t.injection_pressure_Pa = 1e6 * k;
    t.injected_volume_m3 = 1e-8 * k;
    t.kinetic_J = 0.5;
    r.timeseries.push_back(t);
  }
  r.snapshots.push_back({0.5, "state", false, R"({"particles":[]})"});
  r.snapshots.push_back({0.6, "state", true, std::string("\x00\x01\x02", 3)});
  return r;
}

// One integer from SQL on a plain read-only connection.
inline std::int64_t count(const std::string& path, const std::string& sql) {
  Connection c(path, SQLITE_OPEN_READONLY);
  return c.query_int(sql);
}

}  // namespace fracmap::db::test
