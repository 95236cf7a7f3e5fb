// Breakage under continuous compression (SPEC §10; das Chagas 2019, III.2.5, eqs. III.8–III.10).
//
// While a particle touches two or more bodies, each step of each of its contacts adds
// dE_comp = F_n·max(0, δ_i(t) − δ_i(t − dt)) to its E_comp, δ_i its share of the overlap. A
// trigger policy decides when a particle whose E_comp reached its capacity Ef·m_p breaks and with
// which E_ef (the energy t10 is computed from).
//
// A stressing event (docs/stressing_events.md) is one loading of a particle between bodies. Its
// energy is what the particle absorbs in it: the work done on it so far, E_comp, and the kinetic
// energy K its free loaders still bring (struct approach): an energy-limited loader (a drop
// weight, a mill ball) gives up K as well once the particle breaks; bodies in prescribed motion (a
// platen, a jaw, a piston) are displacement-driven and bring none: what they deliver is absorbed
// as it comes.
//
// The CompressionTrigger concept, with t a const T, e the particle's E_comp before this step (J),
// w this step's work (J, ≥ 0) and c its capacity Ef·m_p (J). Whether it breaks depends on E_comp
// alone; the kinetic energy K its free loaders still bring enters E_ef when the decision says so
// (decision::adds_approach), so a host computes K only for the particles that break:
//
// clang-format off
// | expression          | type     | meaning                                                      |
// |---------------------|----------|--------------------------------------------------------------|
// | t.step(e, w, c)     | decision | at a step with ≥ 2 contacts: the new E_comp; break, and E_ef  |
// | t.unloaded(e, c)    | decision | the stroke is over (stroke_end): break now, and E_ef          |
// clang-format on
//
// When a loading stroke ends (model_options::stroke_end, docs/stressing_events.md):
//
// clang-format off
// | stroke_end          | the stroke ends when                               | at its end, unbroken        |
// |---------------------|----------------------------------------------------|-----------------------------|
// | unloading (default) | ≤ 1 contact, or its net strain energy U, the signed | damaged as by an impact     |
// |                     | work Σ F_n·Δδ_i of the stroke clamped at ≥ 0, falls | with x = E_comp/(Ef·m_p)    |
// |                     | below stroke_unload_fraction of the stroke's peak U | (SPEC §4); E_comp, U reset  |
// | contacts            | the particle is back to ≤ 1 contact (SPEC §10)      | E_comp resets, no damage    |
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
  double compression_energy;  // J, E_comp after the step
  bool breaks;                // queue the particle for breakage now
  double e_ef;                // J, the energy its t10 is computed from (when breaks), without K
  bool adds_approach = false; // E_ef is e_ef + K, K the loaders' kinetic energy (struct approach)
};

template <class T>
concept CompressionTrigger = requires(const T& t, double e, double w, double c) {
  { t.step(e, w, c) } -> std::same_as<decision>;
  { t.unloaded(e, c) } -> std::same_as<decision>;
};

/// The default: breaks at the step E_comp reaches Ef·m_p, with E_ef = the stressing event's
/// energy E_comp + K. Under displacement-driven loading K ≈ 0 and this is SPEC §10's threshold;
/// under an energy-limited loader E_ef is the loader's whole energy, as a drop-weight test's t10
/// (III.6) is measured against the input energy. Each fragment carries K as a credit
/// (particle_state::credit), added to its capacity for its first loading stroke: the energy the
/// loaders still give the fragments is the event's, already in its product.
struct stressing_event {
  [[nodiscard]] decision step(double e, double w, double capacity) const noexcept {
    const double next = e + w;
    return {next, next >= capacity, next, true};
  }
  [[nodiscard]] decision unloaded(double, double) const noexcept { return {0.0, false, 0.0}; }
};

