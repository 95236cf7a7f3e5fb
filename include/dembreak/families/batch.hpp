// The batch rule of SPEC §7 (das Chagas 2019, III.2.3): families drawn in batches of
// params::batch_size with binomial counts, a batch kept only if its mass is within
// ±params::batch_tolerance of batch_size·Σw_i; a family is then drawn uniformly.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "../errors.hpp"
#include "../random.hpp"
#include "binomial.hpp"
#include "classes.hpp"
#include "params.hpp"
#include "set.hpp"

namespace dembreak::families {

/// rule::batch for one t10: `count` families from accepted batches; throws convergence_error
/// after params::max_batches rejected batches.
[[nodiscard]] inline family_set batch_families(double t10, classes c, const params& p,
                                               std::size_t count, random::stream& rng) {
  const std::size_t n = c.size.size();
  const detail::family_sampler sampler(c);
  std::vector<std::uint32_t> counts;
  const auto batch = static_cast<std::size_t>(p.batch_size);
  counts.reserve((count + batch) * n);
  std::vector<std::uint32_t> drawn(batch * n);
  for (int rejected = 0; counts.size() < count * n;) {
    if (rejected == p.max_batches)
      throw convergence_error("families::generate: " + std::to_string(p.max_batches) +
                              " batches rejected (outside ±" + std::to_string(p.batch_tolerance) +
                              " of the theoretical mass) at t10 = " + std::to_string(t10) + " %");
    double mass = 0.0;
    for (std::size_t f = 0; f < batch; ++f)
      sampler.draw(drawn.data() + f * n, rng, mass);
    const double target = double(batch) * sampler.theory;
    if (std::abs(mass - target) <= p.batch_tolerance * target)
      counts.insert(counts.end(), drawn.begin(), drawn.end());
    else
      ++rejected;
  }
  counts.resize(count * n);
  return family_set(t10, std::move(c), std::move(counts));
}

} // namespace dembreak::families
