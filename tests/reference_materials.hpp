// The reference materials of tests/reference/core_values.hpp as dembreak parameter aggregates.
#pragma once

#include <dembreak/fracture_energy.hpp>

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

} // namespace dembreak::test
