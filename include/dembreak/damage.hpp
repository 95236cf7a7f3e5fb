// Damage of a particle that an impact does not break: eqs. II.7, II.8, III.5 (SPEC §4).
//
// Tavares & King (2002) continuum-damage model: with x = E_ef/(Ef·m_p) ∈ (0, 1), the damage D
// solves D = [(2γ/(2γ − 5D + 5))·x]^(2γ/5) (III.5), and the particle's fracture energy becomes
// Ef·(1 − D). The physical root is the smallest in (0, 1).
#pragma once

#include <boost/math/tools/roots.hpp>

#include <cmath>
#include <cstdint>
#include <tuple>

#include "material.hpp"

namespace dembreak::damage {

class tavares {
public:
  using params = damage_params;

  static constexpr int digits = 44; // binary digits: relative tolerance ~1e-13
  static constexpr std::uintmax_t max_iterations = 100;

  explicit tavares(const params& p) : p_(p) { p_.validate(); }

  [[nodiscard]] const params& parameters() const noexcept { return p_; }

  /// D for 0 < x < 1 (x = E_ef/(Ef·m_p)); x ≥ 1 means breakage, not damage.
  ///
  /// g(D) = D − R(D), R the right side of III.5, is concave on [0, 1] with g(0) < 0 < g(1), so
  /// Newton's method started left of the root (where g ≤ 0) rises monotonically to the smallest
  /// root and never overshoots it. R(0) is such a start (the first fixed-point iterate); near
  /// x → 1 the square-root asymptote 1 − a·√(2(1 − x)/(a + 1)), a = 2γ/5, is a closer one when
  /// it lies left of the root. Boost's bracketed Newton safeguards the iteration with bisection.
  [[nodiscard]] double solve(double x) const {
    const double g = p_.gamma;
    const double a = 0.4 * g;
    auto rhs = [&](double d) { return std::pow(2.0 * g * x / (2.0 * g + 5.0 - 5.0 * d), a); };
    auto f = [&](double d) {
      const double r = rhs(d);
      return std::make_tuple(d - r, 1.0 - 5.0 * a * r / (2.0 * g + 5.0 - 5.0 * d));
    };
    double lo = rhs(0.0);
    double hi = 1.0;
    double guess = lo;
    const double near_one = 1.0 - a * std::sqrt(2.0 * (1.0 - x) / (a + 1.0));
    if (near_one > lo) {
      if (near_one - rhs(near_one) <= 0.0) {
        lo = guess = near_one;
      } else {
        hi = near_one;
      }
    }
    std::uintmax_t iterations = max_iterations;
    const double d =
        boost::math::tools::newton_raphson_iterate(f, guess, lo, hi, digits, iterations);
    if (iterations >= max_iterations)
      throw convergence_error("damage::tavares::solve did not converge for x = " +
                              std::to_string(x));
    return d;
  }

  /// The fracture energy after damage: Ef·(1 − D) (eq. II.7).
  [[nodiscard]] double damaged(double e_f, double x) const { return e_f * (1.0 - solve(x)); }

private:
  params p_;
};

} // namespace dembreak::damage
