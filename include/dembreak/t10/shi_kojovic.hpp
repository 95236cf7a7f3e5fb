// Shi–Kojovic breakage intensity (SPEC §5's role, an alternative to t10::tavares) on the
// Vogel–Peukert fracture-energy model.
//
// Shi & Kojovic (2007, Int. J. Miner. Process. 82, 156–163) extend Vogel & Peukert's breakage
// probability to the breakage index: t10 = M·{1 − exp[−f_mat·x·k·(E_cs − E_min)]} (%), with the
// same f_mat and x·E_min as the breakage probability. Here k = 1 (one breaking impact, E_cs =
// E_spec), and f_mat·x and E_min(x) are those of the particle's fracture_energy::vogel_peukert
// distribution, so this model takes only that distribution (T10Model<shi_kojovic, D> holds for
// D = shifted_exponential alone). Below E_min (a particle weakened by damage) t10 is 0.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "../errors.hpp"
#include "../fracture_energy/vogel_peukert.hpp"
#include "../t10.hpp"

namespace dembreak::t10 {

/// Parameters of the Shi–Kojovic model (material-file section "t10").
struct shi_kojovic_params {
  double M; // %, maximum t10

  void validate() const {
    require(std::isfinite(M) && M > 0.0 && M <= 100.0, "t10.M", M, "in (0, 100] (%)");
  }
};

/// Reads the "t10" section of a material file: M.
template <class Section>
[[nodiscard]] shi_kojovic_params read_params(const Section& s,
                                             std::type_identity<shi_kojovic_params>) {
  s.allow_only({"M"});
  return {.M = s.number("M")};
}

class shi_kojovic {
public:
  using params = shi_kojovic_params;

  explicit shi_kojovic(const params& p) : p_(p) { p_.validate(); }

  [[nodiscard]] const params& parameters() const noexcept { return p_; }

  /// t10 = M·(1 − exp(−f_mat·x·(E_spec − E_min))) (%), 0 for E_spec ≤ E_min.
  [[nodiscard]] double t10(double e_spec, const fracture_energy::shifted_exponential& fe) const {
    return -p_.M * std::expm1(-fe.rate * std::max(0.0, e_spec - fe.e_min));
  }

  /// M.
  [[nodiscard]] double max_t10() const noexcept { return p_.M; }

private:
  params p_;
};

static_assert(T10Model<shi_kojovic, fracture_energy::shifted_exponential>);
static_assert(!T10Model<shi_kojovic, fracture_energy::at_size>);

} // namespace dembreak::t10
