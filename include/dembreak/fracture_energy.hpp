// Fracture energy of a particle: eqs. II.1, II.2, II.4, III.1 (SPEC §2).
//
// Tavares & King (1998) lognormal distribution of specific fracture energy Ef (J/kg) with the
// size effect of Tavares (2007): E50(d) = E∞·[1 + (d0/d)^φ], σ(d) = σ∞·[1 + (d*/d)^θ], truncated
// above at truncation·E50 (das Chagas 2019, III.1). Sampling is truncated sampling, not clamping.
#pragma once

#include <algorithm>
#include <cmath>

#include "detail/math_policy.hpp"
#include "material.hpp"

namespace dembreak::fracture_energy {

/// The distribution of Ef for one particle size: everything that depends on d, computed once.
struct at_size {
  double e50;   // J/kg, median E50(d), eq. II.2
  double sigma; // -, σ(d), eq. II.4
  double e_max; // J/kg, truncation·E50(d), eq. III.1
  double f_max; // -, F(e_max): probability mass below the truncation

  /// Untruncated lognormal CDF F(E; d), eq. II.1.
  [[nodiscard]] double cdf(double e_spec) const {
    if (e_spec <= 0.0)
      return 0.0;
    return boost::math::cdf(detail::standard_normal, std::log(e_spec / e50) / sigma);
  }

  /// Untruncated quantile F⁻¹(p) = E50·exp(√2σ·erf⁻¹(2p − 1)), 0 < p < 1.
  [[nodiscard]] double quantile(double p) const {
    return e50 * std::exp(sigma * boost::math::quantile(detail::standard_normal, p));
  }

  /// Truncated sample from a uniform u ∈ (0, 1): F⁻¹(u·F(e_max)), never above e_max (SPEC §2).
  [[nodiscard]] double sample(double u) const {
    // min() only absorbs the last-bit rounding of quantile(·) at u → 1; it is not a clamp.
    return std::min(quantile(u * f_max), e_max);
  }
};

class lognormal {
public:
  using params = fracture_energy_params;

  explicit lognormal(const params& p) : p_(p) {
    p_.validate();
    if (!p_.d_star)
      f_max_ = f_max(p_.sigma_inf);
  }

  [[nodiscard]] const params& parameters() const noexcept { return p_; }

  /// Median specific fracture energy E50(d) = E∞·[1 + (d0/d)^φ] (J/kg), eq. II.2.
  [[nodiscard]] double e50(double d) const {
    check_size(d);
    return p_.e_inf * (1.0 + std::pow(p_.d0 / d, p_.phi));
  }

  /// σ(d) = σ∞·[1 + (d*/d)^θ] with the optional size effect, else σ∞, eq. II.4.
  [[nodiscard]] double sigma(double d) const {
    check_size(d);
    return p_.d_star ? p_.sigma_inf * (1.0 + std::pow(*p_.d_star / d, *p_.theta)) : p_.sigma_inf;
  }

  /// The distribution at size d (m).
  [[nodiscard]] at_size at(double d) const {
    const double median = e50(d);
    const double s = sigma(d);
    return {median, s, p_.truncation * median, p_.d_star ? f_max(s) : f_max_};
  }

  [[nodiscard]] double cdf(double e_spec, double d) const { return at(d).cdf(e_spec); }
  [[nodiscard]] double quantile(double p, double d) const {
    require(p > 0.0 && p < 1.0, "probability", p, "in (0, 1)");
    return at(d).quantile(p);
  }
  [[nodiscard]] double sample(double u, double d) const { return at(d).sample(u); }

private:
  /// F(truncation·E50) = Φ(ln(truncation)/σ): a constant when σ is.
  [[nodiscard]] double f_max(double s) const {
    return boost::math::cdf(detail::standard_normal, std::log(p_.truncation) / s);
  }
  static void check_size(double d) {
    require(detail::positive(d), "size", d, "finite and > 0 (m)");
  }

  params p_;
  double f_max_ = 0.0; // F(e_max) when σ does not depend on size
};

} // namespace dembreak::fracture_energy
