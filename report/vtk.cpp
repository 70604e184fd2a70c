#include "report/vtk.h"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "report/data.h"
#include "report/report.h"

namespace fracmap::report {

namespace {

namespace fs = std::filesystem;

// Shortest round-trip text; non-finite values as 0 (VTK readers reject nan).
std::string v(double x) { return std::isfinite(x) ? fmt::format("{}", x) : "0"; }

class VtkFile {
 public:
  VtkFile(const fs::path& path, const std::string& title) : path_(path), out_(path) {
    out_ << "# vtk DataFile Version 3.0\n" << title << "\nASCII\nDATASET POLYDATA\n";
  }
  void points(const std::vector<std::array<double, 2>>& pts) {
    out_ << "POINTS " << pts.size() << " double\n";
    for (const auto& p : pts) out_ << v(p[0]) << ' ' << v(p[1]) << " 0\n";
  }
  void vertices(std::size_t n) {
    out_ << "VERTICES " << n << ' ' << 2 * n << '\n';
    for (std::size_t i = 0; i < n; ++i) out_ << "1 " << i << '\n';
  }
  void lines(const std::vector<std::array<std::uint32_t, 2>>& l) {
    out_ << "LINES " << l.size() << ' ' << 3 * l.size() << '\n';
    for (const auto& e : l) out_ << "2 " << e[0] << ' ' << e[1] << '\n';
  }
  void data(const char* where, std::size_t n) { out_ << where << ' ' << n << '\n'; }
  void scalars(const char* name, const std::vector<double>& x) {
    out_ << "SCALARS " << name << " double 1\nLOOKUP_TABLE default\n";
    for (double a : x) out_ << v(a) << '\n';
  }
  void ints(const char* name, const std::vector<int>& x) {
    out_ << "SCALARS " << name << " int 1\nLOOKUP_TABLE default\n";
    for (int a : x) out_ << a << '\n';
  }
  void vectors(const char* name, const std::vector<double>& x, const std::vector<double>& y) {
    out_ << "VECTORS " << name << " double\n";
    for (std::size_t i = 0; i < x.size(); ++i) out_ << v(x[i]) << ' ' << v(y[i]) << " 0\n";
  }
  std::string close() {
    out_.close();
    if (!out_) throw std::runtime_error(fmt::format("cannot write '{}'", path_.string()));
    return path_.string();
  }

 private:
  fs::path path_;
  std::ofstream out_;
};

}  // namespace

std::vector<std::string> export_vtk(const std::string& db_path, const std::string& run_id,
                                    const std::string& dir) {
  ReportData data(db_path);
  auto status = data.run_status(run_id);
  if (!status) throw ReportError(fmt::format("run '{}' is not in '{}'", run_id, db_path));
  std::vector<db::StateSnapshot> snaps = data.state_snapshots(run_id);
  std::vector<engine::Crack> cracks = data.cracks(run_id);
  if (snaps.empty() && cracks.empty()) {
    throw ReportError(fmt::format("run '{}' ({}) has no state snapshot and no cracks stored",
                                  run_id, *status));
  }
  fs::create_directories(dir);
  std::vector<std::string> files;
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    const engine::Snapshot& s = snaps[k].state;
    const db::SnapshotExtras& ex = snaps[k].extras;
    const std::size_t n = s.x.size();
    std::vector<std::array<double, 2>> centres(n);
    for (std::size_t i = 0; i < n; ++i) centres[i] = {s.x[i], s.y[i]};
    std::string title = fmt::format("fracmap run {} particles t={} s", run_id, v(s.time));
    {
      VtkFile f(fs::path(dir) / fmt::format("particles_{:04d}.vtk", k), title);
      f.points(centres);
      f.vertices(n);
      f.data("POINT_DATA", n);
      f.scalars("radius", s.radius);
      f.vectors("velocity", s.vx, s.vy);
      f.scalars("pressure", s.pressure);
      std::vector<int> band(s.in_band.begin(), s.in_band.end());
      f.ints("in_band", band);
      files.push_back(f.close());
    }
    if (!ex.bonds.empty()) {
      VtkFile f(fs::path(dir) / fmt::format("bonds_{:04d}.vtk", k),
                fmt::format("fracmap run {} intact bonds t={} s", run_id, v(s.time)));
      f.points(centres);
      f.lines(ex.bonds);
      files.push_back(f.close());
    }
    {
      VtkFile f(fs::path(dir) / fmt::format("fluid_{:04d}.vtk", k),
                fmt::format("fracmap run {} fluid t={} s", run_id, v(s.time)));
      std::vector<std::array<double, 2>> pts;
      std::vector<double> p, area;
      if (!ex.domains.empty()) {
        for (const auto& d : ex.domains) {
          pts.push_back({d.x, d.y});
          p.push_back(d.pressure);
          area.push_back(d.area);
        }
      } else {
        for (std::size_t i = 0; i < n; ++i) {
          if (!(s.pressure[i] > 0.0)) continue;
          pts.push_back(centres[i]);
          p.push_back(s.pressure[i]);
          area.push_back(std::numbers::pi * s.radius[i] * s.radius[i]);
        }
      }
      f.points(pts);
      f.vertices(pts.size());
      f.data("POINT_DATA", pts.size());
      f.scalars("pressure", p);
      f.scalars(ex.domains.empty() ? "particle_area" : "domain_area", area);
      files.push_back(f.close());
    }
  }
  {
    VtkFile f(fs::path(dir) / "cracks.vtk", fmt::format("fracmap run {} cracks", run_id));
    std::vector<std::array<double, 2>> pts;
    std::vector<std::array<std::uint32_t, 2>> segs;
    std::vector<int> type, band;
    std::vector<double> time, energy, size;
    for (const auto& c : cracks) {
      double h = 0.5 * c.size, dx = h * std::cos(c.angle), dy = h * std::sin(c.angle);
      auto i0 = static_cast<std::uint32_t>(pts.size());
      pts.push_back({c.x - dx, c.y - dy});
      pts.push_back({c.x + dx, c.y + dy});
      segs.push_back({i0, i0 + 1});
      type.push_back(c.type == engine::CrackType::shear ? 1 : 0);
      band.push_back(c.in_band);
      time.push_back(c.time);
      energy.push_back(c.energy);
      size.push_back(c.size);
    }
    f.points(pts);
    f.lines(segs);
    f.data("CELL_DATA", segs.size());
    f.ints("type_shear", type);
    f.scalars("time", time);
    f.scalars("energy", energy);
    f.scalars("size", size);
    f.ints("in_band", band);
    files.push_back(f.close());
  }
  return files;
}

}  // namespace fracmap::report
