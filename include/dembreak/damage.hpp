// Damage of a particle that an impact does not break: eqs. II.7, II.8, III.5 (SPEC §4).
//
// Tavares & King (2002) continuum-damage model: with x = E_ef/(Ef·m_p) ∈ (0, 1), the damage D
// solves D = [(2γ/(2γ − 5D + 5))·x]^(2γ/5) (III.5), and the particle's fracture energy becomes
// Ef·(1 − D). The physical root is the smallest in (0, 1).
#pragma once

#include <boost/math/tools/roots.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>
#include <type_traits>

#include "detail/checks.hpp"
#include "errors.hpp"
#include "role.hpp"

namespace dembreak::damage {

/// Damage accumulation, eqs. II.7, II.8, III.5 (SPEC §4).
struct tavares_params {
  double gamma; // -, damage exponent γ

  void validate() const {
    require(detail::positive(gamma), "damage.gamma", gamma, "finite and > 0");
  }
};

/// Reads the "damage" section of a material file (io/json.hpp) into tavares_params.
template <class Section>
[[nodiscard]] tavares_params read_params(const Section& s, std::type_identity<tavares_params>) {
  s.allow_only({"gamma"});
  return {.gamma = s.number("gamma")};
}

/// The damage role (SPEC §4). With m a const M&, x a double in (0, 1) (x = E_ef/(Ef·m_p)):
// clang-format off
// | expression      | type   | meaning                                                  |
// |-----------------|--------|----------------------------------------------------------|
// | M::params, M(p) |        | ParameterisedBy (role.hpp): the section "damage"         |
// | m.solve(x)      | double | the damage D in [0, 1): Ef becomes Ef·(1 − D) (II.7)     |
// clang-format on
template <class M>
concept DamageModel = ParameterisedBy<M> && std::copy_constructible<M> &&
    requires(const M& m, double x) {
  { m.solve(x) } -> std::same_as<double>;
};

class tavares {
public:
  using params = tavares_params;

  static constexpr int digits = 44; // binary digits: relative tolerance ~1e-13
  static constexpr std::uintmax_t max_iterations = 100;

  explicit tavares(const params& p) : p_(p) {
    p_.validate();
    const double a = 2.0 * p_.gamma / 5.0;
    if (a == std::floor(a) && a <= 8.0)
      integer_a_ = static_cast<int>(a); // γ = 5, 7.5, 10, ...
  }

  [[nodiscard]] const params& parameters() const noexcept { return p_; }

  /// D for 0 < x < 1 (x = E_ef/(Ef·m_p)); x ≥ 1 means breakage, not damage.
  ///
  /// With a = 2γ/5 and y = D^(1/a), III.5 reads h(y) = (2γ + 5)·y − 5·y^(a+1) − 2γx = 0.
  /// h(0) < 0 < h(1) and h is concave, so it has exactly one root in (0, 1): the smallest root
  /// of III.5. y0 = 2γx/(2γ + 5) (the first fixed-point iterate) lies left of it; near x → 1 the
  /// square-root asymptote D ≈ 1 − a·√(2(1 − x)/(a + 1)) (SPEC §4) narrows the bracket from the
  /// side h says it is on. Boost's Halley iteration, safeguarded by bisection in the bracket,
  /// converges in 1–4 steps. Near x = 1 the root is a near-double root: there D is as
  /// ill-conditioned in x as III.5 itself (dD/dx ∝ (1 − x)^(−1/2)), still within 1e-12 relative at
  /// x = 1 − 1e-6.
  [[nodiscard]] double solve(double x) const {
    const double a = 2.0 * p_.gamma / 5.0;
    const double b = 2.0 * p_.gamma + 5.0;
    const double c = 2.0 * p_.gamma * x;
    auto h = [&](double y) {
      const double ya = power(y);
      return std::make_tuple(b * y - 5.0 * ya * y - c, b - 5.0 * (a + 1.0) * ya,
                             -5.0 * a * (a + 1.0) * ya / y);
    };
    double lo = c / b;
    double hi = 1.0;
    double guess = lo;
    // In y the asymptote is y ≈ 1 − √(2(1 − x)/(a + 1)) (from D = y^a ≈ 1 − a(1 − y)).
    const double near_one = 1.0 - std::sqrt(2.0 * (1.0 - x) / (a + 1.0));
    if (near_one > lo) {
      const double h_near = std::get<0>(h(near_one));
      if (h_near <= 0.0) {
        lo = guess = near_one;
      } else { // root in [lo, near_one]: start from the secant, h(lo) = −5·lo^(a+1)
        const double h_lo = -5.0 * lo * power(lo);
        hi = near_one;
        guess = lo - h_lo * (near_one - lo) / (h_near - h_lo);
      }
    }
    std::uintmax_t iterations = max_iterations;
    const double y = boost::math::tools::halley_iterate(h, guess, lo, hi, digits, iterations);
    if (iterations >= max_iterations)
      throw convergence_error("damage::tavares::solve did not converge for x = " +
                              std::to_string(x));
    return power(y);
  }

  /// The fracture energy after damage: Ef·(1 − D) (eq. II.7).
  [[nodiscard]] double damaged(double e_f, double x) const { return e_f * (1.0 - solve(x)); }

private:
  /// y^a, a = 2γ/5: by multiplication when a is a small integer (γ = 5 gives 2, 7.5 gives 3),
  /// where it is also exact to rounding, else std::pow.
  [[nodiscard]] double power(double y) const noexcept {
    if (integer_a_ == 0)
      return std::pow(y, 2.0 * p_.gamma / 5.0);
    double r = y;
    for (int k = 1; k < integer_a_; ++k)
      r *= y;
    return r;
  }

  params p_;
  int integer_a_ = 0; // a when it is a small integer, else 0
};

static_assert(DamageModel<tavares>);

} // namespace dembreak::damage
