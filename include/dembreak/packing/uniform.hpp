// An alternative packer (SPEC §9): fragments placed at random inside their parent, the spawning
// used by several DEM breakage codes that replace a parent by its fragments at independent random
// positions within its volume (e.g. Brosh, Kalman & Levy 2011, "Fragments spawning and
// interaction models for DEM breakage simulation", Granular Matter 13, 765–776).
//
// Each centre is drawn independently and uniformly in its allowed ball |c_j − c_p| ≤ R_p − r_j
// (the centre itself when r_j ≥ R_p): no plane, no overlap minimisation. Then the mass centre is
// moved onto c_p by shifting all fragments, and the offsets shrink about c_p if that pushed a
// centre past its bound (packing::centre_mass, as for packing::overlap).
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <span>

#include "../packing.hpp"
#include "../random.hpp"

namespace dembreak::packing {

class uniform {
public:
  uniform() : uniform(params{}) {}
  /// `p` is validated; its candidates and in_plane do not apply to this packer.
  explicit uniform(const params& p) : p_(p) { p_.validate(); }
  [[nodiscard]] const params& parameters() const noexcept { return p_; }

  /// Centres (written to `centres`, same order as `radii`) for fragments of a parent of centre
  /// `c_p` and radius `r_p`; `normal` is not used; masses are ∝ r³.
  void place(const Eigen::Vector3d& c_p, double r_p, const Eigen::Vector3d& /*normal*/,
             std::span<const double> radii, random::stream& rng,
             std::span<Eigen::Vector3d> centres) const {
    if (radii.empty())
      return;
    for (std::size_t j = 0; j < radii.size(); ++j)
      centres[j] = reach(r_p, radii[j]) * in_unit_ball(rng);
    centre_mass(r_p, radii, centres, 0);
    for (auto& c : centres)
      c += c_p;
  }

  /// A uniform point of the unit ball, by rejection from the cube [−1, 1]³ (6/π ≈ 1.9 tries).
  [[nodiscard]] static Eigen::Vector3d in_unit_ball(random::stream& rng) {
    for (;;) {
      const Eigen::Vector3d x(2.0 * rng.uniform() - 1.0, 2.0 * rng.uniform() - 1.0,
                              2.0 * rng.uniform() - 1.0);
      if (x.squaredNorm() <= 1.0)
        return x;
    }
  }

private:
  params p_;
};

static_assert(Packer<uniform>);

} // namespace dembreak::packing