/// SPEC §10, das Chagas's rule (and her EDEM API's): breaks at the step E_comp reaches Ef·m_p,
/// E_ef = that E_comp.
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
  enum class trigger { stressing_event, threshold, end_of_loading };
  static constexpr std::array<std::string_view, 3> names{"stressing_event", "threshold",
                                                         "end_of_loading"};

  trigger choice = trigger::stressing_event;

  [[nodiscard]] decision step(double e, double w, double capacity) const noexcept {
    switch (choice) {
    case trigger::threshold:
      return threshold{}.step(e, w, capacity);
    case trigger::end_of_loading:
      return end_of_loading{}.step(e, w, capacity);
    default:
      return stressing_event{}.step(e, w, capacity);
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

/// When a loading stroke ends (the table above).
enum class stroke_end { contacts, unloading };
inline constexpr std::array<std::string_view, 2> stroke_end_names{"contacts", "unloading"};

/// The stroke end of a name: "contacts" or "unloading".
[[nodiscard]] inline stroke_end stroke_end_named(std::string_view name) {
  for (std::size_t k = 0; k < stroke_end_names.size(); ++k)
    if (name == stroke_end_names[k])
      return static_cast<stroke_end>(k);
  throw invalid_parameter("stroke_end = '" + std::string(name) +
                          "' is invalid: must be one of contacts, unloading");
}

/// A stroke's net strain energy U (J) after a step of signed work `net` (J): clamped at ≥ 0.
[[nodiscard]] inline double strain_energy(double u, double net) noexcept {
  return std::max(u + net, 0.0);
}

/// Whether a stroke of peak net strain energy `peak` (J) is over at U = u: u < fraction·peak.
[[nodiscard]] inline bool unloaded(double u, double peak, double fraction) noexcept {
  return u < fraction * peak;
}

/// Particle i's share of a contact overlap: δ_i = δ·k_j/(k_i + k_j) against a particle j
/// (the Hertz compliance split, half for equal materials); the whole overlap against geometry.
[[nodiscard]] inline double overlap_share(double k_i, double k_j, bool against_geometry) {
  return against_geometry ? 1.0 : k_j / (k_i + k_j);
}

/// dE_comp = F_n·max(0, Δδ_i) (J): only loading adds energy (eq. III.9).
[[nodiscard]] inline double work(double normal_force, double share_change) {
  return normal_force * std::max(0.0, share_change);
}

/// The signed work F_n·Δδ_i (J) of a contact in one step: loading adds, unloading takes back
/// (the stroke's net strain energy U, stroke_end unloading).
[[nodiscard]] inline double net_work(double normal_force, double share_change) {
  return normal_force * share_change;
}

/// K, the kinetic energy a particle's free loaders still bring (J), from its loading contacts of
/// one step. Each contact that compresses it (share > 0) closes at a = max(0, −v_n) (m/s, v_n the
/// normal relative velocity, negative when approaching). A free loader j (mass m_j) closes on the
/// particle's backing — the bodies in prescribed motion it is pressed against, which it
/// approaches at b, the largest a of those contacts — at a_j + b, so
///   K = Σ_j ½ m_j (a_j + b)² = energy + b·momentum + ½ b²·mass,
/// over the free loaders (mass = Σ m_j, momentum = Σ m_j a_j, energy = Σ ½ m_j a_j²). A drop
/// weight on a particle on an anvil gives ½ M v², v its speed, however fast the particle itself
/// moves; two equal free loaders closing symmetrically give their kinetic energy in their centre of
/// mass frame; a particle between bodies in prescribed motion only, 0.
struct approach {
  double mass = 0.0, momentum = 0.0, energy = 0.0, backing = 0.0;

  /// A contact with a free loader of mass m (kg) closing at a (m/s).
  void add_free(double m, double a) noexcept {
    mass += m, momentum += m * a, energy += 0.5 * m * a * a;
  }
  /// A contact with a body in prescribed motion closing at a (m/s).
  void add_prescribed(double a) noexcept { backing = std::max(backing, a); }
  [[nodiscard]] double kinetic_energy() const noexcept {
    return energy + backing * momentum + 0.5 * backing * backing * mass;
  }
};

/// A contact's closing speed a = max(0, −v_n) (m/s).
[[nodiscard]] inline double closing_speed(double normal_velocity) noexcept {
  return std::max(-normal_velocity, 0.0);
}

} // namespace dembreak::compression
