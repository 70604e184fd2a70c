#include "db/vtk_export.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "db/crack_rows.h"
#include "db/export.h"
#include "db/query.h"
#include "db/schema.h"
#include "db/snapshot_payload.h"

namespace fracmap::db {

namespace {

namespace fs = std::filesystem;

// Shortest round-trip text; non-finite values as 0 (VTK readers reject nan;
// none reach the database, this guards decoded payloads).
std::string v(double x) { return std::isfinite(x) ? fmt::format("{}", x) : "0"; }

struct Segment {
  double x0, y0, x1, y1;
};

// One PolyData piece: points, then vertices or lines, then data arrays.
class VtpFile {
 public:
  explicit VtpFile(fs::path path) : path_(std::move(path)) {}

  void points(const std::vector<std::array<double, 2>>& pts) { pts_ = pts; }
  void vertices() { verts_ = true; }
  void lines(const std::vector<std::array<std::uint32_t, 2>>& l) { lines_ = l; }
  void point_scalars(const char* name, const std::vector<double>& x) { add(point_data_, name, x, 1); }
  void point_ints(const char* name, const std::vector<int>& x) { add_ints(point_data_, name, x); }
  void point_vectors(const char* name, const std::vector<double>& x, const std::vector<double>& y) {
    std::vector<double> xyz;
    xyz.reserve(3 * x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      xyz.push_back(x[i]);
      xyz.push_back(y[i]);
      xyz.push_back(0.0);
    }
    add(point_data_, name, xyz, 3);
  }
  void cell_scalars(const char* name, const std::vector<double>& x) { add(cell_data_, name, x, 1); }
  void cell_ints(const char* name, const std::vector<int>& x) { add_ints(cell_data_, name, x); }

  std::string write() const {
    const std::size_t n = pts_.size();
    const std::size_t nv = verts_ ? n : 0, nl = lines_.size();
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        << "<PolyData>\n"
        << fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" "
                       "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
                       n, nv, nl);
    out << "<PointData>\n" << point_data_ << "</PointData>\n";
    out << "<CellData>\n" << cell_data_ << "</CellData>\n";
    out << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto& p : pts_) out << v(p[0]) << ' ' << v(p[1]) << " 0\n";
    out << "</DataArray>\n</Points>\n";
    if (nv > 0) {
      out << "<Verts>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
      for (std::size_t i = 0; i < n; ++i) out << i << '\n';
      out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
      for (std::size_t i = 0; i < n; ++i) out << i + 1 << '\n';
      out << "</DataArray>\n</Verts>\n";
    }
    if (nl > 0) {
      out << "<Lines>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
      for (const auto& e : lines_) out << e[0] << ' ' << e[1] << '\n';
      out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
      for (std::size_t i = 0; i < nl; ++i) out << 2 * (i + 1) << '\n';
      out << "</DataArray>\n</Lines>\n";
    }
    out << "</Piece>\n</PolyData>\n</VTKFile>\n";
    out.close();
    if (!out) throw Error(fmt::format("cannot write '{}'", path_.string()));
    return path_.string();
  }

 private:
  static void add(std::string& to, const char* name, const std::vector<double>& x, int comps) {
    std::ostringstream s;
    s << "<DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"" << comps
      << "\" format=\"ascii\">\n";
    for (double a : x) s << v(a) << '\n';
    s << "</DataArray>\n";
    to += s.str();
  }
  static void add_ints(std::string& to, const char* name, const std::vector<int>& x) {
    std::ostringstream s;
    s << "<DataArray type=\"Int32\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (int a : x) s << a << '\n';
    s << "</DataArray>\n";
    to += s.str();
  }

  fs::path path_;
  std::vector<std::array<double, 2>> pts_;
  bool verts_ = false;
  std::vector<std::array<std::uint32_t, 2>> lines_;
  std::string point_data_, cell_data_;
};

// The simulated time at which the injection began, as the run stored it
// (its outcomes' metrics, or its field results); none when not stored.
std::optional<double> injection_start(Connection& db, const std::string& run_id) {
  const std::string lit = sql_literal(run_id);
  for (const std::string& sql :
       {"SELECT json_extract(metrics_json, '$.injection_start_s') FROM outcomes WHERE run_id = " +
            lit + " ORDER BY prefracture LIMIT 1",
        std::string("SELECT injection_start_s FROM field_results WHERE run_id = ") + lit}) {
    try {
      auto r = run_query(db, sql);
      if (!r.rows.empty()) {
        if (const auto* d = std::get_if<double>(&r.rows[0][0])) return *d;
        if (const auto* i = std::get_if<std::int64_t>(&r.rows[0][0])) return static_cast<double>(*i);
      }
    } catch (const Error&) {
      // An older schema without field_results: nothing stored there.
    }
  }
  return std::nullopt;
}

