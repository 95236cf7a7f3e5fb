// Tests of fracture_energy.hpp against SPEC §2 (values from tests/reference/core_reference.py).
#include <dembreak/fracture_energy.hpp>
#include <dembreak/random.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "reference/core_values.hpp"
#include "reference_materials.hpp"

using namespace dembreak;

TEST_CASE("E50, σ, e_max, cdf and quantile match the reference") {
  for (const auto& r : reference::fracture_energy) {
    CAPTURE(r.material);
    CAPTURE(r.d);
    const auto model = test::lognormal_of(reference::materials[r.material]);
    const auto at = model.at(r.d);
    CHECK(model.e50(r.d) == doctest::Approx(r.e50).epsilon(1e-14));
    CHECK(model.sigma(r.d) == doctest::Approx(r.sigma).epsilon(1e-14));
    CHECK(at.e_max == doctest::Approx(r.e_max).epsilon(1e-14));
    CHECK(at.f_max == doctest::Approx(r.f_trunc).epsilon(1e-13));
    CHECK(model.cdf(r.e_spec, r.d) == doctest::Approx(r.cdf).epsilon(1e-12));
    CHECK(model.quantile(r.p, r.d) == doctest::Approx(r.quantile).epsilon(1e-12));
  }
}

TEST_CASE("truncated samples are never above truncation·E50, even for u → 1") {
  const auto model = test::lognormal_of(reference::materials[1]);
  for (double d : {1e-4, 1e-3, 1e-2, 1e-1}) {
    const auto at = model.at(d);
    for (double u : {0.5, 0.999, 1.0 - 1e-12, std::nextafter(1.0, 0.0)})
      CHECK(at.sample(u) <= at.e_max);
  }
}

// One-sample Kolmogorov–Smirnov statistic of `x` against the CDF `cdf`.
template <class Cdf> double ks_statistic(std::vector<double> x, Cdf cdf) {
  std::sort(x.begin(), x.end());
  const double n = double(x.size());
  double d = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = cdf(x[i]);
    d = std::max({d, double(i + 1) / n - f, f - double(i) / n});
  }
  return d;
}

TEST_CASE("sampled Ef follows the truncated lognormal: KS at alpha = 0.01, 1e5 samples") {
  // SPEC §12 IV.1: Materials 1 and 2 of Table IV.1, three sizes each; one stream per particle
  // uid, as a simulation draws them.
  const auto& ks = reference::ks[0];
  REQUIRE(ks.n == 100000);
  std::uint64_t seed = 2019; // a different seed per set, so the six sets are independent
  for (int material : {0, 1}) {
    const auto model = test::lognormal_of(reference::materials[material]);
    for (double d : {1e-3, 5e-3, 20e-3}) {
      ++seed;
      CAPTURE(material);
      CAPTURE(d);
      const auto at = model.at(d);
      std::vector<double> samples(static_cast<std::size_t>(ks.n));
      for (std::size_t i = 0; i < samples.size(); ++i)
        samples[i] = at.sample(random::stream(seed, i, 0).uniform());
      const double statistic =
          ks_statistic(samples, [&](double e) { return at.cdf(e) / at.f_max; });
      CHECK(statistic < ks.critical);
    }
  }
}
