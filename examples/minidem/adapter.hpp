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
  static void remove(store& s, id_type i) { s.remove(i); }
  static id_type insert(store& s, const fragment& f) {
    const auto id = s.insert({.position = f.position,
                              .velocity = f.velocity,
                              .angular_velocity = f.angular_velocity,
                              .radius = 0.5 * f.diameter,
                              .density = 0.0,
                              .mass = f.mass,
                              .material = static_cast<std::uint32_t>(f.material)});
    s.state[id] = f.state;
    return id;
  }
};

static_assert(dembreak::ParticleStore<minidem::particles>);
