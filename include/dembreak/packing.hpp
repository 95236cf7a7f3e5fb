// Placement of fragments inside their parent (SPEC §9; das Chagas 2019, III.2.4).
//
// Centres lie inside the parent: |c_j − c_p| ≤ R_p − r_j (the centre itself when r_j ≥ R_p).
// The two or three largest fragments lie in the plane through c_p orthogonal to the breaking
// contact's normal, spread evenly on a circle; each further fragment takes the best of a few
// uniform candidates in its allowed ball, the one with least overlap with those already placed
// (the first without overlap wins). Finally the mass centre is moved onto c_p by shifting the
// further fragments (all of them when there are none, which keeps the plane), then the offsets
// shrink about c_p if that pushed a centre past its bound, which keeps the mass centre there.
#pragma once

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>

#include "errors.hpp"
#include "material.hpp"
#include "random.hpp"

namespace dembreak::packing {

struct params {
  int candidates = 4; // uniform candidates tried per further fragment
  int in_plane = 3;   // largest fragments placed in the plane ⟂ the normal (2 or 3)

  void validate() const {
    require(candidates >= 1, "packing.candidates", candidates, ">= 1");
    require(in_plane == 2 || in_plane == 3, "packing.in_plane", in_plane, "2 or 3");
  }
};

/// Σ_k max(0, r + r_k − |c − c_k|) over the fragments placed so far; the sum stops growing
/// once it reaches `bound` (a candidate already worse than the best need not be summed).
[[nodiscard]] inline double overlap_with(const Eigen::Vector3d& c, double r,
                                         std::span<const Eigen::Vector3d> centres,
                                         std::span<const double> radii,
                                         double bound = std::numeric_limits<double>::infinity()) {
  double sum = 0.0;
  for (std::size_t k = 0; k < centres.size() && sum < bound; ++k) {
    const double contact = r + radii[k];
    const double d2 = (c - centres[k]).squaredNorm();
    if (d2 < contact * contact)
      sum += contact - std::sqrt(d2);
  }
  return sum;
}

class overlap {
public:
  overlap() : overlap(params{}) {}
  explicit overlap(const params& p) : p_(p) { p_.validate(); }
  [[nodiscard]] const params& parameters() const noexcept { return p_; }

  /// Centres (written to `centres`, same order as `radii`, radii descending) for fragments of a
  /// parent of centre `c_p` and radius `r_p`; `normal` is a unit vector; masses are ∝ r³.
  void place(const Eigen::Vector3d& c_p, double r_p, const Eigen::Vector3d& normal,
             std::span<const double> radii, random::stream& rng,
             std::span<Eigen::Vector3d> centres) const {
    const std::size_t n = radii.size();
    if (n == 0)
      return;
    // An orthonormal pair (u, w) spanning the plane ⟂ normal.
    const Eigen::Vector3d u = normal.unitOrthogonal();
    const Eigen::Vector3d w = normal.cross(u);
    const std::size_t k_plane = std::min<std::size_t>(n, std::size_t(p_.in_plane));
    const double phase = 2.0 * std::numbers::pi * rng.uniform();
    for (std::size_t j = 0; j < k_plane; ++j) {
      const double angle = phase + 2.0 * std::numbers::pi * double(j) / double(k_plane);
      const double rho = k_plane == 1 ? 0.0 : reach(r_p, radii[j]);
      centres[j] = c_p + rho * (std::cos(angle) * u + std::sin(angle) * w);
    }
    for (std::size_t j = k_plane; j < n; ++j) {
      double best = std::numeric_limits<double>::infinity();
      for (int t = 0; t < p_.candidates && best > 0.0; ++t) {
        const Eigen::Vector3d c = c_p + uniform_in_ball(reach(r_p, radii[j]), rng);
        const double o = overlap_with(c, radii[j], centres.first(j), radii.first(j), best);
        if (o < best) {
          best = o;
          centres[j] = c;
        }
      }
    }
    centre_mass(c_p, r_p, radii, centres, k_plane < n ? k_plane : 0);
  }

private:
  /// Largest allowed distance of a fragment centre from the parent's.
  static double reach(double r_p, double r) { return std::max(0.0, r_p - r); }

  /// A uniform point in the ball of radius `rho` about the origin, by rejection from the cube
  /// (6/π ≈ 1.9 tries on average). A candidate position needs no 53-bit coordinates: each try
  /// takes its three from one 64-bit draw, 21 bits each (2^−20 of the parent radius).
  static Eigen::Vector3d uniform_in_ball(double rho, random::stream& rng) {
    constexpr std::uint64_t mask = (std::uint64_t{1} << 21) - 1;
    constexpr double scale = 1.0 / double(std::uint64_t{1} << 20);
    auto coordinate = [&](std::uint64_t bits, int k) {
      return (double((bits >> (21 * k)) & mask) + 0.5) * scale - 1.0; // in (−1, 1)
    };
    Eigen::Vector3d p;
    do {
      const std::uint64_t bits = rng.bits();
      p = {coordinate(bits, 0), coordinate(bits, 1), coordinate(bits, 2)};
    } while (p.squaredNorm() > 1.0);
    return rho * p;
  }

  /// Moves the mass centre onto c_p by shifting fragments `first`.. (mass ∝ r³), then shrinks
  /// the offsets about c_p until every centre is within its bound (this keeps the mass centre).
  static void centre_mass(const Eigen::Vector3d& c_p, double r_p, std::span<const double> radii,
                          std::span<Eigen::Vector3d> centres, std::size_t first) {
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    double shifted = 0.0;
    for (std::size_t j = 0; j < radii.size(); ++j) {
      const double m = radii[j] * radii[j] * radii[j];
      moment += m * (centres[j] - c_p);
      if (j >= first)
        shifted += m;
    }
    const Eigen::Vector3d shift = moment / shifted;
    double scale = 1.0;
    for (std::size_t j = 0; j < radii.size(); ++j) {
      if (j >= first)
        centres[j] -= shift;
      const double d = (centres[j] - c_p).norm();
      if (d > reach(r_p, radii[j]))
        scale = std::min(scale, reach(r_p, radii[j]) / d);
    }
    if (scale < 1.0)
      for (auto& c : centres)
        c = c_p + scale * (c - c_p);
  }

  params p_;
};

} // namespace dembreak::packing
