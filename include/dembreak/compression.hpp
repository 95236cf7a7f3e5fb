// Breakage under continuous compression (SPEC §10; das Chagas 2019, III.2.5, eqs. III.8–III.10).
//
// While a particle touches two or more bodies, each step of each of its contacts adds
// dE_comp = F_n·max(0, δ_i(t) − δ_i(t − dt)) to its E_comp, δ_i its share of the overlap. A
// trigger policy decides when a particle whose E_comp reached its capacity Ef·m_p breaks and with
// which E_ef (the energy t10 is computed from).
//
// The CompressionTrigger concept, with t a const T, e the particle's E_comp before this step (J),
// w this step's work (J, ≥ 0) and c its capacity Ef·m_p (J):
//
// clang-format off
// | expression          | type     | meaning                                                      |
// |---------------------|----------|--------------------------------------------------------------|
// | t.step(e, w, c)     | decision | at a step with ≥ 2 contacts: the new E_comp; break, and E_ef  |
// | t.unloaded(e, c)    | decision | the particle is back to ≤ 1 contact: break now, and E_ef      |
// clang-format on
#pragma once

#include <algorithm>
#include <array>
#include <string>
#include <string_view>

#include "errors.hpp"

namespace dembreak::compression {

/// What a trigger decides for one particle.
struct decision {
  double compression_energy; // J, E_comp after the step
  bool breaks;               // queue the particle for breakage now
  double e_ef;               // J, the energy its t10 is computed from (when breaks)
};

template <class T>
concept CompressionTrigger = requires(const T& t, double e, double w, double c) {
  { t.step(e, w, c) } -> std::same_as<decision>;
  { t.unloaded(e, c) } -> std::same_as<decision>;
};

/// SPEC §10, das Chagas's rule: breaks at the step E_comp reaches Ef·m_p, E_ef = that E_comp.
struct threshold {
  [[nodiscard]] decision step(double e, double w, double capacity) const noexcept {
    const double next = e + w;
    return {next, next >= capacity, next};
  }
  [[nodiscard]] decision unloaded(double, double) const noexcept { return {0.0, false, 0.0}; }
};

/// Breaks when the loading stroke is over — the first step with E_comp past Ef·m_p in which it
/// no longer grows, or the particle back to ≤ 1 contact — with E_ef = the stroke's whole E_comp:
/// the energy absorbed in the stressing event, as a drop-weight test measures it (Tavares 1999).
struct end_of_loading {
  [[nodiscard]] decision step(double e, double w, double capacity) const noexcept {
    if (e >= capacity && !(w > 0.0))
      return {e, true, e};
    return {e + w, false, 0.0};
  }
  [[nodiscard]] decision unloaded(double e, double capacity) const noexcept {
    return {0.0, e >= capacity, e};
  }
};

/// The trigger chosen at run time by name (model_options::compression_trigger).
struct selectable {
  enum class trigger { threshold, end_of_loading };
  static constexpr std::array<std::string_view, 2> names{"threshold", "end_of_loading"};

  trigger choice = trigger::threshold;

  [[nodiscard]] decision step(double e, double w, double capacity) const noexcept {
    return choice == trigger::threshold ? threshold{}.step(e, w, capacity)
                                        : end_of_loading{}.step(e, w, capacity);
  }
  [[nodiscard]] decision unloaded(double e, double capacity) const noexcept {
    return choice == trigger::threshold ? threshold{}.unloaded(e, capacity)
                                        : end_of_loading{}.unloaded(e, capacity);
  }
};

using trigger = selectable::trigger;

/// The trigger of a name: "threshold" or "end_of_loading".
[[nodiscard]] inline trigger trigger_named(std::string_view name) {
  for (std::size_t k = 0; k < selectable::names.size(); ++k)
    if (name == selectable::names[k])
      return static_cast<trigger>(k);
  throw invalid_parameter("compression_trigger = '" + std::string(name) +
                          "' is invalid: must be one of threshold, end_of_loading");
}

[[nodiscard]] inline std::string_view name_of(trigger t) {
  return selectable::names[static_cast<std::size_t>(t)];
}

static_assert(CompressionTrigger<threshold> && CompressionTrigger<end_of_loading> &&
              CompressionTrigger<selectable>);

/// Particle i's share of a contact overlap: δ_i = δ·k_j/(k_i + k_j) against a particle j
/// (the Hertz compliance split, half for equal materials); the whole overlap against geometry.
[[nodiscard]] inline double overlap_share(double k_i, double k_j, bool against_geometry) {
  return against_geometry ? 1.0 : k_j / (k_i + k_j);
}

/// dE_comp = F_n·max(0, Δδ_i) (J): only loading adds energy (eq. III.9).
[[nodiscard]] inline double work(double normal_force, double share_change) {
  return normal_force * std::max(0.0, share_change);
}

} // namespace dembreak::compression
