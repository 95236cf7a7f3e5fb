// Geometry of minidem: plane walls (fixed, or a piston with prescribed velocity), triangle-mesh
// walls (dembreak/host/mesh.hpp), either in a prescribed motion (dembreak/host/motion.hpp), and
// rigid spherical bodies (a steel ball impactor) that move under gravity and the particles'
// reaction. A body is seen by a particle as the other side of a contact (SPEC §13: a plane or a
// mesh has R, m → ∞), touching it at one point, whose velocity enters the contact law. A wall
// (plane or mesh) sums the loads of its contacts: force, torque about its motion's centre (the
// pivot, else the origin), the power it gives the particles and its work.
#pragma once

#include <dembreak/host/mesh.hpp>
#include <dembreak/host/motion.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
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

/// The loads of a wall's contacts at the last force evaluation, and its work so far.
struct wall_load {
  vec3 force = vec3::Zero();  // N, on the wall (−Σ of the forces on the particles)
  vec3 torque = vec3::Zero(); // N·m, on the wall about its motion's centre
  double power = 0.0;         // W, Σ F·v: the force on each particle · the wall's velocity there
  double work = 0.0;          // J, ∫ power dt (trapezoidal over the steps): done on the particles
};

/// A body: a plane, a triangle mesh or a sphere, with its elastic constants and contact constants.
struct body {
  enum class shape { plane, sphere, mesh };
  std::string name;
  shape kind = shape::plane;
  plane wall{}; // a plane: where it is now
  sphere_body ball{};
  elastic_constants elastic{2.1e11, 0.3}; // steel unless told otherwise
  double restitution = 0.5;
  double friction = 0.5;
  double travelled = 0.0;                  // m, a piston's distance so far
  vec3 moved_since_rebuild = vec3::Zero(); // m, for the neighbour list's skin test
  // A plane or a mesh in a prescribed motion (a plane with a velocity is a piston instead).
  std::shared_ptr<const dembreak::host::mesh_surface> surface; // a mesh, in its reference pose
  dembreak::host::motion motion{};
  dembreak::host::motion::pose pose{}; // now (velocities: over the step, at its middle)
  plane reference{};                   // a plane in a motion: where it is in its reference pose
  double reach = 0.0;  // m, how far the surface reaches from the motion's centre (a bound)
  double margin = 0.0; // m, how far beyond contact a mesh is searched (the neighbour skin)
  double swept_since_rebuild = 0.0; // m, bound on the surface's displacement since the rebuild
  wall_load load{};

  /// Puts a plane or a mesh where its motion has it at time t, with the velocities at t_v.
  void move_to(double t, double t_v) {
    pose = motion.at(t);
    const auto v = motion.at(t_v);
    pose.velocity = v.velocity, pose.spin = v.spin;
    if (kind == shape::plane && motion.moves()) {
      wall.point = pose.place(reference.point);
      wall.normal = pose.rotation * reference.normal;
    }
  }

  /// The velocity of the body's surface at a point x of it (a sphere does not rotate).
  [[nodiscard]] vec3 velocity_at(const vec3& x) const {
    if (kind == shape::sphere)
      return ball.velocity;
    return wall.velocity + pose.velocity_at(x);
  }

  /// Overlap with a sphere (centre x, radius r), the unit normal from the body to the sphere,
  /// the body's effective radius and mass (∞ for a plane or a mesh, SPEC §13) and the point of
  /// the body's surface the contact acts at. A mesh looks at the triangles `near` (those within
  /// reach at the last neighbour rebuild), else at all.
  struct touch {
    double overlap;
    vec3 normal;
    double radius;
    double mass;
    vec3 point;
  };
  [[nodiscard]] touch
  contact_with(const vec3& x, double r,
               const std::optional<std::span<const std::uint32_t>>& near = std::nullopt) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (kind == shape::plane) {
      const double gap = (x - wall.point).dot(wall.normal);
      return {r - gap, wall.normal, inf, inf, x - gap * wall.normal};
    }
    if (kind == shape::mesh)
      return mesh_contact(x, r, near);
    const vec3 d = x - ball.centre;
    const double dist = d.norm();
    const vec3 n = dist > 0.0 ? vec3(d / dist) : vec3(0.0, 0.0, 1.0);
    return {r + ball.radius - dist, n, ball.radius, ball.fixed ? inf : ball.mass,
            ball.centre + ball.radius * n};
  }
  /// contact_with for a mesh, out of line: the force loop stays small for the other bodies.
  [[gnu::noinline]] touch
  mesh_contact(const vec3& x, double r,
               const std::optional<std::span<const std::uint32_t>>& near) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    const vec3 x0 = pose.reference(x);
    const double reach = std::max(r, 0.0) + margin;
    const auto s = near ? surface->closest(x0, reach, *near) : surface->closest(x0, reach);
    if (!s) // farther than the search: apart (the normal only names a direction)
      return {-margin, pose.rotation * surface->normal(0), inf, inf, x};
    return {r - s->distance, pose.rotation * s->normal, inf, inf, pose.place(s->point)};
  }
  /// Whether a sphere (centre x, radius r) is within `skin` of the body, for the neighbour list.
  [[nodiscard]] bool near(const vec3& x, double r, double skin) const {
    if (kind == shape::plane)
      return (x - wall.point).dot(wall.normal) < r + skin;
    if (kind == shape::mesh)
      return surface->closest(pose.reference(x), r + skin).has_value();
    return (x - ball.centre).norm() - ball.radius < r + skin;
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
