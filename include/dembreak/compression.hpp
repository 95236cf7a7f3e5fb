// Breakage under continuous compression (SPEC §10; das Chagas 2019, III.2.5, eqs. III.8–III.10).
//
// While a particle touches two or more bodies, each step of each of its contacts adds
// dE_comp = F_n·max(0, δ_i(t) − δ_i(t − dt)) to its E_comp, δ_i its share of the overlap. A
// trigger policy decides when a particle whose E_comp reached its capacity Ef·m_p breaks and with
// which E_ef (the energy t10 is computed from).
//
// A stressing event (docs/stressing_events.md) is one loading of a particle between bodies. Its
// energy is what the particle absorbs in it: the work done on it so far, E_comp, and — when the
// loaders are free bodies still approaching — their kinetic energy of approach, K = Σ ½ m_j v_n,j²
// over its loading contacts with free bodies (bodies in prescribed motion bring none: they are
// displacement-driven, and what they deliver is absorbed as it comes). An energy-limited loader
// (a drop weight, a mill ball) gives up K as well once the particle breaks; a displacement-driven
// one (a platen, a jaw, a piston) has given what the particle absorbed.
//
// The CompressionTrigger concept, with t a const T, e the particle's E_comp before this step (J),
// w this step's work (J, ≥ 0), k the kinetic energy of approach of its free loaders this step (J,
// ≥ 0) and c its capacity Ef·m_p (J):
//
// clang-format off
// | expression          | type     | meaning                                                      |
// |---------------------|----------|--------------------------------------------------------------|
// | t.step(e, w, k, c)  | decision | at a step with ≥ 2 contacts: the new E_comp; break, and E_ef  |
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
concept CompressionTrigger = requires(const T& t, double e, double w, double k, double c) {
  { t.step(e, w, k, c) } -> std::same_as<decision>;
  { t.unloaded(e, c) } -> std::same_as<decision>;
};

/// The default: breaks at the step E_comp reaches Ef·m_p, with E_ef = the stressing event's
/// energy E_comp + K. Under displacement-driven loading K ≈ 0 and this is SPEC §10's threshold;
/// under an energy-limited loader E_ef is the loader's whole energy, as a drop-weight test's t10
/// (III.6) is measured against the input energy. The fragments carry K as a credit
/// (particle_state::credit): the energy the loaders still give them is the event's, counted once.
struct stressing_event {
  [[nodiscard]] decision step(double e, double w, double k, double capacity) const noexcept {
    const double next = e + w;
    return {next, next >= capacity, next + k};
  }
  [[nodiscard]] decision unloaded(double, double) const noexcept { return {0.0, false, 0.0}; }
};

/// SPEC §10, das Chagas's rule (and her EDEM API's): breaks at the step E_comp reaches Ef·m_p,
/// E_ef = that E_comp.
struct threshold {
  [[nodiscard]] decision step(double e, double w, double, double capacity) const noexcept {
    const double next = e + w;
    return {next, next >= capacity, next};
  }
  [[nodiscard]] decision unloaded(double, double) const noexcept { return {0.0, false, 0.0}; }
};

/// Breaks when the loading stroke is over — the first step with E_comp past Ef·m_p in which it
/// no longer grows, or the particle back to ≤ 1 contact — with E_ef = the stroke's whole E_comp:
/// the energy absorbed in the stressing event, as a drop-weight test measures it (Tavares 1999).
struct end_of_loading {
  [[nodiscard]] decision step(double e, double w, double, double capacity) const noexcept {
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
  enum class trigger { stressing_event, threshold, end_of_loading };
  static constexpr std::array<std::string_view, 3> names{"stressing_event", "threshold",
                                                         "end_of_loading"};

  trigger choice = trigger::stressing_event;

  [[nodiscard]] decision step(double e, double w, double k, double capacity) const noexcept {
    switch (choice) {
    case trigger::threshold:
      return threshold{}.step(e, w, k, capacity);
    case trigger::end_of_loading:
      return end_of_loading{}.step(e, w, k, capacity);
    default:
      return stressing_event{}.step(e, w, k, capacity);
    }
  }
  [[nodiscard]] decision unloaded(double e, double capacity) const noexcept {
    return choice == trigger::end_of_loading ? end_of_loading{}.unloaded(e, capacity)
                                             : decision{0.0, false, 0.0};
  }
};

using trigger = selectable::trigger;

/// The trigger of a name: "stressing_event", "threshold" or "end_of_loading".
[[nodiscard]] inline trigger trigger_named(std::string_view name) {
  for (std::size_t k = 0; k < selectable::names.size(); ++k)
    if (name == selectable::names[k])
      return static_cast<trigger>(k);
  throw invalid_parameter(
      "compression_trigger = '" + std::string(name) +
      "' is invalid: must be one of stressing_event, threshold, end_of_loading");
}

[[nodiscard]] inline std::string_view name_of(trigger t) {
  return selectable::names[static_cast<std::size_t>(t)];
}

static_assert(CompressionTrigger<stressing_event> && CompressionTrigger<threshold> &&
              CompressionTrigger<end_of_loading> && CompressionTrigger<selectable>);

/// Particle i's share of a contact overlap: δ_i = δ·k_j/(k_i + k_j) against a particle j
/// (the Hertz compliance split, half for equal materials); the whole overlap against geometry.
[[nodiscard]] inline double overlap_share(double k_i, double k_j, bool against_geometry) {
  return against_geometry ? 1.0 : k_j / (k_i + k_j);
}

/// dE_comp = F_n·max(0, Δδ_i) (J): only loading adds energy (eq. III.9).
[[nodiscard]] inline double work(double normal_force, double share_change) {
  return normal_force * std::max(0.0, share_change);
}

/// A loader's kinetic energy of approach, ½ m_j v_n² (J) while it closes in (v_n < 0, v_n the
/// normal relative velocity, negative when approaching), for a free body of mass m_j; 0 for a
/// body in prescribed motion (give m_j = 0) and for a contact that does not compress (share 0).
[[nodiscard]] inline double approach_energy(double loader_mass, double normal_velocity,
                                            double share) {
  const double v = std::min(normal_velocity, 0.0);
  return share > 0.0 ? 0.5 * loader_mass * v * v : 0.0;
}

} // namespace dembreak::compression
