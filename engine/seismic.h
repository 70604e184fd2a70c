#pragma once
// Induced seismicity (PHYSICS.md 3, after Hazzard & Young 2002). Bond
// breaks are clustered into events in space and time; each event's moment
// tensor is summed from the change of the contact forces around its source
// particles, every step while it is active, and the tensor at the largest
// scalar moment is kept.
//
// 2D: forces are per metre of thickness t, so every moment here (M_ij, M0)
// is in N*m per metre of thickness, and Mw is computed from that number as
// if it were N*m. Say so wherever magnitudes appear.
//
// Cost: observe() is O(1) while no event is active; an active event costs
// O(contacts of its source particles) per step. Serial and deterministic.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/analysis.h"
#include "engine/world.h"

namespace fracmap::engine {

enum class SourceType : std::uint8_t { shear = 0, explosive = 1, implosive = 2 };

std::string_view to_string(SourceType t);

struct SeismicEvent {
  double time = 0.0;          // s, time of the first crack
  double peak_time = 0.0;     // s, when the scalar moment was largest
  double duration = 0.0;      // s, first crack to the end of activity (duration rule)
  double x = 0.0, y = 0.0;    // m, centroid of its cracks
  double extent = 0.0;        // m, diameter about the centroid holding all source particles
  std::uint32_t cracks_tensile = 0, cracks_shear = 0;
  std::uint32_t source_particles = 0;
  // Moment tensor at the largest M0, symmetrised (M12 = (M_xy + M_yx)/2);
  // N*m per metre of thickness.
  double m11 = 0.0, m12 = 0.0, m22 = 0.0;
  double m0 = 0.0;            // N*m per metre of thickness
  double mw = 0.0;            // -, (2/3)*log10(M0) - 6 (2D: M0 per metre of thickness)
  SourceType type = SourceType::shear;

  std::uint32_t cracks() const { return cracks_tensile + cracks_shear; }
};

// M0 = sqrt((l1^2 + l2^2)/2) of the symmetric 2x2 tensor (PHYSICS.md 3).
double scalar_moment(double m11, double m12, double m22);
// Mw = (2/3)*log10(M0) - 6, M0 in N*m (per metre of thickness in 2D).
// Returns -inf for M0 <= 0.
double moment_magnitude(double m0);
// R = iso/(|iso| + dev) (see SeismicSettings::type_threshold); 0 for a zero tensor.
double isotropic_ratio(double m11, double m12, double m22);
SourceType source_type(double m11, double m12, double m22, double threshold);

// Shear-wave speed estimate c_s = sqrt(G/rho_bulk) for a bonded packing:
// E ~ (E_c + lambda*E_b)/2 (the shipped calibrations, lambda = 1 and
// E_b = E_c, have E/E_c = 0.95..1.15), nu from the hexagonal-packing
// formula nu = (kn - ks)/(3kn + ks) with kn ~ E_c + lambda*E_b and
// ks ~ E_c/kappa + lambda*E_b/kappa_b, G = E/(2(1 + nu)); rho_bulk is the
// particle mass (mass scaling included, as the waves see it) over the area
// of the particles' bounding box times t. Within a few percent of the
// measured E, nu of lab/fast.
double estimate_shear_wave_speed(const World& w);

// The same estimate's bulk density and both wave speeds: c_s as above and
// the P-wave speed c_p = sqrt(M/rho_bulk), M = E/(1 - nu^2) (the 2D P-wave
// modulus, tests/engine/test_wave.cpp). The absorbing walls' impedances.
struct WaveSpeeds {
  double density = 0.0;  // kg/m^3, rho_bulk
  double p = 0.0;        // m/s
  double s = 0.0;        // m/s
};
WaveSpeeds estimate_wave_speeds(const World& w);

class SeismicTracker {
 public:
  explicit SeismicTracker(const SeismicSettings& settings = {});

  // Takes the world's current cracks as already seen (they are not
  // events), fixes the cluster radius and the shear-wave speed.
  void begin(const World& w);
  // After every step: clusters the new cracks (w.cracks[seen..]), grows
  // the moment tensor of every active event and closes the events whose
  // duration has passed. Particle indices must stay fixed between begin()
  // and finish() (no remove_particles); contact slots may be renumbered.
  void observe(const World& w);
  // Closes the events still active and returns every event, in order of
  // their first crack.
  std::vector<SeismicEvent> finish();

  // Events started so far (closed and active).
  std::size_t event_count() const { return closed_.size() + active_.size(); }
  std::size_t active_count() const { return active_.size(); }
  double cluster_radius() const { return cluster_radius_; }   // m
  double shear_wave_speed() const { return shear_wave_speed_; }  // m/s
  const SeismicSettings& settings() const { return settings_; }

 private:
  struct Active {
    std::uint32_t id = 0;
    SeismicEvent ev;
    double end_time = 0.0;                  // s, closes once w.time passes it
    double sum_x = 0.0, sum_y = 0.0;        // m, for the centroid
    std::vector<double> crack_x, crack_y;   // m, its cracks
    std::vector<std::uint32_t> sources;     // sorted particle ids
    // Force on `other` exerted by `source` through their pair (contact +
    // bond) when `source` joined; keyed by particles, not slots, because
    // Verlet rebuilds renumber contacts.
    std::vector<std::uint32_t> start_source, start_other;
    std::vector<double> start_fx, start_fy;  // N
  };

  void join(Active& e, const World& w, const Crack& c);
  void add_source(Active& e, const World& w, std::uint32_t p);
  void update_extent(Active& e, const World& w) const;
  void evaluate(Active& e, const World& w) const;
  void close(Active& e);

  SeismicSettings settings_;
  double cluster_radius_ = 0.0;
  double shear_wave_speed_ = 0.0;
  std::size_t seen_ = 0;
  std::uint32_t next_id_ = 0;
  std::vector<Active> active_;
  std::vector<std::pair<std::uint32_t, SeismicEvent>> closed_;
};

}  // namespace fracmap::engine
