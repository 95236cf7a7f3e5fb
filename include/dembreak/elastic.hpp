// Elastic constants of a body and its contact stiffness (SPEC §1, §3, §13).
#pragma once

#include <cmath>

#include "detail/checks.hpp"
#include "errors.hpp"

namespace dembreak {

/// Elastic constants of a body (SPEC §1, §3, §13).
struct elastic_params {
  double youngs_modulus; // Pa, Y
  double poisson_ratio;  // -, ν

  void validate() const {
    require(detail::positive(youngs_modulus), "elastic.youngs_modulus", youngs_modulus,
            "finite and > 0 (Pa)");
    require(std::isfinite(poisson_ratio) && poisson_ratio > -1.0 && poisson_ratio < 0.5,
            "elastic.poisson_ratio", poisson_ratio, "in (-1, 0.5)");
  }

  /// Contact stiffness k = Y/(1 − ν²), eq. III.4.
  [[nodiscard]] double stiffness() const {
    return youngs_modulus / (1.0 - poisson_ratio * poisson_ratio);
  }
};

} // namespace dembreak
