// Breakage under continuous compression (SPEC §10; das Chagas 2019, III.2.5, eqs. III.8–III.10).
//
// While a particle touches two or more bodies, each step of each of its contacts adds
// dE_comp = F_n·max(0, δ_i(t) − δ_i(t − dt)) to its E_comp, δ_i its share of the overlap; it
// breaks when E_comp/m_p ≥ Ef, with E_ef = E_comp for t10.
#pragma once

#include <algorithm>

namespace dembreak::compression {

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
