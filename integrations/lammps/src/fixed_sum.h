// Order-independent sums of per-contact contributions (README "Order-independent sums"): each
// contribution x is converted once to an integer count q of 2^−K (truncated towards zero, so −x
// gives exactly −q) and the q are summed as 64-bit integers, whose addition is associative: a
// sum is the same whatever the order of its terms (the atom order, the neighbour list, the
// decomposition into ranks). Each sum is converted back once, correctly rounded. A term and a
// sum must stay below 2^(62−K) and 2^(63−K) in magnitude; the callers report a term beyond it
// (in_range) or a sum that would leave it (add) as an error naming it.
//
// 64-bit integers rather than 128: a 128-bit sum costs a double → __int128 conversion in software
// (or a two-part exact split) and twice the memory per sum, which measured 3–12 times the time of
// the double sums it replaces in a micro-benchmark of the sums alone; the 64-bit sum about the
// same as the double sum.
#pragma once

#include <cmath>
#include <cstdint>

namespace dembreak_lammps {

/// A fixed-point sum: an integer count of fixed_point<K>::resolution.
using fixed = std::int64_t;

template <int K> struct fixed_point {
  static_assert(K > 0 && K < 62);
  /// 2^n, exact (a constant expression).
  static constexpr double power(int n) {
    double p = 1.0;
    for (; n > 0; --n)
      p *= 2.0;
    for (; n < 0; ++n)
      p *= 0.5;
    return p;
  }
  static constexpr double resolution = power(-K); // the unit of q
  static constexpr double limit = power(62 - K);  // a term's magnitude stays below it

  /// Whether x converts (false for NaN and ±∞).
  [[nodiscard]] static bool in_range(double x) { return std::abs(x) < limit; }
  /// q = x · 2^K truncated towards zero, for in_range(x).
  [[nodiscard]] static fixed from(double x) { return static_cast<fixed>(x * power(K)); }
  /// sum += q; false, the sum being lost, if the sum would leave the 64-bit range.
  [[nodiscard]] static bool add(fixed& sum, fixed q) {
    return !__builtin_add_overflow(sum, q, &sum);
  }
  /// q · 2^−K, correctly rounded.
  [[nodiscard]] static double to(fixed q) { return static_cast<double>(q) * resolution; }
};

/// Forces and torque levers n × F (N): resolution 3.6e-12 N, terms below 1.7e7 N.
using force_sum = fixed_point<38>;
/// Compression works of one step (J, SPEC §10): resolution 2.2e-16 J, terms below 1024 J.
using work_sum = fixed_point<52>;

} // namespace dembreak_lammps
