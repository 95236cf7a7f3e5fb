// Fragment families and the family table (SPEC §7; das Chagas 2019, III.2.3, III.3, Table III.1).
//
// A family is a list of counts c_i of fragments of relative size D_i = r^i (fragment diameter
// D_i·d), i = 1..n_c. Families for one t10 are drawn in batches of ten with binomial counts of
// mean μ_i = w_i/D_i³, w_i = P(D_{i−1}) − P(D_i) the mass retained in class i, and a batch is kept
// only if its mass is within ±5 % of theory. A family_table holds a family_set per t10 grid value.
#pragma once

#include <boost/math/distributions/binomial.hpp>

#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "appearance.hpp"
#include "detail/math_policy.hpp"
#include "errors.hpp"
#include "random.hpp"

namespace dembreak::families {

struct params {
  double ratio = 0.84089641525371454; // -, r = 2^(−1/4): D_i = r^i (Table III.1 uses 0.8)
  int classes = 10;                   // -, n_c, number of size classes
  double min_relative_size = 0.0;     // -, classes with D_i below this fraction are fines (§8)
  int batch_size = 10;                // families drawn per batch
  double batch_tolerance = 0.05;      // -, a batch is kept within ±this of its theoretical mass
  int max_batches = 10000;            // rejected batches per t10 before a convergence_error

  void validate() const {
    require(std::isfinite(ratio) && ratio > 0.0 && ratio < 1.0, "families.ratio", ratio,
            "in (0, 1)");
    require(classes >= 1 && classes <= 200, "families.classes", classes, "in [1, 200]");
    require(std::isfinite(min_relative_size) && min_relative_size >= 0.0 &&
                min_relative_size <= ratio,
            "families.min_relative_size", min_relative_size,
            "in [0, ratio] (at least the largest class must be kept)");
    require(batch_size >= 1, "families.batch_size", batch_size, ">= 1");
    require(std::isfinite(batch_tolerance) && batch_tolerance > 0.0, "families.batch_tolerance",
            batch_tolerance, "finite and > 0");
    require(max_batches >= 1, "families.max_batches", max_batches, ">= 1");
  }

  /// Number of classes kept: those with D_i ≥ min_relative_size (to rounding: r^8 = 0.25).
  [[nodiscard]] int kept_classes() const {
    int n = 0;
    while (n < classes && std::pow(ratio, n + 1) >= min_relative_size * (1.0 - 1e-12))
      ++n;
    return n;
  }
};

/// Draw from Binomial(n, p) by inversion: the smallest k with F(k) ≥ u (exact, not approximate).
/// Sequential search with the pmf recurrence for n ≤ 1000 (where (1 − p)^n cannot underflow,
/// since p ≤ ½ here); Boost.Math's quantile (rounded up, i.e. the same definition) beyond.
[[nodiscard]] inline std::uint32_t binomial(std::uint32_t n, double p, double u) {
  if (n > 1000) {
    using policy = boost::math::policies::policy<
        boost::math::policies::promote_double<false>,
        boost::math::policies::discrete_quantile<boost::math::policies::integer_round_up>>;
    return static_cast<std::uint32_t>(
        boost::math::quantile(boost::math::binomial_distribution<double, policy>(n, p), u));
  }
  const double odds = p / (1.0 - p);
  double pmf = std::pow(1.0 - p, n);
  double cdf = pmf;
  std::uint32_t k = 0;
  while (cdf < u && k < n) {
    pmf *= odds * double(n - k) / double(k + 1);
    cdf += pmf;
    ++k;
  }
  return k;
}

/// The size classes of a family: D_i and the theoretical mass fractions at one t10.
struct classes {
  static constexpr int tail_classes = 40; // fine classes below the kept ones, for the fines bank

  std::vector<double> size;      // D_i, relative to the parent diameter, descending
  std::vector<double> retained;  // w_i, mass fraction of class i
  double fines;                  // mass fraction below the smallest kept class
  std::vector<double> fine_tail; // share of the fines in each further class D_{n+j} (j = 1..40),
                                 // the last entry also holding everything below D_{n+40}

