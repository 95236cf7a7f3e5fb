// An infinite circular cylinder as a host's wall (a mill's drum, a pipe): the axis through a
// point along a unit direction, a radius, and the side the particles are on (inside: a drum;
// outside: a roller). A sphere touches it at the surface point nearest its centre; as for a plane
// the wall has R, m → ∞ in the contact law (SPEC §13), so a drum of radius ≫ the particles'
// enters the law as a plane tangent at the contact point. Its motion (a drum turning about its
// axis) is a host::motion; the geometry here is the cylinder in its current pose.
#pragma once

#include <dembreak/errors.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <string>

namespace dembreak::host {

/// A cylinder's contact with a sphere: overlap (m, > 0 in contact), the unit normal from the
/// wall to the sphere's centre and the surface point the contact acts at.
struct cylinder_touch {
  double overlap = 0.0;
  Eigen::Vector3d normal{0.0, 0.0, 1.0};
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

/// An infinite circular cylinder (see the top of this header).
struct cylinder {
  using vec3 = Eigen::Vector3d;
  vec3 point = vec3::Zero(); // m, a point of the axis
  vec3 axis{0.0, 0.0, 1.0};  // -, unit direction of the axis
  double radius = 1.0;       // m
  bool inside = true;        // true: the particles are inside (a drum)

  /// The contact with a sphere of centre x and radius r. A centre on the axis (within 1e-12 R:
  /// the normal is undefined) takes a direction perpendicular to the axis.
  [[nodiscard]] cylinder_touch contact_with(const vec3& x, double r) const {
    const vec3 d = x - point;
    vec3 radial = d - d.dot(axis) * axis; // from the axis to the centre
    radial -= radial.dot(axis) * axis;    // again: a d nearly along the axis leaves rounding
    double rho = radial.norm();           // m, the centre's distance from the axis
    if (rho > 1e-12 * radius) {
      radial /= rho;
    } else { // on the axis, to rounding
      radial = axis.unitOrthogonal();
      rho = 0.0;
    }
    const double gap = inside ? radius - rho : rho - radius; // centre to surface, into the domain
    cylinder_touch t;
    t.overlap = r - gap;
    t.normal = inside ? vec3(-radial) : radial;
    t.point = point + d.dot(axis) * axis + radius * radial;
    return t;
  }

  /// Checks the parameters (unit axis made here); `name` prefixes them in the message.
  void validate(const std::string& name) {
    if (!point.allFinite())
      throw invalid_parameter(name + ".point must be finite");
    if (!axis.allFinite())
      throw invalid_parameter(name + ".axis must be finite");
    require(axis.norm() > 0.0, name + ".axis |a|", axis.norm(), "> 0 (a direction)");
    axis.normalize();
    require(radius > 0.0 && std::isfinite(radius), name + ".radius", radius, "> 0 and finite (m)");
  }
};

} // namespace dembreak::host
