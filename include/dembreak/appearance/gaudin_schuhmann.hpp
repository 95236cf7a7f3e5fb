// Gaudin–Schuhmann appearance function from t10 (SPEC §6's role, an alternative to
// appearance::incomplete_beta).
//
// The Gaudin–Schuhmann (power-law) size distribution of the fragments of one breakage (Gaudin
// 1926; Schuhmann 1940, AIME Tech. Publ. 1189), cumulative mass percent passing x = fragment size
// / parent size: P(x) = 100·(x/k)^α for x < k, 100 above, k the relative top size. Its exponent
// is set here by t10 = P(1/10): α = ln(t10/100)/ln(1/(10k)), so t_n = P(1/n) = 100·(1/(n·k))^α;
// with k = 1 (the default) α = 2 − log10(t10) and t_n = 100·n^(−α).
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "../detail/checks.hpp"
#include "../errors.hpp"
#include "concept.hpp"

namespace dembreak::appearance {

/// Parameters of the Gaudin–Schuhmann appearance (material-file section "appearance").
struct gaudin_schuhmann_params {
  static constexpr bool optional_section = true; // absent: top_size = 1
  double top_size = 1.0; // -, k: the top size relative to the parent, in (0.1, 1]

  void validate() const {
    require(std::isfinite(top_size) && top_size > 0.1 && top_size <= 1.0, "appearance.top_size",
            top_size, "in (0.1, 1]");
  }
};

/// Reads the "appearance" section of a material file: top_size (optional).
template <class Section>
[[nodiscard]] gaudin_schuhmann_params read_params(const Section& s,
                                                  std::type_identity<gaudin_schuhmann_params>) {
  s.allow_only({"top_size"});
  return {.top_size = s.number("top_size", 1.0)};
}

/// P(x) = 100·min(1, (x/k)^α) (%), 0 for x ≤ 0.
struct power_law_curve {
  double top_size; // k
  double exponent; // α ≥ 0

  [[nodiscard]] double operator()(double x) const {
    if (!(x > 0.0))
      return 0.0;
    return x >= top_size ? 100.0 : 100.0 * std::pow(x / top_size, exponent);
  }
};

class gaudin_schuhmann {
public:
  using params = gaudin_schuhmann_params;

  gaudin_schuhmann() : gaudin_schuhmann(params{}) {}
  explicit gaudin_schuhmann(const params& p) : p_(p) { p_.validate(); }

  [[nodiscard]] const params& parameters() const noexcept { return p_; }

  /// α = ln(t10/100)/ln(1/(10k)) for 0 < t10 ≤ 100 (%).
  [[nodiscard]] double exponent(double t10) const {
    require(std::isfinite(t10) && t10 > 0.0 && t10 <= 100.0, "t10", t10, "in (0, 100] (%)");
    return std::log(t10 / 100.0) / std::log(0.1 / p_.top_size);
  }

  /// The passing curve P(x) for a breakage of intensity t10 (%).
  [[nodiscard]] power_law_curve passing(double t10) const { return {p_.top_size, exponent(t10)}; }

  /// t_n = P(1/n) (%), n ≥ 1.
  [[nodiscard]] double t_n(double t10, double n) const { return passing(t10)(1.0 / n); }

private:
  params p_;
};

static_assert(AppearanceModel<gaudin_schuhmann>);

} // namespace dembreak::appearance