  classes(const appearance::passing_curve& passing, const params& p) {
    const int n = p.kept_classes();
    double above = 1.0; // P(D_{i−1}) as a fraction, D_0 = 1
    for (int i = 1; i <= n; ++i) {
      size.push_back(std::pow(p.ratio, i));
      const double below = passing(size.back()) / 100.0;
      retained.push_back(above - below);
      above = below;
    }
    fines = above;
    for (int j = 1; j <= tail_classes; ++j) {
      const double below = j == tail_classes ? 0.0 : passing(std::pow(p.ratio, n + j)) / 100.0;
      fine_tail.push_back(fines > 0.0 ? (above - below) / fines : 0.0);
      above = below;
    }
  }

  /// Restores classes read from a file (io/families_json.hpp).
  classes(std::vector<double> s, std::vector<double> w, double f, std::vector<double> tail)
      : size(std::move(s)), retained(std::move(w)), fines(f), fine_tail(std::move(tail)) {}

  /// Expected count μ_i = w_i/D_i³.
  [[nodiscard]] double mean_count(std::size_t i) const {
    return retained[i] / (size[i] * size[i] * size[i]);
  }
};

/// The families of one t10: counts stored row by row (family f, class i at f·n_c + i).
class family_set {
public:
  family_set(double t10, classes c, std::vector<std::uint32_t> counts)
      : t10_(t10), classes_(std::move(c)), counts_(std::move(counts)) {
    const std::size_t n = classes_.size.size();
    require(n > 0 && counts_.size() % n == 0, "family_set counts", double(counts_.size()),
            "a multiple of the number of classes");
    mass_loss_.resize(counts_.size() / n);
    for (std::size_t f = 0; f < mass_loss_.size(); ++f) {
      double mass = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        mass += counts_[f * n + i] * cube(classes_.size[i]);
      mass_loss_[f] = 1.0 - mass;
    }
  }

  [[nodiscard]] double t10() const noexcept { return t10_; }
  [[nodiscard]] const families::classes& size_classes() const noexcept { return classes_; }
  [[nodiscard]] std::size_t size() const noexcept { return mass_loss_.size(); }
  /// Counts c_i of family f.
  [[nodiscard]] std::span<const std::uint32_t> counts(std::size_t f) const noexcept {
    const std::size_t n = classes_.size.size();
    return {counts_.data() + f * n, n};
  }
  /// 1 − Σ c_i D_i³ of family f (Table III.1, last row); negative for a surplus.
  [[nodiscard]] double mass_loss(std::size_t f) const noexcept { return mass_loss_[f]; }
  [[nodiscard]] const std::vector<std::uint32_t>& all_counts() const noexcept { return counts_; }

private:
  static double cube(double x) { return x * x * x; }

  double t10_;
  families::classes classes_;
  std::vector<std::uint32_t> counts_;
  std::vector<double> mass_loss_;
};

/// Draws `count` families for one t10 (SPEC §7) from `rng`. Throws convergence_error after
/// params::max_batches rejected batches.
[[nodiscard]] inline family_set generate(double t10, const appearance::passing_curve& passing,
                                         const params& p, std::size_t count, random::stream& rng) {
  p.validate();
  classes c(passing, p);
  const std::size_t n = c.size.size();
  std::vector<std::uint32_t> trials(n);
  std::vector<double> probability(n);
  double theory = 0.0; // Σ w_i: theoretical relative mass of one family
  for (std::size_t i = 0; i < n; ++i) {
    const double mu = c.mean_count(i);
    trials[i] = std::max<std::uint32_t>(10, static_cast<std::uint32_t>(std::ceil(2.0 * mu)));
    probability[i] = mu / trials[i];
    theory += c.retained[i];
  }
  const auto batch = static_cast<std::size_t>(p.batch_size);
  std::vector<std::uint32_t> counts;
  counts.reserve((count + batch) * n);
  std::vector<std::uint32_t> drawn(batch * n);
  for (int rejected = 0; counts.size() < count * n;) {
    if (rejected == p.max_batches)
      throw convergence_error("families::generate: " + std::to_string(p.max_batches) +
                              " batches rejected (outside ±" + std::to_string(p.batch_tolerance) +
                              " of the theoretical mass) at t10 = " + std::to_string(t10) + " %");
    double mass = 0.0;
    for (std::size_t f = 0; f < batch; ++f)
      for (std::size_t i = 0; i < n; ++i) {
        drawn[f * n + i] = binomial(trials[i], probability[i], rng.uniform());
        mass += drawn[f * n + i] * c.size[i] * c.size[i] * c.size[i];
      }
    const double target = double(batch) * theory;
    if (std::abs(mass - target) <= p.batch_tolerance * target)
      counts.insert(counts.end(), drawn.begin(), drawn.end());
    else
      ++rejected;
  }
  counts.resize(count * n);
  return family_set(t10, std::move(c), std::move(counts));
}

/// How a table picks the family set for a t10 between grid values.
enum class selection { nearest, stochastic_rounding };

struct table_params {
  double t10_step = 1.0;      // %, grid spacing: t10 = step, 2·step, ... ≤ t10_max
  double t10_max = 0.0;       // %, 0: ⌊A⌋ of the material
  std::size_t families = 100; // families per grid value
  selection select = selection::nearest;

