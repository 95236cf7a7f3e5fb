// Options of a breakage_model that are not material parameters (SPEC §3, §7–10).
#pragma once

#include <cmath>
#include <cstdint>

#include "compression.hpp"
#include "energy_split.hpp"
#include "errors.hpp"
#include "families.hpp"
#include "mass_balance.hpp"
#include "material.hpp"
#include "packing.hpp"

namespace dembreak {

struct model_options {
  std::uint64_t seed = 0;
  energy_split::params energy_split{};   // c_n, c_t, E_min, k_steel (§3)
  families::params families{};           // r, n_c, relative minimum size (§7, §8)
  families::table_params family_table{}; // t10 grid, families per value, selection (§7)
  mass_balance::bank::params bank{};     // size classes of the fines bank (§8)
  packing::params packing{};             // fragment placement (§9)
  double min_size = 0.0;                 // m, absolute minimum fragment size (§8)
  double sibling_coefficient = 0.2;      // -, sibling repulsion factor (§9, Barrios et al. 2015)
  // The energy of a contact between overlapping siblings is the release of their placement
  // overlap (§9): false, it neither breaks nor damages them, nor compresses them (§10).
  bool sibling_energy_breaks = false;
  // A contact that ends while the particle stays under compression (≥ 2 other contacts): false,
  // its energy neither damages nor breaks it — its work is in E_comp already (§10, "no damage
  // during continuous contact"); true, §3–4 apply to it as to any contact's end (SPEC §10's
  // literal reading: a damage drop mid-stroke then breaks particles past 1.02 Ef·m_p).
  bool damage_under_compression = false;
  compression::trigger compression_trigger = compression::trigger::stressing_event; // §10
  // When a loading stroke ends (§10, compression.hpp, docs/stressing_events.md): when its net
  // strain energy U falls below stroke_unload_fraction of its peak, or at ≤ 1 contact
  // (unloading, the default); an unbroken particle is then damaged by the stroke's E_comp (§4).
  // contacts: only at ≤ 1 contact, SPEC §10 as written, under which a particle held in a
  // choke-fed crusher sums the loading half of every cycle (more breakage energy than the
  // machine's work). 0.25: a stroke is over once three quarters of its stored energy are given
  // back, outside the wobble of a loaded contact network (0.5 ends strokes of a piston-loaded
  // bed mid-loading, docs/stressing_events.md) and inside what a jaw's opening gives back.
  compression::stroke_end stroke_end = compression::stroke_end::unloading;
  double stroke_unload_fraction = 0.25; // -, in (0, 1)
  bool log_events = true;               // keep the event log

  void validate() const {
    energy_split.validate();
    families.validate();
    family_table.validate();
    bank.validate();
    packing.validate();
    require(detail::non_negative(min_size), "min_size", min_size, "finite and >= 0 (m)");
    require(std::isfinite(sibling_coefficient) && sibling_coefficient > 0.0 &&
                sibling_coefficient <= 1.0,
            "sibling_coefficient", sibling_coefficient, "in (0, 1]");
    require(std::isfinite(stroke_unload_fraction) && stroke_unload_fraction > 0.0 &&
                stroke_unload_fraction < 1.0,
            "stroke_unload_fraction", stroke_unload_fraction, "in (0, 1)");
  }
};

} // namespace dembreak
