// fix dembreak/wall: a fixed plane with the contact law of pair granular/dembreak (SPEC §13) and
// the same energy accounting; contact begins and ends go to fix dembreak (SPEC §11) with the wall
// as geometry of stiffness Y/(1 − ν²), the compression work into its per-atom sums (SPEC §10).
//
//   fix ID group dembreak/wall xplane|yplane|zplane lo|hi POS Y nu e mu
//
// lo: the plane bounds the particles from below (they stay at coordinate > POS); hi: from above.
// Per-atom contact history migrates with atoms and goes to restart files. Global scalar: the
// dissipated energy (J) of the wall contacts that have ended, summed over ranks.
#pragma once

#include "fix.h"

#include "history_slots.h"

#include <dembreak/concepts.hpp>

#include <vector>

namespace LAMMPS_NS {

class FixDembreak;

class FixDembreakWall : public Fix {
public:
  // δ_t (3), F_nd (3), F_t (3), E_norm, E_tang, δ, δ0 (history_slots.h), touching
  static constexpr int slot_size = dembreak_lammps::history_doubles + 1;

  FixDembreakWall(class LAMMPS*, int, char**);
  ~FixDembreakWall() override;
  FixDembreakWall(const FixDembreakWall&) = delete;
  FixDembreakWall& operator=(const FixDembreakWall&) = delete;

  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double*) override;
  int unpack_exchange(int, double*) override;
  int pack_restart(int, double*) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override { return slot_size + 1; }
  int maxsize_restart() override { return slot_size + 1; }
  double memory_usage() override;

  /// Owned particles of breakable types now overlapping the plane.
  [[nodiscard]] long count_overlaps() const;
  /// Ends owned atom i's open contact with the plane, if any, reporting it to `sink` (the
  /// model's cascade of a breaking particle's contacts, SPEC §3).
  void close_contact(int i, const dembreak::contact_sink<int>& sink);

private:
  [[nodiscard]] double gap(int i) const; // signed distance of atom i's centre from the plane

  int axis_ = 2;
  double side_ = 1.0; // +1: particles above (lo), −1: below (hi)
  double position_ = 0.0;
  double youngs_ = 0.0, poisson_ = 0.0, restitution_ = 1.0, friction_ = 0.0;
  std::vector<double> slots_;
  std::vector<dembreak::host::hertz_mindlin::pair_constants> constants_; // per particle type
  FixDembreak* fix_ = nullptr;
  double energy_ = 0.0; // this rank's ended contacts
};

} // namespace LAMMPS_NS
