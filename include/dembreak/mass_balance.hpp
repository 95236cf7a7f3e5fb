// Minimum fragment size and the mass balance of a breakage (SPEC §8; das Chagas 2019, IV.3.2, VI).
//
// A family drawn for a parent of mass m_p and size d rarely holds exactly m_p, and fragments
// below the minimum size (relative: families::params::min_relative_size; absolute: `min_size`
// in metres) are not simulated. A policy decides where the difference goes:
// - discard:    it leaves the simulation and is counted as lost (Barrios et al. 2015);
// - to_finest:  extra fragments of the finest allowed size (the dissertation's DWT choice);
// - fines_bank: it is kept in a mass-by-size bank per material (the dissertation's future work).
// Every policy records a ledger entry: parent = fragments + banked + lost, a surplus as negative
// loss. The ledger's totals are compensated sums, exact to rounding over any number of events.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "detail/checks.hpp"
#include "errors.hpp"
#include "families/classes.hpp"

namespace dembreak::mass_balance {

/// Neumaier's compensated summation: the total of many terms, correct to rounding.
class exact_sum {
public:
  void add(double x) noexcept {
    const double t = sum_ + x;
    compensation_ += std::abs(sum_) >= std::abs(x) ? (sum_ - t) + x : (x - t) + sum_;
    sum_ = t;
  }
  [[nodiscard]] double value() const noexcept { return sum_ + compensation_; }
  /// The running sum and its compensation, bit for bit (for a checkpoint), and back.
  [[nodiscard]] std::array<double, 2> parts() const noexcept { return {sum_, compensation_}; }
  static exact_sum from_parts(const std::array<double, 2>& p) noexcept {
    exact_sum s;
    s.sum_ = p[0], s.compensation_ = p[1];
    return s;
  }

private:
  double sum_ = 0.0;
  double compensation_ = 0.0;
};

/// Where the mass of one breakage went (kg).
struct entry {
  double parent = 0.0;
  double fragments = 0.0;
  double banked = 0.0;
  double lost = 0.0; // negative: the fragments hold more than the parent (a surplus)

  /// |parent − fragments − banked − lost| / parent.
  [[nodiscard]] double relative_error() const noexcept {
    return std::abs(parent - fragments - banked - lost) / parent;
  }
};

/// Totals over all breakages.
class ledger {
public:
  void record(const entry& e) noexcept {
    parent_.add(e.parent);
    fragments_.add(e.fragments);
    banked_.add(e.banked);
    lost_.add(e.lost);
    ++events_;
  }
  [[nodiscard]] entry totals() const noexcept {
    return {parent_.value(), fragments_.value(), banked_.value(), lost_.value()};
  }
  [[nodiscard]] std::uint64_t events() const noexcept { return events_; }
  /// The sums of parent, fragments, banked, lost (for a checkpoint), and a ledger from them.
  [[nodiscard]] std::array<exact_sum, 4> sums() const noexcept {
    return {parent_, fragments_, banked_, lost_};
  }
  static ledger from_sums(const std::array<exact_sum, 4>& s, std::uint64_t events) noexcept {
    ledger l;
    l.parent_ = s[0], l.fragments_ = s[1], l.banked_ = s[2], l.lost_ = s[3];
    l.events_ = events;
    return l;
  }

private:
  exact_sum parent_, fragments_, banked_, lost_;
  std::uint64_t events_ = 0;
};

/// The fines bank: mass below the minimum size, per material and absolute size class. Class k holds
/// sizes in [top·r^(k+1), top·r^k) with r the families' ratio; sizes ≥ top go to class 0, and a
/// last class ("pan") holds everything below top·r^classes.
class bank {
public:
  struct params {
    double top_size = 0.1; // m, upper edge of class 0
    int classes = 60;      // number of classes above the pan

    void validate() const {
      require(detail::positive(top_size), "bank.top_size", top_size, "finite and > 0 (m)");
      require(classes >= 1, "bank.classes", classes, ">= 1");
    }
  };

  bank(std::size_t materials, double ratio, const params& p)
      : params_(p), ratio_(ratio), mass_(materials * (std::size_t(p.classes) + 1), 0.0) {
    p.validate();
    require(ratio > 0.0 && ratio < 1.0, "bank ratio", ratio, "in (0, 1)");
  }

