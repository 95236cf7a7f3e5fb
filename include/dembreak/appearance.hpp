// Appearance function: t_n from t10 and the cumulative passing curve P(x) (SPEC §6, eq. II.5).
//
// t_n is the cumulative mass percent of the fragments passing 1/n of the parent size. The
// incomplete-beta fit of Carvalho et al. (2015) gives t_n = 100·I_{t10/100}(Z_n, W_n), I the
// regularized incomplete beta function, for n ∈ {2, 4, 25, 50, 75}. The passing curve P(x),
// x = fragment size / parent size, interpolates (1, 100), (1/n, t_n) monotonically (PCHIP) in
// (ln x, ln P), extrapolating the last log–log segment below x = 1/75.
#pragma once

// Boost 1.74's pchip.hpp calls unqualified isnan(double); <math.h> declares ::isnan for it.
#include <math.h> // NOLINT(modernize-deprecated-headers)

#include <boost/math/interpolators/pchip.hpp>
#include <boost/math/special_functions/beta.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "appearance/concept.hpp"
#include "detail/checks.hpp"
#include "detail/math_policy.hpp"
#include "errors.hpp"

namespace dembreak::appearance {

/// Parameters (Z_n, W_n) of one incomplete-beta t_n curve (eq. II.5).
struct beta_pair {
  double z;
  double w;
};

/// Incomplete-beta appearance function, t_n for n ∈ {2, 4, 25, 50, 75} (SPEC §6).
struct incomplete_beta_params {
  static constexpr bool optional_section = true; // absent: Table IV.4
  static constexpr std::array<int, 5> n{2, 4, 25, 50, 75};
  // Table IV.4: material-independent fit over the UFRJ drop-weight database.
  std::array<beta_pair, 5> t_n{
      {{0.9592, 5.7796}, {1.1048, 2.6186}, {0.9809, 0.5235}, {0.9555, 0.3389}, {0.9338, 0.2547}}};

  void validate() const {
    for (std::size_t k = 0; k < t_n.size(); ++k) {
      const std::string name = "appearance.t" + std::to_string(n[k]);
      require(detail::positive(t_n[k].z), name + ".Z", t_n[k].z, "finite and > 0");
      require(detail::positive(t_n[k].w), name + ".W", t_n[k].w, "finite and > 0");
    }
  }
};

/// Reads the "appearance" section of a material file (io/json.hpp): "t2" ... "t75" as [Z, W].
template <class Section>
[[nodiscard]] incomplete_beta_params read_params(const Section& s,
                                                 std::type_identity<incomplete_beta_params>) {
  s.allow_only({"t2", "t4", "t25", "t50", "t75"});
  incomplete_beta_params p;
  for (std::size_t k = 0; k < incomplete_beta_params::n.size(); ++k) {
    const auto [z, w] = s.pair("t" + std::to_string(incomplete_beta_params::n[k]));
    p.t_n[k] = {z, w};
  }
  return p;
}

/// t10 and the five t_n of incomplete_beta_params::n, all in percent.
struct t_values {
  double t10;
  std::array<double, 5> t_n; // t2, t4, t25, t50, t75
};

/// P(x) in percent for x = fragment size / parent size: non-decreasing, P(x ≥ 1) = 100.
class passing_curve {
public:
  explicit passing_curve(const t_values& t) {
    // Knots in ascending x: 1/75, 1/50, 1/25, 1/10, 1/4, 1/2, 1.
    const std::array<double, 7> n{75, 50, 25, 10, 4, 2, 1};
    const std::array<double, 7> p{t.t_n[4], t.t_n[3], t.t_n[2], t.t10, t.t_n[1], t.t_n[0], 100.0};
    std::vector<double> ln_x(7);
    std::vector<double> ln_p(7);
    for (std::size_t k = 0; k < 7; ++k) {
      require(detail::positive(p[k]) && p[k] <= 100.0 && (k == 0 || p[k] >= p[k - 1]),
              "appearance: t" + std::to_string(static_cast<int>(n[k])), p[k],
              "in (0, 100] and non-decreasing with size (t75 <= t50 <= ... <= t2 <= 100)");
      ln_x[k] = -std::log(n[k]);
      ln_p[k] = std::log(p[k]);
    }
    ln_x_min_ = ln_x[0];
    ln_p_min_ = ln_p[0];
    tail_slope_ = (ln_p[1] - ln_p[0]) / (ln_x[1] - ln_x[0]);
    curve_ = std::make_shared<pchip>(std::move(ln_x), std::move(ln_p));
  }

  /// Cumulative mass percent passing x·(parent size).
  [[nodiscard]] double operator()(double x) const {
    if (!(x > 0.0))
      return 0.0;
    if (x >= 1.0)
      return 100.0;
    const double ln_x = std::log(x);
    if (ln_x <= ln_x_min_)
      return std::exp(ln_p_min_ + tail_slope_ * (ln_x - ln_x_min_));
    return std::min(100.0, std::exp((*curve_)(ln_x)));
  }

private:
  using pchip = boost::math::interpolators::pchip<std::vector<double>>;
  std::shared_ptr<const pchip> curve_; // immutable, so copies share it
  double ln_x_min_;
  double ln_p_min_;
  double tail_slope_;
};

class incomplete_beta {
public:
  using params = incomplete_beta_params;

  incomplete_beta() : incomplete_beta(params{}) {}
  explicit incomplete_beta(const params& p) : p_(p) { p_.validate(); }

  [[nodiscard]] const params& parameters() const noexcept { return p_; }

  /// t_n = 100·I_{t10/100}(Z_n, W_n) for n = 2, 4, 25, 50, 75; 0 < t10 ≤ 100 (%).
  [[nodiscard]] t_values t_n(double t10) const {
    require(std::isfinite(t10) && t10 > 0.0 && t10 <= 100.0, "t10", t10, "in (0, 100] (%)");
    t_values t{t10, {}};
    for (std::size_t k = 0; k < t.t_n.size(); ++k)
      t.t_n[k] =
          100.0 * boost::math::ibeta(p_.t_n[k].z, p_.t_n[k].w, t10 / 100.0, detail::math_policy{});
    return t;
  }

  /// The passing curve P(x) for a breakage of intensity t10 (%).
  [[nodiscard]] passing_curve passing(double t10) const { return passing_curve(t_n(t10)); }

private:
  params p_;
};

static_assert(AppearanceModel<incomplete_beta>);

} // namespace dembreak::appearance
