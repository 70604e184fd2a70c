#include "db/crack_rows.h"

#include <cstdint>
#include <variant>

#include "db/export.h"

namespace fracmap::db {

namespace {

std::uint32_t index(const Value& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<std::uint32_t>(*i);
  return 0;
}

}  // namespace

std::vector<engine::Crack> read_cracks(Connection& db, const std::string& run_id) {
  auto r = run_query(db, "SELECT time_s, x_m, y_m, angle_rad, size_m, energy_J, type, in_band, a, b, "
                         "bond FROM cracks WHERE run_id = " + sql_literal(run_id) + " ORDER BY seq");
  std::vector<engine::Crack> out;
  out.reserve(r.rows.size());
  for (const auto& row : r.rows) {
    engine::Crack c{};
    c.time = value_number(row[0]);
    c.x = value_number(row[1]);
    c.y = value_number(row[2]);
    c.angle = value_number(row[3]);
    c.size = value_number(row[4]);
    c.energy = value_number(row[5]);
    const auto* type = std::get_if<std::string>(&row[6]);
    c.type = type && *type == "shear" ? engine::CrackType::shear : engine::CrackType::tensile;
    c.in_band = value_number(row[7]) != 0.0 ? 1 : 0;
    c.a = index(row[8]);
    c.b = index(row[9]);
    c.bond = index(row[10]);
    out.push_back(c);
  }
  return out;
}

}  // namespace fracmap::db
