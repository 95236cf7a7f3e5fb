// The dembreak adapter of minidem (SPEC §11, DESIGN "The adapter"): minidem::particles is a
// dembreak::ParticleStore. Ids are slot indices, stable across removal (particles.hpp).
#pragma once

#include <dembreak/concepts.hpp>

#include "particles.hpp"

template <> struct dembreak::particle_store_traits<minidem::particles> {
  using store = minidem::particles;
  using id_type = std::size_t;
  static double diameter(const store& s, id_type i) { return 2.0 * s.radius[i]; }
  static double mass(const store& s, id_type i) { return s.mass[i]; }
  static Eigen::Vector3d position(const store& s, id_type i) { return s.position[i]; }
  static Eigen::Vector3d velocity(const store& s, id_type i) { return s.velocity[i]; }
  static Eigen::Vector3d angular_velocity(const store& s, id_type i) {
    return s.angular_velocity[i];
  }
  static std::size_t material(const store& s, id_type i) { return s.material[i]; }
  static particle_state& state(store& s, id_type i) { return s.state[i]; }
};

static_assert(dembreak::ParticleStore<minidem::particles>);
