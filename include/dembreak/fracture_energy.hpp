// Fracture energy of a particle: eqs. II.1, II.2, II.4, III.1 (SPEC §2).
//
// Tavares & King (1998) lognormal distribution of specific fracture energy Ef (J/kg) with the
// size effect of Tavares (2007): E50(d) = E∞·[1 + (d0/d)^φ], σ(d) = σ∞·[1 + (d*/d)^θ], truncated
// above at truncation·E50 (das Chagas 2019, III.1). Sampling is truncated sampling, not clamping.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <type_traits>

#include "detail/checks.hpp"
#include "detail/math_policy.hpp"
#include "errors.hpp"
#include "fracture_energy/concept.hpp"

namespace dembreak::fracture_energy {

/// Fracture-energy distribution, eqs. II.1, II.2, II.4, III.1 (SPEC §2).
struct lognormal_params {
  double e_inf;                   // J/kg, asymptotic median specific fracture energy E∞
  double d0;                      // m, size-effect length
  double phi;                     // -, size-effect exponent φ
  double sigma_inf;               // -, lognormal standard deviation of ln Ef at large size
  std::optional<double> d_star{}; // m, size effect of σ (II.4); absent: σ constant
  std::optional<double> theta{};  // -, exponent of the σ size effect (II.4)
  double truncation = 4.0;        // -, upper truncation Ef ≤ truncation·E50 (III.1)

  void validate() const {
    require(detail::positive(e_inf), "fracture_energy.e_inf", e_inf, "finite and > 0 (J/kg)");
    require(detail::non_negative(d0), "fracture_energy.d0", d0, "finite and >= 0 (m)");
    require(detail::non_negative(phi), "fracture_energy.phi", phi, "finite and >= 0");
    require(detail::positive(sigma_inf), "fracture_energy.sigma_inf", sigma_inf, "finite and > 0");
    require(d_star.has_value() == theta.has_value(), "fracture_energy.d_star", d_star.value_or(NAN),
            "given together with fracture_energy.theta");
    if (d_star) {
      require(detail::non_negative(*d_star), "fracture_energy.d_star", *d_star,
              "finite and >= 0 (m)");
      require(detail::non_negative(*theta), "fracture_energy.theta", *theta, "finite and >= 0");
    }
    require(std::isfinite(truncation) && truncation > 1.0, "fracture_energy.truncation", truncation,
            "finite and > 1");
  }
};

/// Reads the "fracture_energy" section of a material file (io/json.hpp: a Section is an
/// io::json_object) into lognormal_params; d_star, theta and truncation are optional.
template <class Section>
[[nodiscard]] lognormal_params read_params(const Section& s, std::type_identity<lognormal_params>) {
  s.allow_only({"e_inf", "d0", "phi", "sigma_inf", "d_star", "theta", "truncation"});
  return {.e_inf = s.number("e_inf"),
          .d0 = s.number("d0"),
          .phi = s.number("phi"),
          .sigma_inf = s.number("sigma_inf"),
          .d_star = s.optional_number("d_star"),
          .theta = s.optional_number("theta"),
          .truncation = s.number("truncation", 4.0)};
}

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
  using params = lognormal_params;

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

static_assert(FractureEnergyModel<lognormal>);

} // namespace dembreak::fracture_energy
