// The Boost.Math policy every special-function call of dembreak uses.
#pragma once

#include <boost/math/distributions/normal.hpp>
#include <boost/math/policies/policy.hpp>

namespace dembreak::detail {

// Compute in double (no promotion to long double: faster, and the same on every platform);
// errors keep Boost's default of throwing, which validated inputs never trigger.
using math_policy = boost::math::policies::policy<boost::math::policies::promote_float<false>,
                                                  boost::math::policies::promote_double<false>>;

/// The standard normal distribution: Φ(z) = cdf(z), Φ⁻¹(p) = quantile(p), both erfc-based and
/// accurate in the tails (Boost computes Φ(z) as erfc(−z/√2)/2 and Φ⁻¹(p) as −√2·erfc⁻¹(2p)).
inline const boost::math::normal_distribution<double, math_policy> standard_normal{};

} // namespace dembreak::detail