  /// Position b of a parent size d on the class grid: a size d·r^i lies in class ⌈i + b⌉ − 1.
  [[nodiscard]] double offset(double d) const noexcept {
    return std::log(params_.top_size / d) / std::log(1.0 / ratio_);
  }
  /// Adds `mass` (kg) of material `m` at the size d·r^i, given b = offset(d).
  void deposit(std::size_t m, double b, double i, double mass) noexcept {
    const double k = std::ceil(i + b) - 1.0;
    const auto last = double(params_.classes);
    const auto index = static_cast<std::size_t>(std::clamp(k, 0.0, last));
    mass_[m * (std::size_t(params_.classes) + 1) + index] += mass;
  }

  [[nodiscard]] const params& parameters() const noexcept { return params_; }
  [[nodiscard]] double ratio() const noexcept { return ratio_; }
  [[nodiscard]] std::size_t materials() const noexcept {
    return mass_.size() / (std::size_t(params_.classes) + 1);
  }
  /// Mass per class of material m, class 0 the coarsest, the last the pan (kg).
  [[nodiscard]] std::span<const double> mass(std::size_t m) const noexcept {
    const std::size_t n = std::size_t(params_.classes) + 1;
    return {mass_.data() + m * n, n};
  }
  /// Upper edge of class k (m); the pan's is top·r^classes.
  [[nodiscard]] double upper_edge(std::size_t k) const noexcept {
    return params_.top_size * std::pow(ratio_, double(k));
  }
  /// Restores masses read back from a file (io/families_json.hpp).
  void restore(std::size_t m, std::span<const double> masses) {
    require(masses.size() == std::size_t(params_.classes) + 1, "bank classes",
            double(masses.size()), "classes + 1 values");
    std::copy(masses.begin(), masses.end(), mass_.begin() + std::ptrdiff_t(m * masses.size()));
  }

private:
  params params_;
  double ratio_;
  std::vector<double> mass_;
};

/// One breakage as the mass balance sees it.
struct breakage {
  double parent_mass;                    // kg
  double parent_size;                    // m
  std::size_t material;                  // index into the model's materials
  const families::classes* classes;      // D_i of the family
  std::span<const std::uint32_t> counts; // c_i of the drawn family
  double min_size = 0.0;                 // m, absolute minimum fragment size
};

/// Appends the fragments at or above the minimum size to `out` (relative sizes D_i) and returns
/// their total mass; the index of the finest kept class is left in `finest` (−1: none).
inline double keep_fragments(const breakage& b, std::vector<double>& out, int& finest) {
  double kept = 0.0;
  finest = -1;
  const auto& size = b.classes->size;
  for (std::size_t i = 0; i < size.size(); ++i) {
    if (size[i] * b.parent_size < b.min_size)
      break; // sizes descend: the rest are below too
    const double mass = b.parent_mass * size[i] * size[i] * size[i];
    for (std::uint32_t c = 0; c < b.counts[i]; ++c) {
      out.push_back(size[i]);
      kept += mass;
    }
    finest = int(i);
  }
  return kept;
}

/// Removes the finest of the fragments appended from `first` on while the surplus of `kept` over
/// the parent's mass exceeds `fraction` of the last one's mass (and rounding, 1e-12 of the
/// parent); returns the new kept mass. A family can weigh more than its parent (SPEC §7 accepts
/// batches, not families, within ±5 %); a policy that fills deficits but keeps surpluses makes
/// mass on average (the SPEC's choice: keep_surplus = true).
inline double trim_surplus(const breakage& b, std::vector<double>& out, std::size_t first,
                           double kept, double fraction) {
  while (out.size() > first) {
    const double d = out.back();
    const double mass = b.parent_mass * d * d * d;
    if (kept - b.parent_mass <= fraction * mass + 1e-12 * b.parent_mass)
      break;
    kept -= mass;
    out.pop_back();
  }
  return kept;
}

/// The missing mass leaves the simulation: counted as lost.
struct discard {
  entry settle(const breakage& b, std::vector<double>& out, bank&) const {
    int finest = 0;
    const double kept = keep_fragments(b, out, finest);
    return {b.parent_mass, kept, 0.0, b.parent_mass - kept};
  }
};

/// The missing mass becomes extra fragments of the finest allowed size, as many as fit in it (it
/// only tops up: the fragments never weigh more than the parent, to rounding); a surplus removes
/// the finest fragments until there is none (unless keep_surplus); the remainder (less than one
/// finest fragment) is counted as lost. A parent with no class at or above the minimum size is
/// itself the finest allowed size: one fragment of D = 1.
struct to_finest {
  bool keep_surplus = false;

