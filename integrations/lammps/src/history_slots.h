// The contact history of SPEC §13 packed into 14 doubles of a FixNeighHistory slot (pair style)
// or a per-atom wall slot (fix dembreak/wall): shared so that both read and write it alike.
// Slots 0–12 are the contact law's history; slot 13 is the step's closing speed (the loaders'
// kinetic energy K of SPEC §10 reads it, only when a particle breaks: closing_slot).
#pragma once

#include <dembreak/host/hertz_mindlin.hpp>

namespace dembreak_lammps {

inline constexpr int history_doubles = 14;
inline constexpr int closing_slot = 13; // m/s, compression::closing_speed of the last step

/// A slot's history; `touching` is LAMMPS's touch flag, set exactly when the slot holds a
/// contact (its overlap > 0, history::touching).
inline dembreak::host::hertz_mindlin::history load_history(const double* h, bool touching) {
  dembreak::host::hertz_mindlin::history out;
  out.tangential_displacement = {h[0], h[1], h[2]};
  out.normal_damping_force = Eigen::Vector3d(h[3], h[4], h[5]).cast<float>();
  out.tangential_force = Eigen::Vector3d(h[6], h[7], h[8]).cast<float>();
  out.e_norm = h[9];
  out.e_tang = h[10];
  out.overlap = touching ? h[11] : 0.0;
  out.baseline = h[12];
  return out;
}

inline void store_history(const dembreak::host::hertz_mindlin::history& in, double* h) {
  for (int k = 0; k < 3; ++k) {
    h[k] = in.tangential_displacement[k];
    h[3 + k] = in.normal_damping_force[k];
    h[6 + k] = in.tangential_force[k];
  }
  h[9] = in.e_norm;
  h[10] = in.e_tang;
  h[11] = in.overlap;
  h[12] = in.baseline;
}

/// Lane l of a contact batch back into a slot (pair style and wall fix), with its closing speed.
inline void store_lane(const dembreak::host::hertz_mindlin::batch& b, int l, double* h) {
  dembreak::host::hertz_mindlin::history out;
  b.store_history(l, out);
  store_history(out, h);
  h[closing_slot] = b.closing[l];
}

} // namespace dembreak_lammps