std::string write_cracks(const fs::path& path, const std::vector<engine::Crack>& cracks,
                         std::size_t count, std::optional<double> start) {
  VtpFile f(path);
  std::vector<std::array<double, 2>> pts;
  std::vector<std::array<std::uint32_t, 2>> segs;
  std::vector<int> type, band;
  std::vector<double> time, since, energy, size;
  for (std::size_t k = 0; k < count && k < cracks.size(); ++k) {
    const engine::Crack& c = cracks[k];
    const double h = 0.5 * c.size, dx = h * std::cos(c.angle), dy = h * std::sin(c.angle);
    const auto i0 = static_cast<std::uint32_t>(pts.size());
    pts.push_back({c.x - dx, c.y - dy});
    pts.push_back({c.x + dx, c.y + dy});
    segs.push_back({i0, i0 + 1});
    type.push_back(c.type == engine::CrackType::shear ? 1 : 0);
    band.push_back(c.in_band);
    time.push_back(c.time);
    if (start) since.push_back(c.time - *start);
    energy.push_back(c.energy);
    size.push_back(c.size);
  }
  f.points(pts);
  f.lines(segs);
  f.cell_ints("type_shear", type);
  f.cell_scalars("time", time);
  if (start) f.cell_scalars("injection_time", since);
  f.cell_scalars("energy", energy);
  f.cell_scalars("size", size);
  f.cell_ints("in_band", band);
  return f.write();
}

}  // namespace

std::vector<std::string> export_vtk(const std::string& db_path, const std::string& run_id,
                                    const std::string& dir) {
  Connection db = open_read_only(db_path);
  db.exec("PRAGMA query_only = ON");
  std::vector<StateSnapshot> snaps;
  std::vector<engine::Crack> cracks;
  std::optional<double> start;
  db.exec("BEGIN");  // one snapshot of the file for all reads
  try {
    const std::string lit = sql_literal(run_id);
    auto status = run_query(db, "SELECT status FROM runs WHERE run_id = " + lit);
    if (status.rows.empty()) {
      throw ExportError(fmt::format("run '{}' is not in '{}'", run_id, db_path));
    }
    auto rows = run_query(db, fmt::format("SELECT payload FROM snapshots WHERE run_id = {} AND "
                                          "kind = {} AND encoding = 'binary' ORDER BY time_s, seq",
                                          lit, sql_literal(kSnapshotKindState)));
    for (const auto& row : rows.rows) {
      if (const auto* blob = std::get_if<Blob>(&row[0])) snaps.push_back(decode_snapshot(blob->bytes));
    }
    cracks = read_cracks(db, run_id);
    start = injection_start(db, run_id);
    if (snaps.empty() && cracks.empty()) {
      throw ExportError(fmt::format("run '{}' ({}) has no state snapshot and no cracks stored",
                                    run_id, std::get<std::string>(status.rows[0][0])));
    }
  } catch (...) {
    db.exec("COMMIT");
    throw;
  }
  db.exec("COMMIT");

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(fmt::format("cannot create directory '{}': {}", dir, ec.message()));
  std::vector<std::string> files;
  std::string collection;  // the DataSet lines of run.pvd
  auto entry = [&](double t, int part, const std::string& path) {
    collection += fmt::format("  <DataSet timestep=\"{}\" group=\"\" part=\"{}\" file=\"{}\"/>\n",
                              v(t), part, fs::path(path).filename().string());
  };
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    const engine::Snapshot& s = snaps[k].state;
    const SnapshotExtras& ex = snaps[k].extras;
    const std::size_t n = s.x.size();
    std::vector<std::array<double, 2>> centres(n);
    for (std::size_t i = 0; i < n; ++i) centres[i] = {s.x[i], s.y[i]};
    {
      VtpFile f(fs::path(dir) / fmt::format("particles_{:04d}.vtp", k));
      f.points(centres);
      f.vertices();
      f.point_scalars("radius", s.radius);
      f.point_vectors("velocity", s.vx, s.vy);
      f.point_scalars("pressure", s.pressure);
      f.point_ints("in_band", std::vector<int>(s.in_band.begin(), s.in_band.end()));
      files.push_back(f.write());
      entry(s.time, 0, files.back());
    }
    if (!ex.bonds.empty()) {
      VtpFile f(fs::path(dir) / fmt::format("bonds_{:04d}.vtp", k));
      f.points(centres);
      f.lines(ex.bonds);
      files.push_back(f.write());
      entry(s.time, 1, files.back());
    }
    {
      VtpFile f(fs::path(dir) / fmt::format("fluid_{:04d}.vtp", k));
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
      f.vertices();
      f.point_scalars("pressure", p);
      f.point_scalars(ex.domains.empty() ? "particle_area" : "domain_area", area);
      files.push_back(f.write());
      entry(s.time, 2, files.back());
    }
    // The snapshot counts the cracks recorded by its time; cracks are stored
    // in that order (seq), so its cracks are the first ones.
    files.push_back(write_cracks(fs::path(dir) / fmt::format("cracks_{:04d}.vtp", k), cracks,
                                 s.cracks, start));
    entry(s.time, 3, files.back());
  }
  files.push_back(write_cracks(fs::path(dir) / "cracks.vtp", cracks, cracks.size(), start));
  if (!snaps.empty()) {
    const fs::path pvd = fs::path(dir) / "run.pvd";
    std::ofstream out(pvd, std::ios::binary | std::ios::trunc);
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        << "<Collection>\n"
        << collection << "</Collection>\n</VTKFile>\n";
    out.close();
    if (!out) throw Error(fmt::format("cannot write '{}'", pvd.string()));
    files.push_back(pvd.string());
  }
  return files;
}

}  // namespace fracmap::db
