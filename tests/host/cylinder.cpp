// host/cylinder.hpp: a sphere's contact with a cylinder against the analytic geometry (the centre's
// distance ρ from the axis: overlap r − (R − ρ) inside, r − (ρ − R) outside; the normal along the
// radial direction; the contact point at radius R), and its parameter checks.
#include <dembreak/host/cylinder.hpp>

#include <doctest/doctest.h>

#include <cmath>

using dembreak::host::cylinder;
using vec3 = Eigen::Vector3d;

namespace {
// A drum of radius 0.5 about the axis through (1, 2, 3) along (1, 1, 0)/√2.
cylinder drum(bool inside) {
  cylinder c{.point = {1.0, 2.0, 3.0}, .axis = {2.0, 2.0, 0.0}, .radius = 0.5, .inside = inside};
  c.validate("drum");
  return c;
}
// The point at distance ρ from the axis, a along it, in the direction e ⊥ axis.
vec3 at(double a, double rho, const vec3& e) {
  return vec3(1.0, 2.0, 3.0) + a * vec3(1.0, 1.0, 0.0) / std::sqrt(2.0) + rho * e;
}
const vec3 e_perp =
    vec3(1.0, -1.0, 1.0).normalized().cross(vec3(1.0, 1.0, 0.0).normalized()).normalized();
} // namespace

TEST_CASE("a sphere inside a drum: overlap r − (R − ρ), normal towards the axis") {
  const auto c = drum(true);
  CHECK(c.axis.norm() == doctest::Approx(1.0));
  const vec3 x = at(0.7, 0.48, e_perp);
  const auto t = c.contact_with(x, 0.03);
  CHECK(t.overlap == doctest::Approx(0.03 - (0.5 - 0.48)).epsilon(1e-12));
  CHECK((t.normal + e_perp).norm() < 1e-12);
  CHECK((t.point - at(0.7, 0.5, e_perp)).norm() < 1e-12);
  // Far from the wall: apart.
  CHECK(c.contact_with(at(-2.0, 0.1, e_perp), 0.03).overlap == doctest::Approx(0.03 - 0.4));
}

TEST_CASE("a sphere outside a roller: overlap r − (ρ − R), normal away from the axis") {
  const auto c = drum(false);
  const vec3 x = at(-1.3, 0.51, e_perp);
  const auto t = c.contact_with(x, 0.02);
  CHECK(t.overlap == doctest::Approx(0.02 - 0.01).epsilon(1e-12));
  CHECK((t.normal - e_perp).norm() < 1e-12);
  CHECK((t.point - at(-1.3, 0.5, e_perp)).norm() < 1e-12);
}

TEST_CASE("a centre on the axis takes a normal perpendicular to it") {
  const auto c = drum(true);
  const auto t = c.contact_with(at(0.2, 0.0, e_perp), 0.01);
  CHECK(t.overlap == doctest::Approx(0.01 - 0.5));
  CHECK(std::abs(t.normal.dot(c.axis)) < 1e-12);
  CHECK(t.normal.norm() == doctest::Approx(1.0));
}

TEST_CASE("bad parameters name the parameter") {
  cylinder flat{.axis = vec3::Zero()};
  CHECK_THROWS_WITH_AS(flat.validate("w"), doctest::Contains("w.axis |a| = 0"),
                       dembreak::invalid_parameter);
  cylinder negative{.radius = -1.0};
  CHECK_THROWS_WITH_AS(negative.validate("w"), doctest::Contains("w.radius = -1"),
                       dembreak::invalid_parameter);
  cylinder nan_point{.point = vec3(NAN, 0.0, 0.0)};
  CHECK_THROWS_WITH_AS(nan_point.validate("w"), doctest::Contains("w.point must be finite"),
                       dembreak::invalid_parameter);
}
