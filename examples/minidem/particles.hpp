// Particle storage of minidem: a structure of arrays indexed by a stable id (DESIGN "The reference
// mini-DEM"). Removing a particle frees its slot (alive = 0) and never moves another particle;
// inserting reuses the lowest free slot if there is one. Insertion and deletion happen between
// steps only (the engine's rule, and the adapter's, SPEC §11).
#pragma once

#include <dembreak/concepts.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "law.hpp"

namespace minidem {

struct checkpoint_access;

/// Positions beyond ±coordinate_limit (m) are refused, in scenarios and in a run (a particle
/// that far has blown up); lengths, speeds and accelerations of a scenario have the same bound.
inline constexpr double coordinate_limit = 1e6;

/// What a new particle needs.
struct particle_init {
  vec3 position = vec3::Zero();         // m
  vec3 velocity = vec3::Zero();         // m/s
  vec3 angular_velocity = vec3::Zero(); // rad/s
  double radius = 0.0;                  // m
  double density = 0.0;                 // kg/m³ (mass = density · 4/3 π r³ unless mass > 0)
  double mass = 0.0;                    // kg
  std::uint32_t material = 0;
};

class particles {
public:
  std::vector<vec3> position;          // m
  std::vector<vec3> velocity;          // m/s
  std::vector<vec3> angular_velocity;  // rad/s
  std::vector<vec3> force;             // N, of the last force evaluation
  std::vector<vec3> torque;            // N·m
  std::vector<double> radius;          // m
  std::vector<double> mass;            // kg
  std::vector<double> inverse_mass;    // 1/kg (0 for a free slot)
  std::vector<double> inverse_inertia; // 1/(kg·m²), solid sphere: 5/(2 m r²)
  std::vector<std::uint32_t> material;
  std::vector<std::uint8_t> alive;
  std::vector<dembreak::particle_state> state; // the breakage model's per-particle state
  std::vector<std::uint64_t> origin;           // uid of the particle it was broken from at first
  // m/s²; an inserted particle's force is its weight until the next force evaluation (the first
  // kick of velocity Verlet uses it; with the engine's overlap baseline, contacts that begin
  // overlapped start with no force).
  vec3 gravity = vec3::Zero();

  /// Mass and momentum that entered and left through insert and remove (bookkeeping).
  struct flow {
    double mass = 0.0;            // kg
    vec3 momentum = vec3::Zero(); // kg·m/s
  };
  flow inserted, removed;

  /// Number of slots (alive or free); ids are in [0, slots()).
  [[nodiscard]] std::size_t slots() const noexcept { return position.size(); }
  [[nodiscard]] std::size_t count() const noexcept { return position.size() - free_.size(); }

  /// Adds a particle and returns its id.
  std::size_t insert(const particle_init& p) {
    if (!(p.radius > 0.0))
      throw std::invalid_argument("particle radius must be > 0 (m)");
    const double m =
        p.mass > 0.0 ? p.mass
                     : p.density * 4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius;
    if (!(m > 0.0))
      throw std::invalid_argument("particle mass must be > 0 (give density or mass)");
    std::size_t id;
    if (free_.empty()) {
      id = slots();
      resize(id + 1);
    } else {
      std::pop_heap(free_.begin(), free_.end(), std::greater<>{});
      id = free_.back();
      free_.pop_back();
    }
    position[id] = p.position;
    velocity[id] = p.velocity;
    angular_velocity[id] = p.angular_velocity;
    radius[id] = p.radius;
    mass[id] = m;
    start_force(id);
    inverse_mass[id] = 1.0 / m;
    inverse_inertia[id] = 2.5 / (m * p.radius * p.radius);
    material[id] = p.material;
    alive[id] = 1;
    state[id] = {};
    origin[id] = 0;
    inserted.mass += m;
    inserted.momentum += m * p.velocity;
    return id;
  }

  /// The force of a particle just inserted or moved: its weight, no torque (see gravity).
  void start_force(std::size_t id) {
    force[id] = mass[id] * gravity;
    torque[id].setZero();
  }

  /// Frees the slot of particle `id`.
  void remove(std::size_t id) {
    if (id >= slots() || !alive[id])
      throw std::out_of_range("minidem: removing a particle that does not exist");
    removed.mass += mass[id];
    removed.momentum += mass[id] * velocity[id];
    alive[id] = 0;
    inverse_mass[id] = 0.0;
    inverse_inertia[id] = 0.0;
    velocity[id].setZero();
    angular_velocity[id].setZero();
    force[id].setZero();
    torque[id].setZero();
    free_.push_back(id);
    std::push_heap(free_.begin(), free_.end(), std::greater<>{});
  }

private:
  friend struct checkpoint_access; // checkpoint.hpp: saves and restores every member
  void resize(std::size_t n) {
    position.resize(n);
    velocity.resize(n);
    angular_velocity.resize(n);
    force.resize(n);
    torque.resize(n);
    radius.resize(n);
    mass.resize(n);
    inverse_mass.resize(n);
    inverse_inertia.resize(n);
    material.resize(n);
    alive.resize(n);
    state.resize(n);
    origin.resize(n);
  }

  std::vector<std::size_t> free_; // min-heap of free slots
};

} // namespace minidem