  entry settle(const breakage& b, std::vector<double>& out, bank&) const {
    int finest = 0;
    const std::size_t first = out.size();
    double kept = keep_fragments(b, out, finest);
    if (finest < 0) {
      out.push_back(1.0);
      return {b.parent_mass, b.parent_mass, 0.0, 0.0};
    }
    if (!keep_surplus)
      kept = trim_surplus(b, out, first, kept, 0.0);
    const double missing = b.parent_mass - kept;
    if (missing > 0.0) {
      const double size = b.classes->size[std::size_t(finest)];
      const double mass = b.parent_mass * size * size * size;
      // n·mass ≤ missing to rounding (1e-12 of the parent), so that an exact fit is not lost.
      for (double extra = std::floor((missing + 1e-12 * b.parent_mass) / mass); extra > 0.0;
           extra -= 1.0) {
        out.push_back(size);
        kept += mass;
      }
    }
    return {b.parent_mass, kept, 0.0, b.parent_mass - kept};
  }
};

/// The missing mass goes to the fines bank: fragments below the minimum at their own size, the
/// rest spread over the finer classes by the appearance curve. A surplus first removes the finest
/// fragments until there is none (their mass is then missing, and banked); with keep_surplus it
/// is negative loss.
struct fines_bank {
  bool keep_surplus = false;

  entry settle(const breakage& b, std::vector<double>& out, bank& fines) const {
    int finest = 0;
    const std::size_t first = out.size();
    double kept = keep_fragments(b, out, finest);
    if (!keep_surplus)
      kept = trim_surplus(b, out, first, kept, 0.0);
    const double missing = b.parent_mass - kept;
    if (missing <= 0.0)
      return {b.parent_mass, kept, 0.0, missing};

    const double offset = fines.offset(b.parent_size);
    const auto& c = *b.classes;
    double banked = 0.0;
    // Dropped fragments (classes below the absolute minimum), at their own size.
    for (std::size_t i = std::size_t(finest + 1); i < c.size.size() && banked < missing; ++i) {
      const double mass = std::min(missing - banked,
                                   b.counts[i] * b.parent_mass * c.size[i] * c.size[i] * c.size[i]);
      fines.deposit(b.material, offset, double(i + 1), mass);
      banked += mass;
    }
    // The rest by the appearance curve below the smallest class.
    const double rest = missing - banked;
    if (rest > 0.0) {
      const double n = double(c.size.size());
      for (std::size_t j = 0; j < c.fine_tail.size(); ++j) {
        const double mass = rest * c.fine_tail[j];
        fines.deposit(b.material, offset, n + double(j + 1), mass);
        banked += mass;
      }
    }
    return {b.parent_mass, kept, banked, missing - banked};
  }
};

/// One of the three policies above, chosen at run time (for hosts that read it from an input file).
struct selectable {
  enum class policy { discard, to_finest, fines_bank };
  policy choice = policy::fines_bank;
  bool keep_surplus = false; // of to_finest and fines_bank

  entry settle(const breakage& b, std::vector<double>& out, bank& fines) const {
    switch (choice) {
    case policy::discard:
      return discard{}.settle(b, out, fines);
    case policy::to_finest:
      return to_finest{keep_surplus}.settle(b, out, fines);
    case policy::fines_bank:
      break;
    }
    return fines_bank{keep_surplus}.settle(b, out, fines);
  }
};

/// The mass-balance role (SPEC §8). With m a const M&, b a const breakage&, out a
/// std::vector<double>& (relative fragment sizes are appended to it) and fines a bank&:
// clang-format off
// | expression               | type  | meaning                                                 |
// |--------------------------|-------|---------------------------------------------------------|
// | M{}                      | M     | the policy with its defaults (breakage_model's default) |
// | m.settle(b, out, fines)  | entry | appends the fragments, banks or counts the rest; the    |
// |                          |       | entry holds parent = fragments + banked + lost          |
// clang-format on
template <class M>
concept MassBalance = std::copy_constructible<M> && std::default_initializable<M> &&
    requires(const M& m, const breakage& b, std::vector<double>& out, bank& fines) {
  { m.settle(b, out, fines) } -> std::same_as<entry>;
};

static_assert(MassBalance<discard> && MassBalance<to_finest> && MassBalance<fines_bank> &&
              MassBalance<selectable>);

/// The policy named `name` ("discard", "to_finest" or "fines_bank").
inline selectable::policy policy_named(std::string_view name) {
  if (name == "discard")
    return selectable::policy::discard;
  if (name == "to_finest")
    return selectable::policy::to_finest;
  if (name == "fines_bank")
    return selectable::policy::fines_bank;
  throw invalid_parameter("mass_balance = '" + std::string(name) +
                          "' (valid: discard, to_finest, fines_bank)");
}

} // namespace dembreak::mass_balance
