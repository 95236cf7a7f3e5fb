// Effective energy of a contact: eqs. III.1–III.4 (SPEC §3).
//
// At a contact end the host reports the dissipated energy split into normal and tangential work,
// E_norm and E_tang (J). Each particle of the contact receives E_ef = e·(c_n·E_norm + c_t·E_tang)
// where the factor e depends on the policy:
// - thesis: e = ½ for the same material on both sides (III.1), else the stiffness factor (III.3);
// - stiffness: the stiffness factor for every pair (for equal materials ½(1 + k_p/k_steel)).
#pragma once

#include <concepts>

#include "detail/checks.hpp"
#include "elastic.hpp" // the stiffness k = Y/(1 − ν²) of eq. III.4
#include "errors.hpp"

namespace dembreak::energy_split {

struct params {
  double c_n = 1.0;       // -, weight of the normal dissipated energy
  double c_t = 1.0;       // -, weight of the tangential dissipated energy
  double e_min = 0.0;     // J, contact ends dissipating less are ignored
  double k_steel = 236e9; // Pa, stiffness Y/(1 − ν²) of the reference surface (steel)

  void validate() const {
    require(detail::non_negative(c_n), "energy_split.c_n", c_n, "finite and >= 0");
    require(detail::non_negative(c_t), "energy_split.c_t", c_t, "finite and >= 0");
    require(detail::non_negative(e_min), "energy_split.e_min", e_min, "finite and >= 0 (J)");
    require(detail::positive(k_steel), "energy_split.k_steel", k_steel, "finite and > 0 (Pa)");
  }
};

/// e = (k_surf/(k_surf + k_p))·((k_steel + k_p)/k_steel), eq. III.3; e = 1 against steel.
[[nodiscard]] inline double stiffness_factor(double k_p, double k_surf, double k_steel) {
  return (k_surf / (k_surf + k_p)) * ((k_steel + k_p) / k_steel);
}

/// What a split needs of the other body of a contact.
struct other_body {
  double stiffness;   // Pa, k = Y/(1 − ν²) of the other body, eq. III.4
  bool same_material; // the other body is a particle of the particle's own material
};

/// The part both policies share: the weights, E_min and E_ef given a factor.
class weighted {
public:
  explicit weighted(const params& p) : p_(p) { p_.validate(); }
  [[nodiscard]] const params& parameters() const noexcept { return p_; }

  /// True when E_norm + E_tang < E_min: the contact end is ignored (SPEC §3).
  [[nodiscard]] bool ignored(double e_norm, double e_tang) const noexcept {
    return e_norm + e_tang < p_.e_min;
  }
  /// E_ef = e·(c_n·E_norm + c_t·E_tang) (J).
  [[nodiscard]] double e_ef(double factor, double e_norm, double e_tang) const noexcept {
    return factor * (p_.c_n * e_norm + p_.c_t * e_tang);
  }

protected:
  [[nodiscard]] double stiffness_factor_against(double k_p, const other_body& other) const {
    return stiffness_factor(k_p, other.stiffness, p_.k_steel);
  }

private:
  params p_;
};

/// The dissertation's rule: ½ between equal materials (III.1), the stiffness factor otherwise.
class thesis : public weighted {
public:
  using weighted::weighted;
  thesis() : weighted(params{}) {}
  [[nodiscard]] double factor(double k_p, const other_body& other) const {
    return other.same_material ? 0.5 : stiffness_factor_against(k_p, other);
  }
};

/// The consistent alternative: the stiffness factor (III.3) for every pair.
class stiffness : public weighted {
public:
  using weighted::weighted;
  stiffness() : weighted(params{}) {}
  [[nodiscard]] double factor(double k_p, const other_body& other) const {
    return stiffness_factor_against(k_p, other);
  }
};

/// The energy-split role (SPEC §3). Its parameters are model_options::energy_split. With s a
/// const S&, e_norm, e_tang doubles ≥ 0 (J), k_p a double > 0 (Pa) and o a const other_body&:
// clang-format off
// | expression                | type   | meaning                                               |
// |---------------------------|--------|-------------------------------------------------------|
// | S(p), p an energy_split::params | S | validates p                                          |
// | s.ignored(e_norm, e_tang) | bool   | the contact end is below E_min and ignored            |
// | s.factor(k_p, o)          | double | the factor e of the particle's share (III.1, III.3)   |
// | s.e_ef(e, e_norm, e_tang) | double | E_ef (J) given the factor                             |
// clang-format on
template <class S>
concept EnergySplit = std::copy_constructible<S> && std::constructible_from<S, const params&> &&
    requires(const S& s, double e, double k_p, const other_body& o) {
  { s.ignored(e, e) } -> std::same_as<bool>;
  { s.factor(k_p, o) } -> std::same_as<double>;
  { s.e_ef(e, e, e) } -> std::same_as<double>;
};

static_assert(EnergySplit<thesis> && EnergySplit<stiffness>);

} // namespace dembreak::energy_split
