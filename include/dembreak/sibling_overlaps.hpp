// The overlaps between the fragments of one breakage (SPEC §9): which fragments start in their
// parent's sibling group, and, for the event log, the largest overlap and the elastic energy
// stored in all of them.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "elastic.hpp"

namespace dembreak {

/// Scratch and results of one breakage's sibling overlaps; reused, so that steady state
/// allocates nothing.
class sibling_overlaps {
public:
  /// The overlaps of fragments at `centres` with `radii` (m). `energy(r_i, r_j, overlap,
  /// elastic)` is the elastic energy of one overlap (J), summed only `with_energies` (for the
  /// log). Who touches whom is found from squared distances without branches, the overlaps of
  /// each row from the pairs that touch.
  template <class Energy>
  void find(std::span<const Eigen::Vector3d> centres, std::span<const double> radii,
            const Energy& energy, const elastic_params& elastic_of_material, bool with_energies) {
    const elastic_params elastic = elastic_of_material; // a local: stays in registers
    const std::size_t n = radii.size();
    in_group_.assign(n, 0);
    touching_.resize(n);
    max_overlap_ = stored_ = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d c = centres[i];
      const double r = radii[i];
      std::uint32_t touches = 0;
      std::size_t row = 0;
      for (std::size_t j = i + 1; j < n; ++j) {
        const double contact = r + radii[j];
        const std::uint32_t t = (c - centres[j]).squaredNorm() < contact * contact ? 1 : 0;
        touches |= t;
        in_group_[j] |= t;
        touching_[row] = j;
        row += t;
      }
      in_group_[i] |= touches;
      if (with_energies)
        for (const std::size_t j : std::span(touching_).first(row)) {
          const double overlap = r + radii[j] - (c - centres[j]).norm();
          max_overlap_ = std::max(max_overlap_, overlap);
          stored_ += energy(r, radii[j], overlap, elastic);
        }
    }
  }

  /// Whether fragment j overlaps a sibling (it starts in the parent's sibling group).
  [[nodiscard]] bool in_group(std::size_t j) const { return in_group_[j] != 0; }
  [[nodiscard]] double max_overlap() const noexcept { return max_overlap_; } // m
  [[nodiscard]] double stored_energy() const noexcept { return stored_; }    // J

private:
  std::vector<std::uint32_t> in_group_; // 1: overlaps a sibling
  std::vector<std::size_t> touching_;   // siblings overlapping the fragment of one row
  double max_overlap_ = 0.0, stored_ = 0.0;
};

} // namespace dembreak
