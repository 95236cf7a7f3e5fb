// Range predicates of parameter validation (SPEC §1): finite and positive, finite and >= 0.
#pragma once

#include <cmath>

namespace dembreak::detail {

[[nodiscard]] inline bool positive(double v) {
  return std::isfinite(v) && v > 0.0;
}
[[nodiscard]] inline bool non_negative(double v) {
  return std::isfinite(v) && v >= 0.0;
}

} // namespace dembreak::detail
