// Vogel–Peukert breakage probability as a fracture-energy model (SPEC §2's role, an alternative
// to fracture_energy::lognormal).
//
// Vogel & Peukert (2003, Powder Technol. 129, 101–110; 2004, Chem. Eng. Sci. 59): a particle of
// size x hit k times with the mass-specific energy W_m,kin breaks with probability
// P_B = 1 − exp(−f_mat·x·k·(W_m,kin − W_m,min)), where x·W_m,min is a material constant. For one
// impact (k = 1) this is the distribution of the particle's specific fracture energy Ef: a
// shifted exponential, F(E; x) = 1 − exp(−f_mat·x·(E − W_min(x))) for E ≥ W_min(x) = (x·W_m,min)/x,
// else 0. Its size effect: E50(x) = W_min(x) + ln 2/(f_mat·x), both terms ∝ 1/x.
#pragma once

#include <cmath>
#include <type_traits>

#include "../detail/checks.hpp"
#include "../errors.hpp"
#include "concept.hpp"

namespace dembreak::fracture_energy {

/// Parameters of the Vogel–Peukert model (material-file section "fracture_energy").
struct vogel_peukert_params {
  double f_mat;   // kg/(J·m), material strength parameter f_mat
  double x_w_min; // J·m/kg, x·W_m,min: size times the threshold specific energy

  void validate() const {
    require(detail::positive(f_mat), "fracture_energy.f_mat", f_mat, "finite and > 0 (kg/(J·m))");
    require(detail::non_negative(x_w_min), "fracture_energy.x_w_min", x_w_min,
            "finite and >= 0 (J·m/kg)");
  }
};

/// Reads the "fracture_energy" section of a material file: f_mat, x_w_min.
template <class Section>
[[nodiscard]] vogel_peukert_params read_params(const Section& s,
                                               std::type_identity<vogel_peukert_params>) {
  s.allow_only({"f_mat", "x_w_min"});
  return {.f_mat = s.number("f_mat"), .x_w_min = s.number("x_w_min")};
}

/// F(E) = 1 − exp(−rate·(E − e_min)) for E ≥ e_min, else 0 (J/kg).
struct shifted_exponential {
  double e_min = 0.0; // J/kg, W_min(x)
  double rate = 1.0;  // kg/J, f_mat·x

  [[nodiscard]] double cdf(double e_spec) const {
    return e_spec <= e_min ? 0.0 : -std::expm1(-rate * (e_spec - e_min));
  }
  /// F⁻¹(p) = e_min − ln(1 − p)/rate, 0 ≤ p < 1.
  [[nodiscard]] double quantile(double p) const { return e_min - std::log1p(-p) / rate; }
  /// Untruncated: F⁻¹(u).
  [[nodiscard]] double sample(double u) const { return quantile(u); }
  /// The median E50 = e_min + ln 2/rate.
  [[nodiscard]] double e50() const { return quantile(0.5); }
};

class vogel_peukert {
public:
  using params = vogel_peukert_params;

  explicit vogel_peukert(const params& p) : p_(p) { p_.validate(); }

  [[nodiscard]] const params& parameters() const noexcept { return p_; }

  /// The distribution of Ef at size d (m): W_min = x_w_min/d, rate = f_mat·d.
  [[nodiscard]] shifted_exponential at(double d) const {
    require(detail::positive(d), "size", d, "finite and > 0 (m)");
    return {p_.x_w_min / d, p_.f_mat * d};
  }

  /// P_B for k impacts of specific energy w (J/kg) on a particle of size d (m), Vogel & Peukert.
  [[nodiscard]] double breakage_probability(double w, double d, double k = 1.0) const {
    const auto dist = at(d);
    return w <= dist.e_min ? 0.0 : -std::expm1(-dist.rate * k * (w - dist.e_min));
  }

private:
  params p_;
};

static_assert(FractureEnergyModel<vogel_peukert>);

} // namespace dembreak::fracture_energy
