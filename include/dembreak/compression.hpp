// Breakage under continuous compression (SPEC §10; das Chagas 2019, III.2.5, eqs. III.8–III.10).
//
// While a particle touches two or more bodies, each step of each of its contacts adds
// dE_comp = F_n·max(0, δ_i(t) − δ_i(t − dt)) to its E_comp, δ_i its share of the overlap; it
// breaks when E_comp/m_p ≥ Ef, with E_ef = E_comp for t10 — at once (trigger::threshold, the SPEC)
// or when the loading stroke is over (trigger::end_of_loading).
#pragma once

#include <algorithm>

namespace dembreak::compression {

/// When a particle that reached E_comp ≥ Ef·m_p breaks, and with which E_ef.
enum class trigger {
  threshold,      // SPEC §10: at once, E_ef = E_comp at that step (≈ Ef·m_p)
  end_of_loading, // at the end of the first step in which E_comp no longer grows (the loading
                  // stroke is over, or the particle is back to ≤ 1 contact), E_ef = all the E_comp
                  // of the stroke: the energy absorbed in the stressing event, as a drop-weight
                  // test measures it (Tavares 1999); needs breakage_model::settle_loading per step
};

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
