// Binomial sampling of fragment counts (SPEC §7): exact inversion, and one family's counts.
#pragma once

#include <boost/math/distributions/binomial.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "../random.hpp"
#include "classes.hpp"

namespace dembreak::families {

/// Draw from Binomial(n, p) by inversion: the smallest k with F(k) ≥ u (exact, not approximate).
/// Sequential search with the pmf recurrence for n ≤ 1000 (where (1 − p)^n cannot underflow,
/// since p ≤ ½ here); Boost.Math's quantile (rounded up, i.e. the same definition) beyond.
[[nodiscard]] inline std::uint32_t binomial(std::uint32_t n, double p, double u) {
  if (n > 1000) {
    using policy = boost::math::policies::policy<
        boost::math::policies::promote_double<false>,
        boost::math::policies::discrete_quantile<boost::math::policies::integer_round_up>>;
    return static_cast<std::uint32_t>(
        boost::math::quantile(boost::math::binomial_distribution<double, policy>(n, p), u));
  }
  const double odds = p / (1.0 - p);
  double pmf = std::pow(1.0 - p, n);
  double cdf = pmf;
  std::uint32_t k = 0;
  while (cdf < u && k < n) {
    pmf *= odds * double(n - k) / double(k + 1);
    cdf += pmf;
    ++k;
  }
  return k;
}

namespace detail {
/// The binomial counts of one family (SPEC §7): c_i ~ Binomial(N_i, μ_i/N_i), N_i = max(10,
/// ⌈2μ_i⌉).
struct family_sampler {
  std::vector<std::uint32_t> trials;
  std::vector<double> probability;
  std::vector<double> mass; // D_i³
  std::vector<double> mu;   // μ_i
  double theory = 0.0;      // Σ w_i: theoretical relative mass of one family

  explicit family_sampler(const classes& c) {
    for (std::size_t i = 0; i < c.size.size(); ++i) {
      mu.push_back(c.mean_count(i));
      trials.push_back(
          std::max<std::uint32_t>(10, static_cast<std::uint32_t>(std::ceil(2.0 * mu.back()))));
      probability.push_back(mu.back() / trials.back());
      mass.push_back(c.size[i] * c.size[i] * c.size[i]);
      theory += c.retained[i];
    }
  }

  /// Draws one family into `out` (n counts) and adds its relative mass Σ c_i D_i³ to `m`.
  void draw(std::uint32_t* out, random::stream& rng, double& m) const {
    for (std::size_t i = 0; i < trials.size(); ++i) {
      out[i] = binomial(trials[i], probability[i], rng.uniform());
      m += out[i] * mass[i];
    }
  }
};
} // namespace detail

} // namespace dembreak::families
