#include "db/band_trace.h"

#include <cmath>

#include <fmt/format.h>

namespace fracmap::db {

namespace {

std::string sql_text(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += '\'';
    out += c;
  }
  return out + "'";
}

double as_double(const Value& v) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  throw Error("band_trace: a value is not a number");
}

}  // namespace

std::string band_trace_json(std::size_t prefracture, const std::vector<engine::BandSample>& trace) {
  const std::size_t bins = trace.empty() ? 0 : trace.front().pressure.size();
  const bool fluid = !trace.empty() && trace.front().fluid.size() == bins;
  std::string t, v, p, vol, fl, bh;
  auto add = [](std::string& out, double x) {
    if (!std::isfinite(x)) throw Error("band_trace: a value is not finite");
    if (!out.empty()) out += ',';
    out += fmt::format("{}", x);
  };
  for (const engine::BandSample& s : trace) {
    if (s.pressure.size() != bins || s.volume.size() != bins || (fluid && s.fluid.size() != bins)) {
      throw Error("band_trace: samples have different bin counts");
    }
    add(t, s.time);
    add(v, s.injected_volume);
    add(bh, s.borehole_pressure);
    for (std::size_t b = 0; b < bins; ++b) {
      add(p, s.pressure[b]);
      add(vol, s.volume[b]);
      if (fluid) add(fl, s.fluid[b]);
    }
  }
  return fmt::format(
      "{{\"prefracture\":{},\"bins\":{},\"samples\":{},\"t_s\":[{}],\"injected_m3\":[{}],"
      "\"borehole_Pa\":[{}],\"pressure_Pa\":[{}],\"volume_m3\":[{}],\"fluid_m3\":[{}]}}",
      prefracture, bins, trace.size(), t, v, bh, p, vol, fl);
}

std::vector<engine::BandSample> read_band_trace(Connection& guarded, const std::string& run_id,
                                                std::size_t prefracture) {
  const std::string row = fmt::format(
      "(SELECT payload FROM snapshots WHERE run_id = {} AND kind = '{}' AND encoding = 'json' "
      "AND json_extract(payload, '$.prefracture') = {} ORDER BY seq LIMIT 1)",
      sql_text(run_id), kSnapshotKindBandTrace, prefracture);
  auto head = run_query(guarded, fmt::format("SELECT json_extract(p, '$.bins'), "
                                             "json_extract(p, '$.samples') FROM (SELECT {} AS p)",
                                             row));
  std::vector<engine::BandSample> out;
  if (head.rows.empty() || std::holds_alternative<std::monostate>(head.rows[0][0])) return out;
  const auto bins = static_cast<std::size_t>(as_double(head.rows[0][0]));
  const auto samples = static_cast<std::size_t>(as_double(head.rows[0][1]));
  auto array = [&](const char* key) {
    auto r = run_query(guarded, fmt::format("SELECT value FROM json_each({}, '$.{}') ORDER BY key", row, key));
    std::vector<double> v;
    v.reserve(r.rows.size());
    for (const auto& x : r.rows) v.push_back(as_double(x[0]));
    return v;
  };
  const std::vector<double> t = array("t_s"), inj = array("injected_m3"), bh = array("borehole_Pa");
  const std::vector<double> p = array("pressure_Pa"), vol = array("volume_m3"), fl = array("fluid_m3");
  if (t.size() != samples || inj.size() != samples || bh.size() != samples ||
      p.size() != samples * bins || vol.size() != samples * bins ||
      (!fl.empty() && fl.size() != samples * bins)) {
    throw Error(fmt::format("band_trace of run {} pre-fracture {}: array sizes do not match", run_id,
                            prefracture));
  }
  out.resize(samples);
  for (std::size_t s = 0; s < samples; ++s) {
    engine::BandSample& b = out[s];
    b.time = t[s];
    b.injected_volume = inj[s];
    b.borehole_pressure = bh[s];
    const auto from = static_cast<std::ptrdiff_t>(s * bins), to = static_cast<std::ptrdiff_t>((s + 1) * bins);
    b.pressure.assign(p.begin() + from, p.begin() + to);
    b.volume.assign(vol.begin() + from, vol.begin() + to);
    if (!fl.empty()) b.fluid.assign(fl.begin() + from, fl.begin() + to);
  }
  return out;
}

}  // namespace fracmap::db
