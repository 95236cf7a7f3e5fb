// Geometry of minidem: plane walls (fixed, or a piston with prescribed velocity) and rigid
// spherical bodies (a steel ball impactor) that move under gravity and the particles' reaction.
// A body is seen by a particle as the other side of a contact (SPEC §13: a plane has R, m → ∞).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "law.hpp"

namespace minidem {

/// A plane through `point` with unit `normal` pointing into the domain. With a non-zero
/// `velocity` it is a piston: it moves by velocity·dt per step until it has travelled `travel`.
struct plane {
  vec3 point = vec3::Zero();                               // m
  vec3 normal{0.0, 0.0, 1.0};                              // -, unit, into the domain
  vec3 velocity = vec3::Zero();                            // m/s, prescribed
  double travel = std::numeric_limits<double>::infinity(); // m, distance after which it stops
};

/// A rigid sphere (no rotation): an impactor such as the drop-weight ball of SPEC §12.
struct sphere_body {
  vec3 centre = vec3::Zero();   // m
  vec3 velocity = vec3::Zero(); // m/s
  vec3 force = vec3::Zero();    // N, of the last force evaluation (without gravity)
  double radius = 0.0;          // m
  double mass = 0.0;            // kg
  bool fixed = false;           // true: does not move
};

/// A body: a plane or a sphere, with its elastic constants and contact constants.
struct body {
  enum class shape { plane, sphere };
  std::string name;
  shape kind = shape::plane;
  plane wall{};
  sphere_body ball{};
  elastic_constants elastic{2.1e11, 0.3}; // steel unless told otherwise
  double restitution = 0.5;
  double friction = 0.5;
  double travelled = 0.0;                  // m, a piston's distance so far
  vec3 moved_since_rebuild = vec3::Zero(); // m, for the neighbour list's skin test

  /// The velocity of the body's surface (a plane translates; a sphere does not rotate).
  [[nodiscard]] vec3 velocity() const {
    return kind == shape::plane ? wall.velocity : ball.velocity;
  }

  /// Overlap with a sphere (centre x, radius r), the unit normal from the body to the sphere and
  /// the body's effective radius and mass (∞ for a plane, SPEC §13).
  struct touch {
    double overlap;
    vec3 normal;
    double radius;
    double mass;
  };
  [[nodiscard]] touch contact_with(const vec3& x, double r) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (kind == shape::plane) {
      const double gap = (x - wall.point).dot(wall.normal);
      return {r - gap, wall.normal, inf, inf};
    }
    const vec3 d = x - ball.centre;
    const double dist = d.norm();
    return {r + ball.radius - dist, dist > 0.0 ? vec3(d / dist) : vec3(0.0, 0.0, 1.0), ball.radius,
            ball.fixed ? inf : ball.mass};
  }
  /// Distance from the body's surface to a point (negative inside), for the neighbour list.
  [[nodiscard]] double distance(const vec3& x) const {
    if (kind == shape::plane)
      return (x - wall.point).dot(wall.normal);
    return (x - ball.centre).norm() - ball.radius;
  }
};

/// R* and m* of two bodies, with ∞ for a wall (SPEC §13).
[[nodiscard]] inline double harmonic(double a, double b) {
  if (std::isinf(a))
    return b;
  if (std::isinf(b))
    return a;
  return a * b / (a + b);
}

} // namespace minidem
