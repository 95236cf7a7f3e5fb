// fix dembreak/discharge: a region whose particles leave the run as product (issue 19, minidem's
// discharge.hpp), and the mass ledger of a run with a feed.
//
//   fix ID all dembreak/discharge REGION [product FILE] [fines FILE] [every N]
//
// At the end of every N-th step (default 1; each check is a collective) each owned atom of a
// breaking type whose centre is in the LAMMPS region REGION (not queued for breakage: it leaves at
// the next step, as its fragments) ends its contacts through fix dembreak (its partners get their
// energies, as breakage_model::on_particle_removed) and is deleted at the next step's pre_exchange.
// Each is a row of FILE (written by rank 0, default product.csv): time, uid, origin (the uid of the
// fed or initial particle it was broken from), material (index in fix dembreak's materials), size
// (diameter), mass. `fines FILE` writes the fines bank per material and class at the end of each
// run (material, upper edge of the class in m, mass in kg), for the product's size distribution.
// Every atom of a breaking type the fix sees for the first time that is not a fragment (initial
// atoms, atoms of fix dembreak/feed, fix pour, ...) counts as feed. Global vector (thermo
// f_ID[k], summed over ranks):
//   1 feed (kg)   2 product (kg)   3 hold-up (kg)   4 banked fines (kg)   5 lost (kg, the model's)
//   6 ledger relative residual |feed − product − hold-up − banked − lost| / feed
//   7 product particles
// Atoms lost through a non-periodic boundary are in no term: they show in the residual.
#pragma once

#include "fix.h"

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixDembreak;

class FixDembreakDischarge : public Fix {
public:
  FixDembreakDischarge(class LAMMPS*, int, char**);
  ~FixDembreakDischarge() override;
  FixDembreakDischarge(const FixDembreakDischarge&) = delete;
  FixDembreakDischarge& operator=(const FixDembreakDischarge&) = delete;

  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  void pre_exchange() override;
  void post_run() override;
  double compute_vector(int) override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double*) override;
  int unpack_exchange(int, double*) override;
  int pack_restart(int, double*) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override { return 2; }
  int maxsize_restart() override { return 2; }
  void write_restart(FILE*) override;
  void restart(char*) override;
  double memory_usage() override;

  /// A fragment at local index n of the parent at p (fix dembreak, before the parent goes).
  void inherit(int n, int p) {
    origin_[static_cast<std::size_t>(n)] = origin_[static_cast<std::size_t>(p)];
  }

private:
  void count_feed();
  [[nodiscard]] bool breaks(int i) const;

  FixDembreak* fix_ = nullptr;
  std::string region_id_, product_file_ = "product.csv", fines_file_;
  std::ofstream product_;
  std::vector<std::uint64_t> origin_; // per atom: the uid it came from, 0: not seen yet
  std::vector<char> leaving_;         // per atom: deleted at the next pre_exchange
  bigint leave_step_ = -1;
  int every_ = 1;
  // This rank's sums (kg) and count; the totals read from a restart file are added on rank 0.
  double feed_ = 0.0, product_mass_ = 0.0, product_count_ = 0.0;
  bigint vector_step_ = -1;
  double vector_[7] = {};
};

} // namespace LAMMPS_NS
