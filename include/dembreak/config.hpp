// The configuration of a breakage_model: one model per role (DESIGN "Policies and the model").
//
// A config is a struct of member aliases; derive from default_config and override one to change
// a role. BreakageConfig checks every role against its concept, so a wrong model fails here,
// naming the role, not deep inside the model:
//
// clang-format off
// | member                  | concept                                  | default                 |
// |-------------------------|------------------------------------------|-------------------------|
// | fracture_energy_model   | fracture_energy::FractureEnergyModel     | lognormal (§2)          |
// | energy_split_model      | energy_split::EnergySplit                | thesis (§3)             |
// | damage_model            | damage::DamageModel                      | tavares (§4)            |
// | t10_model               | t10::T10Model<·, the distribution of     | tavares (§5)            |
// |                         | fracture_energy_model>                   |                         |
// | appearance_model        | appearance::AppearanceModel              | incomplete_beta (§6)    |
// | family_rule_model       | families::FamilyRule                     | selectable_rule (§7)    |
// | family_selection_model  | families::SelectionPolicy                | selectable_selection    |
// | packer_model            | packing::Packer                          | overlap (§9)            |
// | mass_balance_model      | mass_balance::MassBalance                | fines_bank (§8)         |
// clang-format on
//
// The parameters of the material roles are the models' own types (M::params), composed into
// basic_material<Config> (material.hpp) and read from material files by the models' readers.
#pragma once

#include "appearance.hpp"
#include "compression.hpp"
#include "damage.hpp"
#include "energy_split.hpp"
#include "families/rule.hpp"
#include "families/selection.hpp"
#include "fracture_energy.hpp"
#include "mass_balance.hpp"
#include "packing.hpp"
#include "t10.hpp"

namespace dembreak {

/// The roles of the model; derive and override one to change it.
struct default_config {
  using fracture_energy_model = fracture_energy::lognormal; // SPEC §2
  using energy_split_model = energy_split::thesis;          // §3
  using damage_model = damage::tavares;                     // §4
  using t10_model = t10::tavares;                           // §5
  using appearance_model = appearance::incomplete_beta;     // §6
  using family_rule_model = families::selectable_rule;      // §7, model_options::families.rule
  using family_selection_model = families::selectable_selection; // §7, family_table.select
  using packer_model = packing::overlap;                         // §9
  using mass_balance_model = mass_balance::fines_bank;           // §8
  using compression_trigger_model = compression::selectable;     // §10, model_options' choice
};

template <class C>
concept BreakageConfig = fracture_energy::FractureEnergyModel<typename C::fracture_energy_model> &&
    energy_split::EnergySplit<typename C::energy_split_model> &&
    damage::DamageModel<typename C::damage_model> &&
    t10::T10Model<typename C::t10_model,
                  fracture_energy::distribution_of<typename C::fracture_energy_model>> &&
    appearance::AppearanceModel<typename C::appearance_model> &&
    families::FamilyRule<typename C::family_rule_model> &&
    families::SelectionPolicy<typename C::family_selection_model> &&
    packing::Packer<typename C::packer_model> &&
    mass_balance::MassBalance<typename C::mass_balance_model> &&
    compression::CompressionTrigger<typename C::compression_trigger_model>;

static_assert(BreakageConfig<default_config>);

} // namespace dembreak
