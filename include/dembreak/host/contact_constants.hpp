// Constants of the Hertz–Mindlin no-slip contact law of SPEC §13 for a pair of bodies: the
// effective moduli E* and G*, the damping ratio β of a restitution e, and what the batch law
// (hertz_mindlin.hpp) reads per kind of interaction.
//
// For bodies i, j: 1/E* = Σ(1 − ν²)/E, 1/G* = Σ 2(2 − ν)(1 + ν)/E, β = ln e / √(ln² e + π²)
// (Tsuji et al. 1992 with the 2 √(5/6) factor of EDEM's Hertz–Mindlin model; SPEC §13).
// The elastic constants of a body are the library's own dembreak::elastic_params (material.hpp).
#pragma once

#include <dembreak/material.hpp>

#include <cmath>
#include <numbers>

namespace dembreak::host::hertz_mindlin {

/// E* of two bodies (SPEC §13).
[[nodiscard]] inline double effective_modulus(const elastic_params& a, const elastic_params& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

/// G* of two bodies (SPEC §13).
[[nodiscard]] inline double effective_shear_modulus(const elastic_params& a,
                                                    const elastic_params& b) {
  const auto term = [](const elastic_params& c) {
    return 2.0 * (2.0 - c.poisson_ratio) * (1.0 + c.poisson_ratio) / c.youngs_modulus;
  };
  return 1.0 / (term(a) + term(b));
}

/// β = ln e / √(ln² e + π²) for a restitution e ∈ (0, 1]; β ≤ 0 (SPEC §13).
[[nodiscard]] inline double damping_ratio(double restitution) {
  const double l = std::log(restitution);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

/// Constants of one kind of interaction (a pair of materials, or a material and a body).
struct pair_constants {
  double e_star;               // Pa, E*
  double g_star;               // Pa, G*
  double damping;              // -, −2 √(5/6) β ≥ 0
  double friction;             // -, μ
  double root_stiffness_ratio; // -, √(S_t/S_n) = √(4 G*/E*)

  [[nodiscard]] static pair_constants make(const elastic_params& a, const elastic_params& b,
                                           double restitution, double friction) {
    const double e_star = effective_modulus(a, b), g_star = effective_shear_modulus(a, b);
    return {e_star, g_star, -2.0 * std::sqrt(5.0 / 6.0) * damping_ratio(restitution), friction,
            std::sqrt(4.0 * g_star / e_star)};
  }
};

} // namespace dembreak::host::hertz_mindlin
