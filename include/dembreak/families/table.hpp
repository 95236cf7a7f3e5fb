// The family table (SPEC §7): a family_set per t10 grid value, built once per material, then
// only read; a breakage picks a set by the selection policy and a family of it.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "../appearance/concept.hpp"
#include "../errors.hpp"
#include "../random.hpp"
#include "params.hpp"
#include "rule.hpp"
#include "selection.hpp"
#include "set.hpp"

namespace dembreak::families {

struct table_params {
  double t10_step = 1.0;      // %, grid spacing: t10 = step, 2·step, ... ≤ t10_max
  double t10_max = 0.0;       // %, 0: ⌊A⌋ of the material
  std::size_t families = 100; // families per grid value
  selection select = selection::nearest;

  void validate() const {
    require(std::isfinite(t10_step) && t10_step > 0.0 && t10_step <= 100.0, "family_table.t10_step",
            t10_step, "in (0, 100] (%)");
    require(std::isfinite(t10_max) && t10_max >= 0.0 && t10_max <= 100.0, "family_table.t10_max",
            t10_max, "in [0, 100] (%)");
    require(families >= 1, "family_table.families", double(families), ">= 1");
  }
};

/// A family_set per t10 grid value, built once per material (and min size), then only read.
class family_table {
public:
  /// Builds the grid t10 = step, 2·step, ..., t10_max (⌊A⌋ when t10_max = 0) from a seed.
  /// The sets are drawn by `rule` (params::rule is set to rule.id()).
  template <appearance::AppearanceModel Appearance, FamilyRule Rule = selectable_rule>
  family_table(const Appearance& appearance, double A, const params& p, const table_params& tp,
               std::uint64_t seed, const Rule& rule)
      : params_(p), table_params_(tp) {
    params_.rule = rule.id();
    p.validate();
    tp.validate();
    const double top = tp.t10_max > 0.0 ? tp.t10_max : std::floor(A);
    const auto points = static_cast<std::size_t>(std::floor(top / tp.t10_step + 1e-9));
    require(points >= 1, "family_table.t10_max", top, ">= t10_step");
    for (std::size_t k = 1; k <= points; ++k) {
      const double t10 = double(k) * tp.t10_step;
      random::stream rng(seed, k, 0); // one stream per grid value: sets do not depend on others
      sets_.push_back(rule.generate(t10, appearance.passing(t10), p, tp.families, rng));
    }
  }

  /// As above, by the rule p.rule (selectable_rule).
  template <appearance::AppearanceModel Appearance>
  family_table(const Appearance& appearance, double A, const params& p, const table_params& tp,
               std::uint64_t seed)
      : family_table(appearance, A, p, tp, seed, selectable_rule{p.rule}) {}

  /// A table from family sets read back (io/families_json.hpp); sets in ascending t10 on the grid.
  family_table(const params& p, const table_params& tp, std::vector<family_set> sets)
      : params_(p), table_params_(tp), sets_(std::move(sets)) {
    p.validate();
    tp.validate();
    require(!sets_.empty(), "family_table sets", 0.0, "at least one family set");
  }

  [[nodiscard]] const params& parameters() const noexcept { return params_; }
  [[nodiscard]] const table_params& grid() const noexcept { return table_params_; }
  [[nodiscard]] const std::vector<family_set>& sets() const noexcept { return sets_; }

  /// One family for a breakage of intensity t10 (%), by the table's selection rule, from `rng`.
  struct choice {
    const family_set* set;
    std::size_t family;
  };
  [[nodiscard]] choice select(double t10, random::stream& rng) const noexcept {
    return select(t10, rng, selectable_selection{table_params_.select});
  }
  /// As above, by the selection policy `s` instead of table_params::select.
  template <SelectionPolicy Selection>
  [[nodiscard]] choice select(double t10, random::stream& rng, const Selection& s) const noexcept {
    // Fractional grid index; a non-finite t10 (never from the model) takes the first set.
    const double position = std::isfinite(t10) ? t10 / table_params_.t10_step - 1.0 : 0.0;
    const double index = s.index(position, double(sets_.size() - 1), rng);
    const auto& set = sets_[static_cast<std::size_t>(index)];
    return {&set, set.draw(rng.uniform())};
  }

private:
  params params_;
  table_params table_params_;
  std::vector<family_set> sets_;
};

} // namespace dembreak::families
