#pragma once
// Energy bookkeeping (J per metre of thickness). Path terms accumulate each
// step; state terms are evaluated on demand. Balance: boundary work + fluid
// work = strain + kinetic + damping + friction + released by breaks +
// absorbed by absorbing walls.
#include <cmath>
#include <initializer_list>

namespace fracmap::engine {

struct Energy {
  // Accumulated (path) terms.
  double boundary_work = 0.0;   // work done by the walls on the specimen
  double fluid_work = 0.0;      // work done by fluid pressure on the particles
  double damping = 0.0;         // dissipated by local damping
  double friction = 0.0;        // dissipated by frictional slip
  double released = 0.0;        // strain energy held by bonds when they broke
  double absorbed = 0.0;        // taken out by the absorbing walls' dashpots (walls.h)
  // State terms (from the last evaluation).
  double strain_contacts = 0.0; // 0.5*Fn^2/Kn + 0.5*Fs^2/Ks
  double strain_bonds = 0.0;    // 0.5*Fn^2/(kn A) + 0.5*Fs^2/(ks A) + 0.5*M^2/(kn I)
  double kinetic = 0.0;         // translational + rotational, from v(t-dt/2).v(t+dt/2)

  double initial = 0.0;         // strain + kinetic when bookkeeping started

  double input() const { return initial + boundary_work + fluid_work; }
  double stored_and_lost() const {
    return strain_contacts + strain_bonds + kinetic + damping + friction + released + absorbed;
  }
  // Relative balance error against the largest term involved.
  double relative_error() const {
    double scale = std::fabs(input());
    for (double t : {strain_contacts, strain_bonds, kinetic, damping, friction, released, absorbed}) {
      scale = std::fmax(scale, std::fabs(t));
    }
    return scale > 0.0 ? std::fabs(input() - stored_and_lost()) / scale : 0.0;
  }
};

}  // namespace fracmap::engine
