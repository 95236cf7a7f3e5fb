// The reference materials of tests/reference/core_values.hpp as dembreak parameter aggregates.
#pragma once

#include <dembreak/fracture_energy.hpp>
#include <dembreak/material.hpp>

#include <optional>

#include "reference/core_values.hpp"

namespace dembreak::test {

inline fracture_energy_params params_of(const reference::material_ref& m) {
  fracture_energy_params p{.e_inf = m.e_inf, .d0 = m.d0, .phi = m.phi, .sigma_inf = m.sigma_inf};
  if (m.d_star > 0.0) {
    p.d_star = m.d_star;
    p.theta = m.theta;
  }
  p.truncation = m.truncation;
  return p;
}

inline fracture_energy::lognormal lognormal_of(const reference::material_ref& m) {
  return fracture_energy::lognormal(params_of(m));
}

/// The copper ore of Table IV.5 (elastic constants assumed: the dissertation gives none).
inline material copper_ore() {
  return {.name = "copper ore",
          .fracture_energy = {.e_inf = 60.0, .d0 = 0.4, .phi = 0.45, .sigma_inf = 0.8},
          .damage = {.gamma = 5.0},
          .t10 = {.A = 67.7, .b_prime = 0.029},
          .elastic = elastic_params{.youngs_modulus = 7e10, .poisson_ratio = 0.25},
          .density = 2700.0};
}

/// The iron-ore pellet of Table IV.2 (t10, elastic constants and density assumed).
inline material pellet() {
  return {.name = "iron ore pellet",
          .fracture_energy = {.e_inf = 33.32, .d0 = 27.74e-3, .phi = 1.480, .sigma_inf = 0.736},
          .damage = {.gamma = 7.5},
          .t10 = {.A = 50.0, .b_prime = 0.05},
          .elastic = elastic_params{.youngs_modulus = 5e9, .poisson_ratio = 0.25},
          .density = 4000.0};
}

} // namespace dembreak::test
