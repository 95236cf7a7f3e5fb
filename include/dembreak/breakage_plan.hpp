// What break_pending returns to the host (DESIGN "The adapter"): the broken parents to remove and
// the fragments to insert, each with its parent, applied by the host in one batch (as Cabana's
// batch remove / insert) after its force loop.
#pragma once

#include <vector>

#include "concepts.hpp"

namespace dembreak {

template <class Id> struct breakage_plan {
  std::vector<Id> removals;                    // the broken parents, in breakage (uid) order
  std::vector<planned_fragment<Id>> fragments; // grouped by parent, in the same order

  [[nodiscard]] bool empty() const noexcept { return removals.empty(); }
  void clear() noexcept {
    removals.clear();
    fragments.clear();
  }
};

/// Applies a plan to a store that removes and inserts one particle at a time: the removals,
/// then the insertions in order (ids of the store must not move on removal).
template <BatchParticleStore Store>
void apply_plan(Store& s, const breakage_plan<typename particle_store_traits<Store>::id_type>& p) {
  using traits = particle_store_traits<Store>;
  for (const auto& id : p.removals)
    traits::remove(s, id);
  for (const auto& f : p.fragments)
    traits::insert(s, f);
}

} // namespace dembreak
