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
#include <concepts>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>

#include "errors.hpp"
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

/// Largest allowed distance of a fragment centre from the parent's.
[[nodiscard]] inline double reach(double r_p, double r) {
  return std::max(0.0, r_p - r);
}

/// Moves the mass centre of fragments at `offsets` from c_p onto c_p by shifting the offsets from
/// `first` on (mass ∝ r³), then shrinks all offsets until every centre is within its bound
/// (this keeps the mass centre). Shared by every packer.
inline void centre_mass(double r_p, std::span<const double> radii,
                        std::span<Eigen::Vector3d> offsets, std::size_t first) {
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  double shifted = 0.0;
  for (std::size_t j = 0; j < radii.size(); ++j) {
    const double m = radii[j] * radii[j] * radii[j];
    moment += m * offsets[j];
    if (j >= first)
      shifted += m;
  }
  const Eigen::Vector3d shift = moment / shifted;
  double scale = 1.0;
  for (std::size_t j = 0; j < radii.size(); ++j) {
    if (j >= first)
      offsets[j] -= shift;
    const double bound = reach(r_p, radii[j]);
    const double d2 = offsets[j].squaredNorm();
    if (d2 > bound * bound)
      scale = std::min(scale, bound / std::sqrt(d2));
  }
  if (scale < 1.0)
    for (auto& o : offsets)
      o *= scale;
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
    // `centres` holds offsets from c_p until the end. An orthonormal pair (u, w) spans the
    // plane ⟂ normal.
    const Eigen::Vector3d u = normal.unitOrthogonal();
    const Eigen::Vector3d w = normal.cross(u);
    const std::size_t k_plane = std::min<std::size_t>(n, std::size_t(p_.in_plane));
    const double phase = 2.0 * std::numbers::pi * rng.uniform();
    for (std::size_t j = 0; j < k_plane; ++j) {
      const double angle = phase + 2.0 * std::numbers::pi * double(j) / double(k_plane);
      const double rho = k_plane == 1 ? 0.0 : reach(r_p, radii[j]);
      centres[j] = rho * (std::cos(angle) * u + std::sin(angle) * w);
    }
    for (std::size_t j = k_plane; j < n; ++j)
      centres[j] = best_candidate(r_p, radii.first(j + 1), centres.first(j), rng);
    centre_mass(r_p, radii, centres, k_plane < n ? k_plane : 0);
    for (auto& c : centres)
      c += c_p;
  }

private:
  /// Four candidates on the 2^21 grid of the cube [−1, 1]³: odd integers s ∈ (−2^21, 2^21), the
  /// point being s·2^−21 times the radius of the ball.
  struct grid_points {
    Eigen::Array4i x = Eigen::Array4i::Zero(), y = Eigen::Array4i::Zero(),
                   z = Eigen::Array4i::Zero();
  };
  static constexpr std::int64_t side = std::int64_t{1} << 21;

  /// The offset for the last of `radii` given the `placed` offsets of the others: the candidate
  /// of least overlap sum with them, the earlier on a tie (so the first without overlap wins).
  /// Candidates are scored four at a time, without branches.
  Eigen::Vector3d best_candidate(double r_p, std::span<const double> radii,
                                 std::span<const Eigen::Vector3d> placed,
                                 random::stream& rng) const {
    using lanes = Eigen::Array4d;
    const double r = radii.back();
    const double unit = reach(r_p, r) / double(side); // m per grid step
    Eigen::Vector3d chosen = Eigen::Vector3d::Zero();
    double best = std::numeric_limits<double>::infinity();
    for (int first = 0; first < p_.candidates && best > 0.0; first += 4) {
      const int m = std::min(4, p_.candidates - first);
      const grid_points c = uniform_in_ball(m, rng);
      const lanes x = c.x.cast<double>() * unit;
      const lanes y = c.y.cast<double>() * unit;
      const lanes z = c.z.cast<double>() * unit;
      lanes sum = lanes::Zero();
      for (std::size_t k = 0; k < placed.size(); ++k) {
        const Eigen::Vector3d& q = placed[k];
        const lanes d2 = (x - q.x()).square() + (y - q.y()).square() + (z - q.z()).square();
        sum += ((r + radii[k]) - d2.sqrt()).max(0.0);
      }
      int pick = -1; // conditional moves rather than unpredictable branches
      for (int t = 0; t < m; ++t) {
        pick = sum[t] < best ? t : pick;
        best = std::min(sum[t], best);
      }
      if (pick >= 0)
        chosen = {x[pick], y[pick], z[pick]};
    }
    return chosen;
  }

  /// `m` ≤ 4 uniform points in the unit ball by rejection from the cube (6/π ≈ 1.9 tries each on
  /// average). A candidate position needs no 53-bit coordinates: each try takes its three from
  /// one 64-bit draw, 21 bits each; the test |s|² ≤ 2^42 is exact in integers.
  static grid_points uniform_in_ball(int m, random::stream& rng) {
    grid_points c;
    for (int t = 0; t < m;) { // a try is written to lane t and kept if inside the ball
      const std::uint64_t bits = rng.bits();
      auto coordinate = [&](int k) {
        return 2 * std::int64_t((bits >> (21 * k)) & std::uint64_t(side - 1)) + 1 - side;
      };
      const std::int64_t x = coordinate(0), y = coordinate(1), z = coordinate(2);
      c.x[t] = int(x);
      c.y[t] = int(y);
      c.z[t] = int(z);
      t += x * x + y * y + z * z <= side * side ? 1 : 0;
    }
    return c;
  }

  params p_;
};

/// The packer role (SPEC §9). Its parameters are model_options::packing. With k a const K&,
/// c_p, normal const Eigen::Vector3d& (normal a unit vector), r_p a double > 0 (m), radii a
/// std::span<const double> (descending), rng a random::stream& and centres a
/// std::span<Eigen::Vector3d> of radii.size():
// clang-format off
// | expression                                     | type | meaning                           |
// |------------------------------------------------|------|-----------------------------------|
// | K(p), p a packing::params                      | K    | validates p                       |
// | k.place(c_p, r_p, normal, radii, rng, centres) | void | fragment centres inside the       |
// |                                                |      | parent, mass centre at c_p        |
// clang-format on
template <class K>
concept Packer = std::copy_constructible<K> && std::constructible_from<K, const params&> &&
    requires(const K& k, const Eigen::Vector3d& c, double r, std::span<const double> radii,
             random::stream& rng, std::span<Eigen::Vector3d> centres) {
  { k.place(c, r, c, radii, rng, centres) } -> std::same_as<void>;
};

static_assert(Packer<overlap>);

} // namespace dembreak::packing