  void validate() const {
    require(std::isfinite(t10_step) && t10_step > 0.0 && t10_step <= 100.0, "family_table.t10_step",
            t10_step, "in (0, 100] (%)");
    require(std::isfinite(t10_max) && t10_max >= 0.0 && t10_max <= 100.0, "family_table.t10_max",
            t10_max, "in [0, 100] (%)");
    require(families >= 1, "family_table.families", double(families), ">= 1");
  }
};

/// A family_set per t10 grid value, built once per material (and min size), then only read.
class family_table {
public:
  /// Builds the grid t10 = step, 2·step, ..., t10_max (⌊A⌋ when t10_max = 0) from a seed.
  family_table(const appearance::incomplete_beta& appearance, double A, const params& p,
               const table_params& tp, std::uint64_t seed)
      : params_(p), table_params_(tp) {
    p.validate();
    tp.validate();
    const double top = tp.t10_max > 0.0 ? tp.t10_max : std::floor(A);
    const auto points = static_cast<std::size_t>(std::floor(top / tp.t10_step + 1e-9));
    require(points >= 1, "family_table.t10_max", top, ">= t10_step");
    for (std::size_t k = 1; k <= points; ++k) {
      const double t10 = double(k) * tp.t10_step;
      random::stream rng(seed, k, 0); // one stream per grid value: sets do not depend on others
      sets_.push_back(generate(t10, appearance.passing(t10), p, tp.families, rng));
    }
  }

  /// A table from family sets read back (io/families_json.hpp); sets in ascending t10 on the grid.
  family_table(const params& p, const table_params& tp, std::vector<family_set> sets)
      : params_(p), table_params_(tp), sets_(std::move(sets)) {
    p.validate();
    tp.validate();
    require(!sets_.empty(), "family_table sets", 0.0, "at least one family set");
  }

  [[nodiscard]] const params& parameters() const noexcept { return params_; }
  [[nodiscard]] const table_params& grid() const noexcept { return table_params_; }
  [[nodiscard]] const std::vector<family_set>& sets() const noexcept { return sets_; }

  /// One family for a breakage of intensity t10 (%), by the table's selection rule, from `rng`.
  struct choice {
    const family_set* set;
    std::size_t family;
  };
  [[nodiscard]] choice select(double t10, random::stream& rng) const noexcept {
    // Fractional grid index; a non-finite t10 (never from the model) takes the first set.
    const double position = std::isfinite(t10) ? t10 / table_params_.t10_step - 1.0 : 0.0;
    const double last = double(sets_.size() - 1);
    double index = std::clamp(std::round(position), 0.0, last);
    if (table_params_.select == selection::stochastic_rounding) {
      const double below = std::clamp(std::floor(position), 0.0, last);
      const double frac = std::clamp(position - below, 0.0, 1.0);
      index = std::min(last, below + (rng.uniform() < frac ? 1.0 : 0.0));
    }
    const auto& set = sets_[static_cast<std::size_t>(index)];
    const auto f = static_cast<std::size_t>(rng.uniform() * double(set.size()));
    return {&set, std::min(f, set.size() - 1)};
  }

private:
  params params_;
  table_params table_params_;
  std::vector<family_set> sets_;
};

} // namespace dembreak::families
