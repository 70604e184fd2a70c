#pragma once
// The payload of a `snapshots` row of kind "state": particle state at one
// time, for the report's field figures and `fracmap export --vtk`.
// Format (docs/decisions/0006-report-and-snapshots.md), all little-endian:
//
//   char[8] magic "FMSNAP1\0"      u32 version (1)        u32 flags
//   f64 time_s                     u64 cracks             u64 n (particles)
//   f64 centre_x, centre_y         (borehole centre; NaN when unknown)
//   f64 x[n], y[n], radius[n], vx[n], vy[n], pressure[n]   (m, m/s, Pa)
//   u8  in_band[n]
//   flags bit 0 (bonds):   u64 m;  u32 a[m], b[m]         (intact bonds)
//   flags bit 1 (domains): u64 k;  f64 x[k], y[k], pressure[k], area[k]
//
// The row is stored with encoding 'binary'. Decoding checks the magic, the
// version and that the byte count matches exactly.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "db/records.h"
#include "db/sqlite.h"
#include "engine/simulation.h"

namespace fracmap::db {

inline constexpr const char* kSnapshotKindState = "state";
// The pore-pressure field at the end of a run: the same format with no
// particles and the domains section (pressure, pore volume per metre), so
// `fracmap classify` can classify the stored run again.
inline constexpr const char* kSnapshotKindFinalFluid = "final_fluid";
// The same for a field during the run: where a pre-fracture's pressurised
// fraction peaked (engine::SimulationResult::peak_pressure).
inline constexpr const char* kSnapshotKindPeakFluid = "peak_fluid";
inline constexpr std::uint32_t kSnapshotVersion = 1;

// A malformed payload.
struct SnapshotError : Error {
  using Error::Error;
};

// One fluid domain (a pore of the fluid network) at the snapshot time.
struct FluidDomain {
  double x = 0.0, y = 0.0;   // m, centroid
  double pressure = 0.0;     // Pa
  double area = 0.0;         // m^2 (volume per metre of thickness)
};

// What engine::Snapshot does not carry but the runner may know.
struct SnapshotExtras {
  std::vector<std::array<std::uint32_t, 2>> bonds;  // intact bonds (particle a, b)
  std::vector<FluidDomain> domains;
  double centre_x = 0.0, centre_y = 0.0;  // m, borehole centre
  bool has_centre = false;
};

// A decoded payload: the snapshot plus the optional sections.
struct StateSnapshot {
  engine::Snapshot state;
  SnapshotExtras extras;
};

// Bytes of the payload.
std::string encode_snapshot(const engine::Snapshot& s, const SnapshotExtras& extras = {});
// The snapshots row the runner adds to RunRecord::snapshots.
SnapshotRecord snapshot_record(const engine::Snapshot& s, const SnapshotExtras& extras = {});
// Throws SnapshotError on a payload that is not exactly this format.
StateSnapshot decode_snapshot(std::string_view bytes);

}  // namespace fracmap::db
