#include "db/snapshot_payload.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include <fmt/format.h>

namespace fracmap::db {

namespace {

static_assert(std::endian::native == std::endian::little,
              "the snapshot payload is little-endian; add byte swapping for this target");

constexpr char kMagic[8] = {'F', 'M', 'S', 'N', 'A', 'P', '1', '\0'};
constexpr std::uint32_t kFlagBonds = 1u;
constexpr std::uint32_t kFlagDomains = 2u;

template <typename T>
void put(std::string& out, T v) {
  char buf[sizeof(T)];
  std::memcpy(buf, &v, sizeof(T));
  out.append(buf, sizeof(T));
}

template <typename T>
void put_all(std::string& out, const std::vector<T>& v) {
  if (v.empty()) return;
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

class Cursor {
 public:
  explicit Cursor(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <typename T>
  std::vector<T> get_all(std::size_t n) {
    if (n > (bytes_.size() - pos_) / sizeof(T)) {
      throw SnapshotError(fmt::format("snapshot payload truncated: {} items of {} bytes at byte {}",
                                      n, sizeof(T), pos_));
    }
    std::vector<T> v(n);
    if (n > 0) std::memcpy(v.data(), bytes_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  std::size_t count() {
    auto n = get<std::uint64_t>();
    if (n > bytes_.size()) throw SnapshotError(fmt::format("snapshot payload: bad count {}", n));
    return static_cast<std::size_t>(n);
  }
  void need(std::size_t k) const {
    if (bytes_.size() - pos_ < k) {
      throw SnapshotError(fmt::format("snapshot payload truncated at byte {}", pos_));
    }
  }
  bool at_end() const { return pos_ == bytes_.size(); }
  std::size_t pos() const { return pos_; }

 private:
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

void check_sizes(const engine::Snapshot& s) {
  const std::size_t n = s.x.size();
  if (s.y.size() != n || s.radius.size() != n || s.vx.size() != n || s.vy.size() != n ||
      s.pressure.size() != n || s.in_band.size() != n) {
    throw SnapshotError(fmt::format(
        "snapshot arrays differ in length (x {}, y {}, radius {}, vx {}, vy {}, pressure {}, "
        "in_band {})",
        n, s.y.size(), s.radius.size(), s.vx.size(), s.vy.size(), s.pressure.size(),
        s.in_band.size()));
  }
}

}  // namespace

std::string encode_snapshot(const engine::Snapshot& s, const SnapshotExtras& extras) {
  check_sizes(s);
  const std::size_t n = s.x.size();
  for (const auto& bond : extras.bonds) {
    if (bond[0] >= n || bond[1] >= n) {
      throw SnapshotError(fmt::format("snapshot bond ({}, {}) names a particle beyond {}", bond[0],
                                      bond[1], n));
    }
  }
  std::uint32_t flags = 0;
  if (!extras.bonds.empty()) flags |= kFlagBonds;
  if (!extras.domains.empty()) flags |= kFlagDomains;
  std::string out;
  out.reserve(64 + n * 49 + extras.bonds.size() * 8 + extras.domains.size() * 32);
  out.append(kMagic, sizeof kMagic);
  put(out, kSnapshotVersion);
  put(out, flags);
  put(out, s.time);
  put(out, static_cast<std::uint64_t>(s.cracks));
  put(out, static_cast<std::uint64_t>(n));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  put(out, extras.has_centre ? extras.centre_x : nan);
  put(out, extras.has_centre ? extras.centre_y : nan);
  put_all(out, s.x);
  put_all(out, s.y);
  put_all(out, s.radius);
  put_all(out, s.vx);
  put_all(out, s.vy);
  put_all(out, s.pressure);
  put_all(out, s.in_band);
  if (flags & kFlagBonds) {
    put(out, static_cast<std::uint64_t>(extras.bonds.size()));
    for (const auto& bond : extras.bonds) put(out, bond[0]);
    for (const auto& bond : extras.bonds) put(out, bond[1]);
  }
  if (flags & kFlagDomains) {
    put(out, static_cast<std::uint64_t>(extras.domains.size()));
    for (const auto& d : extras.domains) put(out, d.x);
    for (const auto& d : extras.domains) put(out, d.y);
    for (const auto& d : extras.domains) put(out, d.pressure);
    for (const auto& d : extras.domains) put(out, d.area);
  }
  return out;
}

SnapshotRecord snapshot_record(const engine::Snapshot& s, const SnapshotExtras& extras) {
  return {s.time, kSnapshotKindState, true, encode_snapshot(s, extras)};
}

StateSnapshot decode_snapshot(std::string_view bytes) {
  Cursor c(bytes);
  c.need(sizeof kMagic);
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw SnapshotError("not a fracmap state snapshot (bad magic)");
  }
  c.get_all<char>(sizeof kMagic);
  auto version = c.get<std::uint32_t>();
  if (version != kSnapshotVersion) {
    throw SnapshotError(fmt::format("snapshot payload version {} is unknown (expected {})",
                                    version, kSnapshotVersion));
  }
  auto flags = c.get<std::uint32_t>();
  if (flags & ~(kFlagBonds | kFlagDomains)) {
    throw SnapshotError(fmt::format("snapshot payload has unknown flags {:#x}", flags));
  }
  StateSnapshot out;
  engine::Snapshot& s = out.state;
  s.time = c.get<double>();
  s.cracks = static_cast<std::size_t>(c.get<std::uint64_t>());
  const std::size_t n = c.count();
  double cx = c.get<double>(), cy = c.get<double>();
  if (std::isfinite(cx) && std::isfinite(cy)) {
    out.extras.has_centre = true;
    out.extras.centre_x = cx;
    out.extras.centre_y = cy;
  }
  s.x = c.get_all<double>(n);
  s.y = c.get_all<double>(n);
  s.radius = c.get_all<double>(n);
  s.vx = c.get_all<double>(n);
  s.vy = c.get_all<double>(n);
  s.pressure = c.get_all<double>(n);
  s.in_band = c.get_all<std::uint8_t>(n);
  if (flags & kFlagBonds) {
    const std::size_t m = c.count();
    auto a = c.get_all<std::uint32_t>(m);
    auto b = c.get_all<std::uint32_t>(m);
    out.extras.bonds.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
      if (a[i] >= n || b[i] >= n) throw SnapshotError("snapshot bond names a missing particle");
      out.extras.bonds[i] = {a[i], b[i]};
    }
  }
  if (flags & kFlagDomains) {
    const std::size_t k = c.count();
    auto x = c.get_all<double>(k);
    auto y = c.get_all<double>(k);
    auto p = c.get_all<double>(k);
    auto area = c.get_all<double>(k);
    out.extras.domains.resize(k);
    for (std::size_t i = 0; i < k; ++i) out.extras.domains[i] = {x[i], y[i], p[i], area[i]};
  }
  if (!c.at_end()) {
    throw SnapshotError(fmt::format("snapshot payload has {} trailing bytes",
                                    bytes.size() - c.pos()));
  }
  return out;
}

}  // namespace fracmap::db
