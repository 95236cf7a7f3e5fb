// The size classes of a family: D_i = r^i and the theoretical mass fractions w_i (SPEC §7).
#pragma once

#include <cmath>
#include <utility>
#include <vector>

#include "../appearance/concept.hpp"
#include "params.hpp"

namespace dembreak::families {

/// The size classes of a family: D_i and the theoretical mass fractions at one t10.
struct classes {
  static constexpr int tail_classes = 40; // fine classes below the kept ones, for the fines bank

  std::vector<double> size;      // D_i, relative to the parent diameter, descending
  std::vector<double> retained;  // w_i, mass fraction of class i
  double fines;                  // mass fraction below the smallest kept class
  std::vector<double> fine_tail; // share of the fines in each further class D_{n+j} (j = 1..40),
                                 // the last entry also holding everything below D_{n+40}

  template <appearance::PassingCurve Passing> classes(const Passing& passing, const params& p) {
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

} // namespace dembreak::families
