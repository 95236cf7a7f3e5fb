// The family rule as a policy (SPEC §7): how the families of one t10 are accepted and drawn.
//
// batch_rule is SPEC §7 (batch.hpp), weighted_rule the maximum-entropy alternative and
// capped_rule the same with every family at most its parent's mass (weighted.hpp),
// selectable_rule any of them chosen at run time by name (as mass_balance::selectable is). A
// FamilyRule r, with t10 a double (%), passing a PassingCurve, p a const params&, count a
// std::size_t and rng a random::stream&:
//
// clang-format off
// | expression                              | type           | meaning                            |
// |-----------------------------------------|----------------|------------------------------------|
// | r.id()                                  | families::rule | the rule, as family-table files    |
// |                                         |                | name it (rule_name)                |
// | r.generate(t10, passing, p, count, rng) | family_set     | at least `count` families of t10   |
// |                                         |                | by this rule (p.rule not read)     |
// clang-format on
#pragma once

#include <concepts>
#include <cstddef>
#include <string_view>

#include "../appearance/concept.hpp"
#include "../random.hpp"
#include "batch.hpp"
#include "classes.hpp"
#include "params.hpp"
#include "set.hpp"
#include "weighted.hpp"

namespace dembreak::families {

namespace detail {
/// The least PassingCurve, to check FamilyRule with: P(x) = 100·x on (0, 1].
struct passing_archetype {
  double operator()(double x) const { return x >= 1.0 ? 100.0 : 100.0 * x; }
};
} // namespace detail

template <class R>
concept FamilyRule = std::copy_constructible<R> &&
    requires(const R& r, double t10, const detail::passing_archetype& passing, const params& p,
             std::size_t count, random::stream& rng) {
  { r.id() } -> std::same_as<families::rule>;
  { r.generate(t10, passing, p, count, rng) } -> std::same_as<family_set>;
};

/// The rule `Id` fixed at compile time: batch_rule is SPEC §7 (batches of params::batch_size
/// within ±batch_tolerance, uniform draws), weighted_rule single families in a mass window
/// drawn with maximum-entropy weights, capped_rule the same with the window capped at the
/// parent's mass (weighted.hpp).
template <families::rule Id> struct fixed_rule {
  [[nodiscard]] static constexpr families::rule id() noexcept { return Id; }
  template <appearance::PassingCurve Passing>
  [[nodiscard]] family_set generate(double t10, const Passing& passing, const params& p,
                                    std::size_t count, random::stream& rng) const {
    p.validate();
    if constexpr (Id == rule::weighted || Id == rule::capped)
      return weighted_families(t10, classes(passing, p), p, count, rng, Id == rule::capped);
    else
      return batch_families(t10, classes(passing, p), p, count, rng);
  }
};
using batch_rule = fixed_rule<rule::batch>;
using weighted_rule = fixed_rule<rule::weighted>;
using capped_rule = fixed_rule<rule::capped>;

/// batch_rule, weighted_rule or capped_rule, chosen at run time (params::rule, or a name).
struct selectable_rule {
  families::rule choice = rule::batch;

  constexpr selectable_rule() = default;
  constexpr selectable_rule(families::rule r) : choice(r) {} // NOLINT(google-explicit-constructor)

  /// The rule of a name, "batch", "weighted" or "capped"; invalid_parameter listing them
  /// otherwise.
  [[nodiscard]] static selectable_rule named(std::string_view name) { return rule_named(name); }

  [[nodiscard]] constexpr families::rule id() const noexcept { return choice; }
  template <appearance::PassingCurve Passing>
  [[nodiscard]] family_set generate(double t10, const Passing& passing, const params& p,
                                    std::size_t count, random::stream& rng) const {
    switch (choice) {
    case rule::weighted:
      return weighted_rule{}.generate(t10, passing, p, count, rng);
    case rule::capped:
      return capped_rule{}.generate(t10, passing, p, count, rng);
    case rule::batch:
      break;
    }
    return batch_rule{}.generate(t10, passing, p, count, rng);
  }
};

static_assert(FamilyRule<batch_rule> && FamilyRule<weighted_rule> && FamilyRule<capped_rule> &&
              FamilyRule<selectable_rule>);

/// Draws `count` families for one t10 (SPEC §7) from `rng` by the rule p.rule (selectable_rule):
/// rule::batch the SPEC's batches, rule::weighted and rule::capped single families with weights;
/// a weighted set may hold more than `count` families (weighted_families).
template <appearance::PassingCurve Passing>
[[nodiscard]] family_set generate(double t10, const Passing& passing, const params& p,
                                  std::size_t count, random::stream& rng) {
  return selectable_rule{p.rule}.generate(t10, passing, p, count, rng);
}

} // namespace dembreak::families
