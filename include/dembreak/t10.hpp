// Breakage intensity t10 of a broken particle: eqs. III.6, III.7 (SPEC §5).
//
// t10 = A·[1 − exp(−b'·E_spec/E50b)] (%), where E50b = E50·exp[√2σ·erf⁻¹(F(E_spec) − 1)] is the
// median fracture energy of those particles of the size that E_spec breaks (Tavares 2009;
// das Chagas 2019, III.6–III.7), F the untruncated lognormal CDF of §2.
#pragma once

#include <cmath>
#include <concepts>
#include <numbers>
#include <type_traits>

#include "detail/checks.hpp"
#include "detail/math_policy.hpp"
#include "errors.hpp"
#include "fracture_energy.hpp"
#include "fracture_energy/concept.hpp"
#include "role.hpp"

namespace dembreak::t10 {

/// Breakage intensity, eqs. III.6, III.7 (SPEC §5).
struct tavares_params {
  double A;       // %, maximum t10
  double b_prime; // -, energy coefficient b'

  void validate() const {
    require(std::isfinite(A) && A > 0.0 && A <= 100.0, "t10.A", A, "in (0, 100] (%)");
    require(detail::positive(b_prime), "t10.b_prime", b_prime, "finite and > 0");
  }
};

/// Reads the "t10" section of a material file (io/json.hpp) into tavares_params.
template <class Section>
[[nodiscard]] tavares_params read_params(const Section& s, std::type_identity<tavares_params>) {
  s.allow_only({"A", "b_prime"});
  return {.A = s.number("A"), .b_prime = s.number("b_prime")};
}

namespace detail {

/// δ = z − w > 0 where Φ(w) = Φ(z)/2, for z ≤ −36 where Φ(z) underflows a double.
/// From Φ(z) = φ(z)/|z|·S(z), S(z) = 1 − z⁻² + 3z⁻⁴ − 15z⁻⁶ (asymptotic, error O(z⁻⁸)):
/// |z|δ + δ²/2 + ln(1 + δ/|z|) + ln S(z) − ln S(z − δ) = ln 2, solved by fixed-point
/// iteration (contraction factor ≈ δ/|z| < 0.001).
[[nodiscard]] inline double half_tail_shift(double z) {
  auto log_s = [](double t) {
    const double u = 1.0 / (t * t);
    return std::log1p(u * (-1.0 + u * (3.0 - 15.0 * u)));
  };
  const double abs_z = -z;
  double delta = std::numbers::ln2 / abs_z;
  for (int k = 0; k < 6; ++k)
    delta = (std::numbers::ln2 - 0.5 * delta * delta - std::log1p(delta / abs_z) - log_s(z) +
             log_s(z - delta)) /
            abs_z;
  return delta;
}

/// z − w with Φ(w) = Φ(z)/2, for every z (the standard-normal form of III.7).
[[nodiscard]] inline double half_probability_shift(double z) {
  if (z <= -36.0)
    return half_tail_shift(z);
  const double half = 0.5 * boost::math::cdf(dembreak::detail::standard_normal, z);
  return z - boost::math::quantile(dembreak::detail::standard_normal, half);
}

} // namespace detail

/// E_spec/E50b = exp(σ·(z − w)), z = ln(E_spec/E50)/σ, Φ(w) = Φ(z)/2: the ratio III.6 needs,
/// computed without forming F(E_spec) − 1 (which loses all digits when F is small).
[[nodiscard]] inline double energy_ratio(double e_spec, const fracture_energy::at_size& fe) {
  const double z = std::log(e_spec / fe.e50) / fe.sigma;
  return std::exp(fe.sigma * detail::half_probability_shift(z));
}

/// E_spec/E50b with E50b = F⁻¹(F(E_spec)/2) (SPEC §5) for any fracture-energy distribution.
template <fracture_energy::FractureEnergyDistribution D>
[[nodiscard]] double energy_ratio(double e_spec, const D& fe) {
  return e_spec / fe.quantile(0.5 * fe.cdf(e_spec));
}

/// E50b (J/kg), eq. III.7, accurate for every E_spec > 0.
template <fracture_energy::FractureEnergyDistribution D>
[[nodiscard]] double e50b(double e_spec, const D& fe) {
  return e_spec / energy_ratio(e_spec, fe);
}

/// The t10 role (SPEC §5). With m a const M&, e a double > 0 (J/kg, E_spec) and fe a const D&
/// (the config's fracture-energy distribution at the parent's size):
///
// clang-format off
/// | expression      | type   | meaning                                                    |
/// |-----------------|--------|------------------------------------------------------------|
/// | M::params, M(p) |        | ParameterisedBy (role.hpp): the section "t10"              |
/// | m.t10(e, fe)    | double | t10 (%) in (0, 100] of a particle broken by E_spec = e      |
/// | m.max_t10()     | double | the largest t10 (%) it gives: the family table's top       |
// clang-format on
template <class M, class D>
concept T10Model = ParameterisedBy<M> && std::copy_constructible<M> &&
    fracture_energy::FractureEnergyDistribution<D> && requires(const M& m, double e, const D& fe) {
  { m.t10(e, fe) } -> std::same_as<double>;
  { m.max_t10() } -> std::same_as<double>;
};

class tavares {
public:
  using params = tavares_params;

  explicit tavares(const params& p) : p_(p) { p_.validate(); }

  [[nodiscard]] const params& parameters() const noexcept { return p_; }

  /// t10 (%) for a particle of Ef distribution `fe` broken by the specific energy E_spec (J/kg).
  /// As E_spec → 0 it tends to A·(1 − e^(−b')), not to 0 (SPEC §5).
  template <fracture_energy::FractureEnergyDistribution D>
  [[nodiscard]] double t10(double e_spec, const D& fe) const {
    return -p_.A * std::expm1(-p_.b_prime * energy_ratio(e_spec, fe));
  }

  /// A: t10 tends to it as E_spec grows.
  [[nodiscard]] double max_t10() const noexcept { return p_.A; }

private:
  params p_;
};

static_assert(T10Model<tavares, fracture_energy::at_size>);

} // namespace dembreak::t10
