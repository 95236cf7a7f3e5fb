// A minimal ParticleStore for the tests: particles in a std::vector, removed ones flagged (so
// ids stay stable, as the adapter requires).
#pragma once

#include <dembreak/concepts.hpp>

#include <numbers>
#include <vector>

namespace dembreak::test {

struct particle {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  double diameter = 0.01;
  double mass = 0.0;
  std::size_t material = 0;
  particle_state state{};
  bool alive = true;
  std::size_t parent = ~std::size_t{0}; // index of the parent, for fragments
};

struct vector_store {
  std::vector<particle> particles;

  std::size_t add(double diameter, double density, std::size_t material = 0) {
    particle p;
    p.diameter = diameter;
    p.mass = density * std::numbers::pi / 6.0 * diameter * diameter * diameter;
    p.material = material;
    particles.push_back(p);
    return particles.size() - 1;
  }
};

} // namespace dembreak::test

template <> struct dembreak::particle_store_traits<dembreak::test::vector_store> {
  using store = dembreak::test::vector_store;
  using id_type = std::size_t;
  static double diameter(const store& s, id_type i) { return s.particles[i].diameter; }
  static double mass(const store& s, id_type i) { return s.particles[i].mass; }
  static Eigen::Vector3d position(const store& s, id_type i) { return s.particles[i].position; }
  static Eigen::Vector3d velocity(const store& s, id_type i) { return s.particles[i].velocity; }
  static Eigen::Vector3d angular_velocity(const store& s, id_type i) {
    return s.particles[i].angular_velocity;
  }
  static std::size_t material(const store& s, id_type i) { return s.particles[i].material; }
  static particle_state& state(store& s, id_type i) { return s.particles[i].state; }
  static void remove(store& s, id_type i) { s.particles[i].alive = false; }
  static id_type insert(store& s, const planned_fragment<id_type>& f) {
    dembreak::test::particle p{f.position, f.velocity, f.angular_velocity,
                               f.diameter, f.mass,     f.material,
                               f.state,    true,       f.parent};
    s.particles.push_back(p);
    return s.particles.size() - 1;
  }
};
