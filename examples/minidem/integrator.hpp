// Velocity Verlet with rotation for spheres (DESIGN "The reference mini-DEM"):
//   v(t + dt/2) = v(t) + F(t)/m · dt/2,   ω(t + dt/2) = ω(t) + τ(t)/I · dt/2    (kick)
//   x(t + dt)   = x(t) + v(t + dt/2) · dt                                     (drift)
//   forces at t + dt from x(t + dt) and the half-step velocities, then a second kick.
// Spheres need no orientation. A free slot has inverse mass 0, so kicks leave it at rest.
#pragma once

#include <cstddef>

#include "particles.hpp"

namespace minidem::integrator {

/// Half of a velocity update over [begin, end).
inline void kick(particles& p, double half_dt, std::size_t begin, std::size_t end) {
  for (std::size_t k = begin; k < end; ++k) {
    p.velocity[k] += (half_dt * p.inverse_mass[k]) * p.force[k];
    p.angular_velocity[k] += (half_dt * p.inverse_inertia[k]) * p.torque[k];
  }
}

/// Position update over [begin, end).
inline void drift(particles& p, double dt, std::size_t begin, std::size_t end) {
  for (std::size_t k = begin; k < end; ++k)
    p.position[k] += dt * p.velocity[k];
}

} // namespace minidem::integrator
