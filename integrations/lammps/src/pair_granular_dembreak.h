// pair_style granular/dembreak: Hertz–Mindlin no-slip (SPEC §13, the reference engine's law) with
// per-contact normal and tangential dissipated energies kept in FixNeighHistory slots, contact
// begins and ends reported to fix dembreak (SPEC §11), the sibling force scale (SPEC §9) and each
// owned atom's compression work of the step, summed over its contacts (SPEC §10). With
// `ordered` each owned atom's force, torque and works are sums in fixed point (fixed_sum.h),
// independent of the order of its contacts (of the atom order and of the number of ranks).
//
//   pair_style granular/dembreak [ordered]
//   pair_coeff I J Y nu e mu                # both types: Young's modulus, Poisson ratio
//   pair_coeff I J Yi nui Yj nuj e mu       # e restitution, mu friction of the pair
//
// Requires atom_style sphere, units si, newton off (each rank then sees every contact of its own
// atoms, so contact ends are reported exactly once per particle side) and comm_modify vel yes.
#pragma once

#include "pair.h"

#include "fixed_sum.h"
#include "history_slots.h"

#include <dembreak/compression.hpp>

#include <array>

#include <vector>

namespace LAMMPS_NS {

class FixNeighHistory;
class FixDembreak;

class PairGranularDembreak : public Pair {
public:
  // History slots of one contact: δ_t (3), F_nd (3), F_t (3), E_norm, E_tang, δ, δ0, closing
  // speed (history_slots.h).
  static constexpr int history_size = dembreak_lammps::history_doubles;

  explicit PairGranularDembreak(class LAMMPS*);
  ~PairGranularDembreak() override;
  PairGranularDembreak(const PairGranularDembreak&) = delete;
  PairGranularDembreak& operator=(const PairGranularDembreak&) = delete;

  void compute(int, int) override;
  void settings(int, char**) override;
  void coeff(int, char**) override;
  void init_style() override;
  double init_one(int, int) override;
  void transfer_history(double*, double*) override;
  double memory_usage() override;

  /// k = Y/(1 − ν²) of a type (SPEC eq. III.4), from its pair_coeff.
  [[nodiscard]] double type_stiffness(int type) const;
  [[nodiscard]] double type_youngs(int type) const { return youngs_[type]; }
  [[nodiscard]] double type_poisson(int type) const { return poisson_[type]; }
  [[nodiscard]] FixNeighHistory* neigh_history() const { return fix_history_; }
  /// SPEC §10, the stressing event's K (compression::approach): adds to out[i], for each owned
  /// atom i, its touching contacts of the last step that compress it (share > 0), each partner a
  /// free loader closing at the step's closing speed. Sums in the order of the partners' order
  /// keys (FixDembreak::order_key), whatever the neighbour list's order.
  void add_loaders(dembreak::compression::approach* out);
  /// Whether forces, torques and compression works are summed in fixed point (`ordered`).
  [[nodiscard]] bool ordered() const { return ordered_; }
  /// Owned particle sides now overlapping another particle (independent of the history flags).
  [[nodiscard]] long count_overlaps() const;

private:
  using shares_type = std::array<double, 2>;
  /// Each side's share δ_i/δ of the overlap change in its compression work (SPEC §10): by the
  /// pair of types (`shares`: fix dembreak's overlap_shares), or the model's answer for siblings.
  [[nodiscard]] shares_type compression_shares(int i, int j, int ti, int tj, bool sibling,
                                               const double* shares);
  using coefficients =
      dembreak::host::hertz_mindlin::pair_constants; // made by pair_constants::make
  void allocate();
  [[nodiscard]] const coefficients& at(int i, int j) const {
    return coeffs_[static_cast<std::size_t>(i * (ntypes_ + 1) + j)];
  }

  /// A contact's force or lever beyond force_sum's range: an error naming the atoms.
  [[noreturn]] void out_of_range(int i, int j, double value) const;

  // Per owned atom, the step's sums of its contacts' forces and levers n × F (the torque is
  // −R Σ n × F), fixed point; zero between computes.
  struct atom_sums {
    dembreak_lammps::fixed force[3], lever[3];
  };
  std::vector<atom_sums> sums_;
  bool ordered_ = false; // force and torque in fixed point (the `ordered` setting)
  int ntypes_ = 0;
  std::vector<coefficients> coeffs_;
  std::vector<double> youngs_, poisson_, maxrad_;
  FixNeighHistory* fix_history_ = nullptr;
  FixDembreak* fix_ = nullptr;
};

} // namespace LAMMPS_NS
