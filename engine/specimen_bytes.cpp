// A specimen's bytes (little-endian, versioned by kGenesisVersion) and back,
// and the key of the inputs that determine a specimen (genesis.h).
#include <bit>
#include <cstring>
#include <string>
#include <vector>

#include "engine/genesis.h"

namespace fracmap::engine {

namespace {

// Little-endian byte writer/reader for the specimen format.
struct Writer {
  std::vector<std::uint8_t> out;
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void bytes(const char* s, std::size_t n) { out.insert(out.end(), s, s + n); }
};

struct Reader {
  const std::vector<std::uint8_t>& in;
  std::size_t pos = 0;
  bool ok = true;
  std::uint64_t u64() {
    if (pos + 8 > in.size()) {
      ok = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(in[pos + static_cast<std::size_t>(i)]) << (8 * i);
    pos += 8;
    return v;
  }
  double f64() { return std::bit_cast<double>(u64()); }
};

void write_inputs(Writer& w, const Material& m, const SpecimenSpec& s) {
  for (double v : {m.density, m.contact_modulus, m.stiffness_ratio, m.friction, m.bond_modulus,
                   m.bond_stiffness_ratio, m.bond_radius_ratio, m.bond_tensile_mean,
                   m.bond_tensile_std, m.bond_shear_mean, m.bond_shear_std}) {
    w.f64(v);
  }
  for (double v : {s.width, s.height, s.radius_min, s.radius_ratio, s.porosity,
                   s.consolidation_strain, s.bond_gap}) {
    w.f64(v);
  }
  w.u64(s.seed);
  // A graded specimen's inputs go on after the uniform ones (the version
  // word says so), so a uniform specimen keeps its bytes and key.
  if (s.grading.graded()) {
    const Grading& g = s.grading;
    for (double v : {g.ratio, g.transition, g.margin}) w.f64(v);
    for (const std::vector<double>* box : {&g.box_x, &g.box_y}) {
      w.u64(box->size());
      for (double v : *box) w.f64(v);
    }
    w.u64(g.fine.size());
    for (const FineShape& f : g.fine) {
      for (double v : {f.cx, f.cy, f.theta, f.half_length, f.half_width, f.margin}) w.f64(v);
    }
  }
}

// The version word: kGenesisVersion, with kGradedFlag on a graded specimen.
constexpr std::uint64_t kGradedFlag = std::uint64_t{1} << 32;

std::uint64_t version_word(const SpecimenSpec& s) {
  return s.grading.graded() ? (kGenesisVersion | kGradedFlag) : kGenesisVersion;
}

void read_inputs(Reader& r, Material& m, SpecimenSpec& s, bool graded) {
  for (double* v : {&m.density, &m.contact_modulus, &m.stiffness_ratio, &m.friction,
                    &m.bond_modulus, &m.bond_stiffness_ratio, &m.bond_radius_ratio,
                    &m.bond_tensile_mean, &m.bond_tensile_std, &m.bond_shear_mean,
                    &m.bond_shear_std}) {
    *v = r.f64();
  }
  for (double* v : {&s.width, &s.height, &s.radius_min, &s.radius_ratio, &s.porosity,
                    &s.consolidation_strain, &s.bond_gap}) {
    *v = r.f64();
  }
  s.seed = r.u64();
  if (!graded) return;
  Grading& g = s.grading;
  for (double* v : {&g.ratio, &g.transition, &g.margin}) *v = r.f64();
  for (std::vector<double>* box : {&g.box_x, &g.box_y}) {
    const std::uint64_t nb = r.u64();
    if (!r.ok || nb > 2) {
      r.ok = false;
      return;
    }
    box->resize(nb);
    for (double& v : *box) v = r.f64();
  }
  const std::uint64_t nf = r.u64();
  if (!r.ok || nf > r.in.size() / 48) {
    r.ok = false;
    return;
  }
  g.fine.resize(nf);
  for (FineShape& f : g.fine) {
    for (double* v : {&f.cx, &f.cy, &f.theta, &f.half_length, &f.half_width, &f.margin}) *v = r.f64();
  }
  if (!g.graded()) r.ok = false;  // the flag says graded, the ratio does not
}

constexpr char kMagic[8] = {'F', 'M', 'S', 'P', 'E', 'C', '0', '1'};

}  // namespace

std::vector<std::uint8_t> to_bytes(const Specimen& s) {
  Writer w;
  w.bytes(kMagic, sizeof kMagic);
  w.u64(version_word(s.spec));
  write_inputs(w, s.material, s.spec);
  w.u64(s.x.size());
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    w.f64(s.x[i]);
    w.f64(s.y[i]);
    w.f64(s.radius[i]);
  }
  w.u64(s.bond_a.size());
  for (std::size_t k = 0; k < s.bond_a.size(); ++k) {
    w.u64(s.bond_a[k]);
    w.u64(s.bond_b[k]);
    w.f64(s.bond_tensile[k]);
    w.f64(s.bond_shear[k]);
  }
  for (double v : s.walls) w.f64(v);
  w.f64(s.porosity);
  w.f64(s.mean_coordination);
  w.u64(s.genesis_steps);
  w.u64(s.floaters_removed);
  return std::move(w.out);
}

bool from_bytes(const std::vector<std::uint8_t>& bytes, Specimen& out, std::string& error) {
  if (bytes.size() < sizeof kMagic + 8 ||
      std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    error = "not a fracmap specimen (bad magic)";
    return false;
  }
  Reader r{bytes, sizeof kMagic};
  const std::uint64_t version = r.u64();
  if ((version & ~kGradedFlag) != kGenesisVersion) {
    error = "specimen written by another genesis version";
    return false;
  }
  Specimen s;
  read_inputs(r, s.material, s.spec, (version & kGradedFlag) != 0);
  if (!r.ok) {
    error = "truncated or corrupt specimen (inputs)";
    return false;
  }
  std::uint64_t n = r.u64();
  if (!r.ok || n > bytes.size() / 24) {
    error = "truncated specimen (particles)";
    return false;
  }
  s.x.resize(n);
  s.y.resize(n);
  s.radius.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = r.f64();
    s.y[i] = r.f64();
    s.radius[i] = r.f64();
  }
  std::uint64_t m = r.u64();
  if (!r.ok || m > bytes.size() / 32) {
    error = "truncated specimen (bonds)";
    return false;
  }
  for (std::size_t k = 0; k < m; ++k) {
    std::uint64_t a = r.u64(), b = r.u64();
    if (a >= n || b >= n || a >= b) {
      error = "corrupt specimen (bond index)";
      return false;
    }
    s.bond_a.push_back(static_cast<std::uint32_t>(a));
    s.bond_b.push_back(static_cast<std::uint32_t>(b));
    s.bond_tensile.push_back(r.f64());
    s.bond_shear.push_back(r.f64());
  }
  for (double& v : s.walls) v = r.f64();
  s.porosity = r.f64();
  s.mean_coordination = r.f64();
  s.genesis_steps = r.u64();
  s.floaters_removed = static_cast<std::uint32_t>(r.u64());
  if (!r.ok || r.pos != bytes.size()) {
    error = "truncated or oversized specimen";
    return false;
  }
  out = std::move(s);
  return true;
}

std::string specimen_key(const Material& material, const SpecimenSpec& spec) {
  Writer w;
  w.u64(version_word(spec));
  write_inputs(w, material, spec);
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (std::uint8_t b : w.out) {
    h ^= b;
    h *= 0x100000001B3ull;
  }
  static const char* hex = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) s[static_cast<std::size_t>(i)] = hex[h & 15];
  return s;
}

}  // namespace fracmap::engine
