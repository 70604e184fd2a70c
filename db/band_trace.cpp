#include "db/band_trace.h"

#include <charconv>
#include <cmath>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

namespace fracmap::db {

std::string band_trace_json(std::size_t prefracture, const std::vector<engine::BandSample>& trace) {
  const std::size_t bins = trace.empty() ? 0 : trace.front().pressure.size();
  const bool fluid = !trace.empty() && trace.front().fluid.size() == bins;
  const bool peak = !trace.empty() && trace.front().peak.size() == bins;
  const bool sides = !trace.empty() && trace.front().slip.size() == bins && trace.front().opening.size() == bins;
  std::string t, v, p, vol, fl, bh, pk, sl, op;
  auto add = [](std::string& out, double x) {
    if (!std::isfinite(x)) throw Error("band_trace: a value is not finite");
    if (!out.empty()) out += ',';
    out += fmt::format("{}", x);
  };
  for (const engine::BandSample& s : trace) {
    if (s.pressure.size() != bins || s.volume.size() != bins || (fluid && s.fluid.size() != bins) ||
        (peak && s.peak.size() != bins) || (sides && (s.slip.size() != bins || s.opening.size() != bins))) {
      throw Error("band_trace: samples have different bin counts");
    }
    add(t, s.time);
    add(v, s.injected_volume);
    add(bh, s.borehole_pressure);
    for (std::size_t b = 0; b < bins; ++b) {
      add(p, s.pressure[b]);
      add(vol, s.volume[b]);
      if (fluid) add(fl, s.fluid[b]);
      if (peak) add(pk, s.peak[b]);
      if (sides) {
        add(sl, s.slip[b]);
        add(op, s.opening[b]);
      }
    }
  }
  return fmt::format(
      "{{\"prefracture\":{},\"bins\":{},\"samples\":{},\"t_s\":[{}],\"injected_m3\":[{}],"
      "\"borehole_Pa\":[{}],\"pressure_Pa\":[{}],\"volume_m3\":[{}],\"fluid_m3\":[{}],\"peak_Pa\":[{}],"
      "\"slip_m\":[{}],\"opening_m\":[{}]}}",
      prefracture, bins, trace.size(), t, v, bh, p, vol, fl, pk, sl, op);
}

std::vector<engine::BandSample> read_band_trace(Connection& guarded, const std::string& run_id,
                                                std::size_t prefracture) {
  // The payload read whole and its flat arrays parsed here: the query
  // guard refuses table-valued functions such as json_each.
  Statement q(guarded,
              "SELECT payload FROM snapshots WHERE run_id = ?1 AND kind = ?2 AND encoding = 'json' "
              "AND json_extract(payload, '$.prefracture') = ?3 ORDER BY seq LIMIT 1");
  q.bind(1, run_id).bind(2, kSnapshotKindBandTrace).bind(3, static_cast<std::int64_t>(prefracture));
  std::vector<engine::BandSample> out;
  if (!q.step()) return out;
  const std::string text = q.column_text(0);
  const std::string_view json(text);
  auto bad = [&](const char* what) {
    return Error(fmt::format("band_trace of run {} pre-fracture {}: {}", run_id, prefracture, what));
  };
  auto array = [&](std::string_view key, bool optional = false) {
    const std::string tag = fmt::format("\"{}\":[", key);
    const auto at = json.find(tag);
    std::vector<double> v;
    if (at == std::string_view::npos && optional) return v;
    if (at == std::string_view::npos) throw bad("an array is missing");
    const char* p = json.data() + at + tag.size();
    const char* end = json.data() + json.size();
    while (p < end && *p != ']') {
      double x = 0.0;
      auto [next, ec] = std::from_chars(p, end, x);
      if (ec != std::errc()) throw bad("a value is not a number");
      v.push_back(x);
      p = next;
      if (p < end && *p == ',') ++p;
    }
    return v;
  };
  const std::vector<double> head = array("t_s");
  const std::vector<double> inj = array("injected_m3"), bh = array("borehole_Pa");
  const std::vector<double> p = array("pressure_Pa"), vol = array("volume_m3"), fl = array("fluid_m3");
  const std::vector<double> pk = array("peak_Pa", true);  // rules 3 on (model 8)
  const std::vector<double> sl = array("slip_m", true), op = array("opening_m", true);  // model 9 on
  const std::size_t samples = head.size();
  const std::size_t bins = samples > 0 ? p.size() / samples : 0;
  if (inj.size() != samples || bh.size() != samples || p.size() != samples * bins ||
      vol.size() != samples * bins || (!fl.empty() && fl.size() != samples * bins) ||
      (!pk.empty() && pk.size() != samples * bins) || sl.size() != op.size() ||
      (!sl.empty() && sl.size() != samples * bins)) {
    throw bad("array sizes do not match");
  }
  out.resize(samples);
  for (std::size_t s = 0; s < samples; ++s) {
    engine::BandSample& b = out[s];
    b.time = head[s];
    b.injected_volume = inj[s];
    b.borehole_pressure = bh[s];
    const auto from = static_cast<std::ptrdiff_t>(s * bins), to = static_cast<std::ptrdiff_t>((s + 1) * bins);
    b.pressure.assign(p.begin() + from, p.begin() + to);
    b.volume.assign(vol.begin() + from, vol.begin() + to);
    if (!fl.empty()) b.fluid.assign(fl.begin() + from, fl.begin() + to);
    if (!pk.empty()) b.peak.assign(pk.begin() + from, pk.begin() + to);
    if (!sl.empty()) {
      b.slip.assign(sl.begin() + from, sl.begin() + to);
      b.opening.assign(op.begin() + from, op.begin() + to);
    }
  }
  return out;
}

}  // namespace fracmap::db
