// Parameters of the fragment families and the rule that accepts them (SPEC §7, §8).
#pragma once

#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>

#include "../errors.hpp"

namespace dembreak::families {

/// How the families of one t10 are accepted and drawn at breakage (SPEC §7).
enum class rule {
  batch, // SPEC §7: batches of batch_size within ±batch_tolerance of batch_size·Σw_i; a family
         // is drawn uniformly
  weighted, // each family alone within ±batch_tolerance of Σw_i (at least ± one finest fragment;
            // up to its parent's mass if its largest fragment alone fills half the window:
            // within_family_window); drawn with maximum-entropy weights that make the class
            // means μ_i exact (max_entropy_weights)
  capped, // as weighted, with every family's window capped at its parent's mass (Σ c_i D_i³ ≤ 1,
          // within_family_window): no family weighs more than its parent
};

[[nodiscard]] constexpr const char* rule_name(rule r) noexcept {
  switch (r) {
  case rule::weighted:
    return "weighted";
  case rule::capped:
    return "capped";
  case rule::batch:
    break;
  }
  return "batch";
}

/// True for the rules whose families are drawn by weight (weighted, capped).
[[nodiscard]] constexpr bool drawn_by_weight(rule r) noexcept {
  return r != rule::batch;
}

/// The rule of a name, "batch", "weighted" or "capped"; invalid_parameter otherwise.
[[nodiscard]] inline rule rule_named(std::string_view name) {
  for (const rule r : {rule::batch, rule::weighted, rule::capped})
    if (name == rule_name(r))
      return r;
  throw invalid_parameter("families.rule = '" + std::string(name) +
                          "' (valid: batch, weighted, capped)");
}

struct params {
  double ratio = 0.84089641525371454; // -, r = 2^(−1/4): D_i = r^i (Table III.1 uses 0.8)
  int classes = 10;                   // -, n_c, number of size classes
  double min_relative_size = 0.0;     // -, classes with D_i below this fraction are fines (§8)
  int batch_size = 10;                // families drawn per batch (rule::batch only)
  double batch_tolerance = 0.05; // -, a batch (weighted, capped: a family) is kept within ±this
                                 // of its theoretical mass
  int max_batches = 10000;       // rejected batches per t10 (weighted, capped: rejected
                                 // families in a row) before a convergence_error
  families::rule rule = families::rule::capped; // docs/families.md: the measured choice
  double weight_tolerance = 1e-10; // -, weighted, capped: |Σ_f w_f c_fi − μ_i| ≤ this·μ_i
  int weight_iterations = 100;     // weighted, capped: Newton iterations per solve
  std::size_t max_families = 1u << 16;  // weighted, capped: a set whose weights do not converge is
                                        // doubled up to this many families, then convergence_error
  double min_effective_fraction = 0.25; // -, weighted, capped: the set is also doubled (up to
                                        // max_families) while its effective number of families
                                        // 1/Σw_f² is below this fraction of the count asked for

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
    require(rule == families::rule::batch || rule == families::rule::weighted ||
                rule == families::rule::capped,
            "families.rule", double(static_cast<int>(rule)),
            "rule::batch (0), rule::weighted (1) or rule::capped (2)");
    require(std::isfinite(weight_tolerance) && weight_tolerance > 0.0 && weight_tolerance < 1.0,
            "families.weight_tolerance", weight_tolerance, "in (0, 1)");
    require(weight_iterations >= 1, "families.weight_iterations", weight_iterations, ">= 1");
    require(max_families >= 1, "families.max_families", double(max_families), ">= 1");
    require(std::isfinite(min_effective_fraction) && min_effective_fraction >= 0.0 &&
                min_effective_fraction <= 1.0,
            "families.min_effective_fraction", min_effective_fraction, "in [0, 1]");
  }

  /// Number of classes kept: those with D_i ≥ min_relative_size (to rounding: r^8 = 0.25).
  [[nodiscard]] int kept_classes() const {
    int n = 0;
    while (n < classes && std::pow(ratio, n + 1) >= min_relative_size * (1.0 - 1e-12))
      ++n;
    return n;
  }
};

} // namespace dembreak::families
