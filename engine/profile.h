#pragma once
// Time spent per step stage, in seconds of wall clock. Timing a stage is
// two steady_clock reads; it is always on.
#include <array>
#include <chrono>
#include <cstddef>
#include <string_view>

namespace fracmap::engine {

enum class Stage : std::size_t {
  refresh_neighbors = 0,
  update_contacts,
  contact_forces,  // with the parallel bonds of the pairs in the list
  bond_forces,     // bonds whose pair is beyond the Verlet skin
  break_bonds,
  fluid_step,
  wall_forces,
  gather_forces,
  integrate,
  seismic_events,  // the seismic tracker after each step (simulation.cpp), not World::step
  count
};

inline constexpr std::array<std::string_view, static_cast<std::size_t>(Stage::count)> kStageNames{
    "refresh_neighbors", "update_contacts", "contact_forces", "bond_forces", "break_bonds",
    "fluid_step",        "wall_forces",     "gather_forces",  "integrate",   "seismic_events"};

struct Profile {
  std::array<double, static_cast<std::size_t>(Stage::count)> seconds{};
  std::array<unsigned long long, static_cast<std::size_t>(Stage::count)> calls{};
};

// Adds the lifetime of the scope to one stage.
class StageTimer {
 public:
  StageTimer(Profile& p, Stage s) : p_(p), s_(static_cast<std::size_t>(s)),
                                    t0_(std::chrono::steady_clock::now()) {}
  ~StageTimer() {
    p_.seconds[s_] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    p_.calls[s_] += 1;
  }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  Profile& p_;
  std::size_t s_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace fracmap::engine
