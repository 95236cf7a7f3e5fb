// Prescribed rigid motions of a host's surfaces (planes, triangle meshes): fixed, translation with
// a velocity (optionally stopping after a travel), rotation at a constant angular velocity about
// an axis through a point, and a periodic swing about a pivot axis (a jaw crusher's moving
// plate). The motion is given in closed form of time, not integrated: a surface given in its
// reference position x₀ is at X(t) = c + R(t)(x₀ − c) + d(t), and its velocity at a point X is
// v(t) + ω(t) × (X − c), which enters the contact law as the body's velocity (SPEC §13).
//   translation: R = I, d = v·min(t, travel/|v|), velocity v until the travel is done, then 0;
//   rotation:    θ(t) = Ω t,                   ω = Ω a;
//   swing:       θ(t) = A sin(2π f t + φ),      ω = 2π f A cos(2π f t + φ) a;
// with R(t) the rotation by θ(t) about the unit axis a through c (right-handed). A swing's
// reference position is θ = 0, so at t = 0 the surface is already turned by A sin φ.
#pragma once

#include <dembreak/errors.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace dembreak::host {

/// A rigid surface's prescribed motion (see the top of this header).
struct motion {
  using vec3 = Eigen::Vector3d;
  enum class kind { fixed, translation, rotation, swing };

  kind type = kind::fixed;
  vec3 velocity = vec3::Zero();                            // m/s, translation
  double travel = std::numeric_limits<double>::infinity(); // m, translation: stops after it
  vec3 pivot = vec3::Zero();                               // m, c: a point of the axis
  vec3 axis{0.0, 0.0, 1.0};                                // -, a (unit)
  double angular_velocity = 0.0;                           // rad/s, Ω of a rotation
  double amplitude = 0.0;                                  // rad, A of a swing
  double frequency = 0.0;                                  // Hz, f of a swing
  double phase = 0.0;                                      // rad, φ of a swing

  /// Where the surface is at a time: X = centre + rotation (x₀ − centre) + translation, the
  /// angle θ turned about the axis, and the velocity field v + ω × (X − centre).
  struct pose {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    vec3 translation = vec3::Zero(); // m
    vec3 centre = vec3::Zero();      // m, c (the origin for a translation)
    double angle = 0.0;              // rad, θ
    vec3 velocity = vec3::Zero();    // m/s, v
    vec3 spin = vec3::Zero();        // rad/s, ω

    [[nodiscard]] vec3 place(const vec3& x0) const {
      return centre + rotation * (x0 - centre) + translation;
    }
    /// The reference position of a point X of the moved surface.
    [[nodiscard]] vec3 reference(const vec3& x) const {
      return centre + rotation.transpose() * (x - centre - translation);
    }
    /// The velocity of the surface's point at X (m/s).
    [[nodiscard]] vec3 velocity_at(const vec3& x) const {
      return velocity + spin.cross(x - centre);
    }
  };

  [[nodiscard]] bool moves() const noexcept { return type != kind::fixed; }
  [[nodiscard]] bool turns() const noexcept {
    return type == kind::rotation || type == kind::swing;
  }

  /// The pose at time t (s).
  [[nodiscard]] pose at(double t) const {
    pose p;
    switch (type) {
    case kind::fixed:
      break;
    case kind::translation: {
      const double speed = velocity.norm();
      const double stop = speed > 0.0 ? travel / speed : 0.0; // s
      p.translation = velocity * std::min(t, stop);
      if (t < stop)
        p.velocity = velocity;
      break;
    }
    case kind::rotation:
    case kind::swing: {
      const double w = 2.0 * std::numbers::pi * frequency;
      double rate = angular_velocity; // rad/s
      if (type == kind::rotation) {
        p.angle = angular_velocity * t;
      } else {
        p.angle = amplitude * std::sin(w * t + phase);
        rate = w * amplitude * std::cos(w * t + phase);
      }
      p.centre = pivot;
      p.rotation = Eigen::AngleAxisd(p.angle, axis).toRotationMatrix();
      p.spin = rate * axis;
      break;
    }
    }
    return p;
  }

  /// Checks the parameters of the motion's kind (unit axis made here); `name` prefixes the
  /// parameters in the message (e.g. "walls[2].motion").
  void validate(const std::string& name) {
    const auto finite = [&](const vec3& v, const char* key) {
      if (!v.allFinite())
        throw invalid_parameter(name + "." + key + " must be finite");
    };
    finite(velocity, "velocity");
    finite(pivot, "pivot");
    finite(axis, "axis");
    require(travel > 0.0, name + ".travel", travel, "> 0 (m)");
    if (turns()) {
      require(axis.norm() > 0.0, name + ".axis |a|", axis.norm(), "> 0 (a direction)");
      axis.normalize();
    }
    if (type == kind::rotation)
      require(std::isfinite(angular_velocity), name + ".angular_velocity", angular_velocity,
              "finite (rad/s)");
    if (type == kind::swing) {
      require(amplitude > 0.0 && amplitude < std::numbers::pi, name + ".amplitude", amplitude,
              "in (0, π) (rad)");
      require(frequency > 0.0 && std::isfinite(frequency), name + ".frequency", frequency,
              "> 0 and finite (Hz)");
      require(std::isfinite(phase), name + ".phase", phase, "finite (rad)");
    }
  }
};

} // namespace dembreak::host
