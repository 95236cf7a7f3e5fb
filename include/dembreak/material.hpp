// Material parameters and their validation (SPEC §1).
//
// A material is the composition of its config's role parameters (config.hpp): each role's
// parameters are the model's own type, M::params, with validate() throwing invalid_parameter
// naming the parameter, its value and the valid range. material = basic_material<default_config>.
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include "config.hpp"
#include "detail/checks.hpp"
#include "elastic.hpp"
#include "errors.hpp"

namespace dembreak {

/// The parameters of the default models, by their role.
using fracture_energy_params = fracture_energy::lognormal_params; // SPEC §2
using damage_params = damage::tavares_params;                     // §4
using t10_params = t10::tavares_params;                           // §5
using beta_pair = appearance::beta_pair;                          // §6
using appearance_params = appearance::incomplete_beta_params;     // §6

/// Everything the model knows of one breakable material: the parameters of its material roles'
/// models (the models' own M::params), the elastic constants and the density.
template <class FractureEnergy, class Damage, class T10, class Appearance> struct role_material {
  std::string name;
  typename FractureEnergy::params fracture_energy;
  typename Damage::params damage;
  typename T10::params t10;
  typename Appearance::params appearance{};
  std::optional<elastic_params> elastic{};
  std::optional<double> density{}; // kg/m³

  void validate() const {
    fracture_energy.validate();
    damage.validate();
    t10.validate();
    appearance.validate();
    if (elastic)
      elastic->validate();
    if (density)
      require(detail::positive(*density), "density", *density, "finite and > 0 (kg/m³)");
  }
};

/// The material of a config: configs that differ only in other roles share it.
template <class Config>
using basic_material =
    role_material<typename Config::fracture_energy_model, typename Config::damage_model,
                  typename Config::t10_model, typename Config::appearance_model>;

using material = basic_material<default_config>;

} // namespace dembreak
