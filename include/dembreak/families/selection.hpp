// How a family table picks the family set for a t10 between its grid values (SPEC §7), as a
// policy: nearest, stochastic_rounding, or selectable_selection, either chosen at run time by
// name. A SelectionPolicy s, with position a double (the fractional grid index t10/step − 1,
// finite), last a double (the index of the last set) and rng a random::stream&:
//
// clang-format off
// | expression                   | type                | meaning                               |
// |------------------------------|---------------------|---------------------------------------|
// | s.id()                       | families::selection | the policy, as table files name it    |
// | s.index(position, last, rng) | double              | the set's index, an integer in        |
// |                              |                     | [0, last]; may draw from rng          |
// clang-format on
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <string>
#include <string_view>

#include "../errors.hpp"
#include "../random.hpp"

namespace dembreak::families {

/// The selection policies by value (table_params::select, family-table files).
enum class selection { nearest, stochastic_rounding };

/// The name of a selection in family-table files: "nearest" or "stochastic".
[[nodiscard]] constexpr const char* selection_name(selection s) noexcept {
  return s == selection::nearest ? "nearest" : "stochastic";
}

/// The selection of a name, "nearest" or "stochastic" (also "stochastic_rounding");
/// invalid_parameter listing them otherwise.
[[nodiscard]] inline selection selection_named(std::string_view name) {
  if (name == "nearest")
    return selection::nearest;
  if (name == "stochastic" || name == "stochastic_rounding")
    return selection::stochastic_rounding;
  throw invalid_parameter("family_table.selection = '" + std::string(name) +
                          "' (valid: nearest, stochastic, stochastic_rounding)");
}

template <class S>
concept SelectionPolicy = std::copy_constructible<S> &&
    requires(const S& s, double position, double last, random::stream& rng) {
  { s.id() } -> std::same_as<selection>;
  { s.index(position, last, rng) } -> std::same_as<double>;
};

/// The grid value nearest t10 (clamped to the grid); draws nothing.
struct nearest {
  [[nodiscard]] static constexpr selection id() noexcept { return selection::nearest; }
  [[nodiscard]] double index(double position, double last, random::stream&) const noexcept {
    return std::clamp(std::round(position), 0.0, last);
  }
};

/// One of the two neighbouring grid values, the upper with probability of the fractional
/// part, so the mean grid t10 is t10 itself inside the grid; one uniform draw.
struct stochastic_rounding {
  [[nodiscard]] static constexpr selection id() noexcept { return selection::stochastic_rounding; }
  [[nodiscard]] double index(double position, double last, random::stream& rng) const noexcept {
    const double below = std::clamp(std::floor(position), 0.0, last);
    const double frac = std::clamp(position - below, 0.0, 1.0);
    return std::min(last, below + (rng.uniform() < frac ? 1.0 : 0.0));
  }
};

/// nearest or stochastic_rounding, chosen at run time.
struct selectable_selection {
  selection choice = selection::nearest;

  constexpr selectable_selection() = default;
  constexpr selectable_selection(selection s) : choice(s) {} // NOLINT(google-explicit-constructor)

  [[nodiscard]] static selectable_selection named(std::string_view name) {
    return selection_named(name);
  }
  [[nodiscard]] constexpr selection id() const noexcept { return choice; }
  [[nodiscard]] double index(double position, double last, random::stream& rng) const noexcept {
    if (choice == selection::stochastic_rounding)
      return stochastic_rounding{}.index(position, last, rng);
    return nearest{}.index(position, last, rng);
  }
};

static_assert(SelectionPolicy<nearest> && SelectionPolicy<stochastic_rounding> &&
              SelectionPolicy<selectable_selection>);

} // namespace dembreak::families
