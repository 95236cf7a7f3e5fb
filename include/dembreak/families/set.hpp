// The families of one t10 and how one is drawn (SPEC §7): uniformly, or by weight.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "../errors.hpp"
#include "classes.hpp"

namespace dembreak::families {

/// The families of one t10: counts stored row by row (family f, class i at f·n_c + i), and for
/// rule::weighted each family's probability of being drawn.
class family_set {
public:
  /// `weights` empty: every family is drawn with probability 1/size(); else one weight ≥ 0 per
  /// family, drawn with probability w_f/Σw (kept as given, so a set written and read back draws
  /// the same families bit for bit).
  family_set(double t10, classes c, std::vector<std::uint32_t> counts,
             std::vector<double> weights = {})
      : t10_(t10), classes_(std::move(c)), counts_(std::move(counts)),
        weights_(std::move(weights)) {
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
    if (weights_.empty())
      return;
    require(weights_.size() == mass_loss_.size(), "family_set weights", double(weights_.size()),
            "one per family (" + std::to_string(mass_loss_.size()) + ")");
    require(weights_.size() <= UINT32_MAX, "family_set weights", double(weights_.size()),
            "at most 2^32 − 1 weighted families");
    cumulative_.resize(weights_.size());
    double total = 0.0;
    for (std::size_t f = 0; f < weights_.size(); ++f) {
      require(std::isfinite(weights_[f]) && weights_[f] >= 0.0, "family_set weight", weights_[f],
              "finite and >= 0");
      cumulative_[f] = (total += weights_[f]);
    }
    require(std::isfinite(total) && total > 0.0, "family_set weights' sum", total,
            "finite and > 0");
    // guide_[k]: the first f with cumulative_[f] > (k/size)·total, the bound lowered by 1e-12
    // relative so that it never exceeds u·total for any u with ⌊u·n⌋ = k, whatever the rounding.
    const std::size_t families = weights_.size();
    guide_.resize(families);
    for (std::size_t k = 0, f = 0; k < families; ++k) {
      const double bound = double(k) / double(families) * total * (1.0 - 1e-12);
      while (f + 1 < families && cumulative_[f] <= bound)
        ++f;
      guide_[k] = static_cast<std::uint32_t>(f);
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
  /// True if families are drawn by weight (rule::weighted), false if uniformly.
  [[nodiscard]] bool weighted() const noexcept { return !weights_.empty(); }
  /// Probability that family f is drawn.
  [[nodiscard]] double weight(std::size_t f) const noexcept {
    return weights_.empty() ? 1.0 / double(size()) : weights_[f] / cumulative_.back();
  }
  /// The weights as given (empty when families are drawn uniformly).
  [[nodiscard]] const std::vector<double>& weights() const noexcept { return weights_; }

  /// The family for a uniform number u in [0, 1): ⌊u·size⌋, or by inversion of the cumulative
  /// weights, the first f with Σ_{g ≤ f} w_g > u·Σw (what a binary search would give), found from
  /// a guide table (Chen & Asau's cutpoints: start at the first f past (k/size)·Σw, k = ⌊u·size⌋,
  /// and step on; about two comparisons on average, so a draw costs two loads, not log₂ size).
  [[nodiscard]] std::size_t draw(double u) const noexcept {
    const std::size_t n = size();
    const auto k = std::min(static_cast<std::size_t>(u * double(n)), n - 1);
    if (cumulative_.empty())
      return k;
    const double x = u * cumulative_.back();
    std::size_t f = guide_[k];
    while (f + 1 < n && cumulative_[f] <= x)
      ++f;
    return f;
  }

private:
  static double cube(double x) { return x * x * x; }

  double t10_;
  families::classes classes_;
  std::vector<std::uint32_t> counts_;
  std::vector<double> mass_loss_;
  std::vector<double> weights_;      // as given, empty for uniform draws
  std::vector<double> cumulative_;   // Σ_{g ≤ f} w_g
  std::vector<std::uint32_t> guide_; // see draw()
};

} // namespace dembreak::families
