// fix dembreak: the dembreak breakage model (SPEC §2–11) inside LAMMPS.
//
//   fix ID all dembreak M1 ... Mn [KEY VALUE]... [file PREFIX]
//
// KEY is an option of dembreak/io/options.hpp by its name (seed, min_size, min_relative_size,
// sibling_coefficient, families_per_t10, family_rule, compression_trigger, mass_balance, ...).
//
// Mk is the material file (JSON, io::read_material) of atom type k, or NULL for a type that does
// not break (a steel ball: it enters the energy split as geometry with its pair stiffness).
// Per atom it keeps the library's state (Ef, E_comp, uid, sibling group, counters) and a queued
// atom's breakage; they migrate with atoms and go to restart files, with every rank's model state
// (save_state: ledger, fines bank, event log) and, with `restart_forces yes` (the default), the
// forces after the step, so a run continued from a restart file is the uninterrupted one (README
// "Restarts"). Contact ends reported by pair granular/dembreak
// and fix dembreak/wall run the breakage test and damage; broken particles are replaced by their
// fragments in pre_exchange (new atom IDs unique across ranks). Global vector (thermo f_ID[k]):
//   1 broken particles   2 fragments inserted   3 fines mass (kg)   4 lost mass (kg)
//   5 ledger relative error   6 contact begins   7 contact ends   8 open contacts (library count)
//   9 live contacts (by geometry)   10 dissipated energy of ended contacts (J)   11 damage events
// Contact counts are per particle side (a particle–particle contact counts twice).
#pragma once

#include "atom.h"
#include "fix.h"

#include "fixed_sum.h"

#include <dembreak/breakage_model.hpp>

#include <compare>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace LAMMPS_NS {
class FixDembreak;
class FixDembreakDischarge;
class FixDembreakWall;
class PairGranularDembreak;
} // namespace LAMMPS_NS

namespace dembreak_lammps {
/// The ParticleStore the library sees: local atom indices of one rank (owned and ghost).
struct store {
  LAMMPS_NS::FixDembreak* fix;
};
} // namespace dembreak_lammps

template <> struct dembreak::particle_store_traits<dembreak_lammps::store> {
  using store = dembreak_lammps::store;
  using id_type = int;
  static double diameter(const store& s, id_type i);
  static double mass(const store& s, id_type i); // inline below, as state: once per atom and step
  static Eigen::Vector3d position(const store& s, id_type i);
  static Eigen::Vector3d velocity(const store& s, id_type i);
  static Eigen::Vector3d angular_velocity(const store& s, id_type i);
  static std::size_t material(const store& s, id_type i);
  static particle_state& state(store& s, id_type i); // owned atoms only (ghosts are remote)
};

namespace LAMMPS_NS {

class FixDembreak : public Fix {
public:
  // The defaults, with the mass balance chosen in the input (as minidem).
  using model_type = dembreak::breakage_model<dembreak_lammps::store, dembreak::selectable_config>;
  using event = dembreak::contact_event<int>;
  using body_type = dembreak::contact_body<int>;
  static constexpr int state_size = 11;  // doubles per atom in exchange and restart buffers
  static constexpr int queued_size = 9;  // and the queued breakage of a queued atom
  static constexpr int motion_size = 15; // and x, v, ω, f, torque after a step (restart_forces)

  FixDembreak(class LAMMPS*, int, char**);
  ~FixDembreak() override;
  FixDembreak(const FixDembreak&) = delete;
  FixDembreak& operator=(const FixDembreak&) = delete;

  int setmask() override;
  void init() override;
  void setup_pre_exchange() override;
  void initial_integrate(int) override;
  void pre_exchange() override;
  void setup_pre_force(int) override;
  void pre_force(int) override;
  void end_of_step() override;
  void setup(int) override;
  void post_run() override;
  double compute_vector(int) override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double*) override;
  int unpack_exchange(int, double*) override;
  int pack_restart(int, double*) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override { return 2 + state_size + queued_size + motion_size; }
  void write_restart(FILE*) override;
  void restart(char*) override;
  int pack_forward_comm(int, int*, double*, int, int*) override;
  void unpack_forward_comm(int, int, double*) override;
  double memory_usage() override;

  // --- for pair granular/dembreak and fix dembreak/wall (SPEC §11) ---
  /// An atom as a contact body: an owned atom of a breaking type is a particle, a ghost of one
  /// is remote (its material and sibling group; its owner handles its side), a NULL type is
  /// geometry of its pair stiffness.
  [[nodiscard]] body_type body(int i) const;
  /// A contact's place in the canonical order of a step's events: the order keys of its two
  /// atoms (order_key), smaller first, for a pair; the atom's and the wall's rank among the walls
  /// (from 1) for a wall. The same on any number of ranks and for any atom order.
  struct contact_key {
    std::uint64_t first = 0, second = 0;
    std::uint32_t wall = 0;
    auto operator<=>(const contact_key&) const = default;
  };
  /// An atom's order key: its uid (a breaking type, ghosts too: forwarded at every
  /// reneighbouring), its atom ID for a NULL type (geometry, which keeps the input's IDs).
  [[nodiscard]] std::uint64_t order_key(int i) const;
  [[nodiscard]] contact_key pair_key(int i, int j) const;
  [[nodiscard]] contact_key wall_key(int i, const FixDembreakWall* wall) const;
  /// A contact began / ended this step: reported to the model after the step (end_of_step),
  /// after the step's compression work, as minidem does, in the order of their keys (SPEC §3–4:
  /// a particle's contact ends damage it in sequence); `count_energy` counts its energy in the
  /// fix's total (once per pair over the ranks).
  void begin(const event& e, const contact_key& key);
  void end(const event& e, bool count_energy, const contact_key& key);
  /// A contact ended now, for the model's cascade: the counters, then `sink`.
  void report_end(const event& e, bool count_energy, const dembreak::contact_sink<int>& sink);
  /// SPEC §10, the per-contact part: each owned atom's compression work of this step,
  /// compression::work(F_n, δ_i share · Δδ), and its signed work, compression::net_work (used
  /// only if uses_net_work()), summed over its contacts by pair granular/dembreak and fix
  /// dembreak/wall (zero between steps); end_of_step hands each atom's sums to the model once
  /// (on_compression). Indices < nlocal only: a ghost's side is counted by its owner.
  ///
  /// Double sums in the order of the contacts, as the forces are: the callers add to
  /// work_sums()[i]. Under `pair_style granular/dembreak ordered` (ordered_sums()) they call
  /// add_fixed_work instead, which sums in fixed point (fixed_sum.h: work_sum), independent of
  /// the order; a term or a sum beyond work_sum's range is an error naming it and the atom.
  struct step_work {
    double work = 0.0, net = 0.0; // J
  };
  [[nodiscard]] bool ordered_sums() const { return ordered_sums_; }
  [[nodiscard]] step_work* work_sums() { return works_.data(); } // unless ordered_sums()
  void add_fixed_work(int i, double w, double n) {
    using dembreak_lammps::work_sum;
    auto& q = fixed_works_[static_cast<std::size_t>(i)];
    if (!work_sum::in_range(w) || !work_sum::add(q.work, work_sum::from(w))) [[unlikely]]
      work_out_of_range("compression work", w, i);
    if (uses_net_work() && (!work_sum::in_range(n) || !work_sum::add(q.net, work_sum::from(n))))
        [[unlikely]]
      work_out_of_range("signed work", n, i);
  }
  [[nodiscard]] bool uses_net_work() const { return model_->uses_net_work(); }
  /// δ_i/δ of an atom of type ti against one of type tj (SPEC §10, the library's compliance
  /// split; 1 against a NULL type, which is geometry; 0 for a NULL type ti, which never breaks).
  /// Fixed per pair of types, since the stiffness is the material's.
  [[nodiscard]] const double* overlap_shares() const { return shares_.data(); }
  /// δ_i/δ of an atom of type t against a wall (geometry: 1; 0 for a NULL type).
  [[nodiscard]] double wall_share(int t) const {
    return type_material[static_cast<std::size_t>(t)] >= 0 ? 1.0 : 0.0;
  }
  /// Whether the contacts that begin now start from the placement baseline (the contact law's
  /// `baseline`): always in a step; in a setup only if it broke particles (on any rank), else
  /// they are the run's initial configuration, whose overlaps are real contacts.
  [[nodiscard]] static bool placement_baseline(const FixDembreak* fix, bool setup) {
    return !setup || (fix != nullptr && fix->inserted_at_setup_);
  }
  /// Whether any sibling group exists (then the sibling questions need a look-up).
  [[nodiscard]] bool siblings_exist() const { return siblings_exist_; }
  /// The model's answers for owned atom i and atom j (SPEC §9–10).
  [[nodiscard]] bool is_sibling_contact(int i, int j);
  [[nodiscard]] double sibling_scale(int i, int j);
  [[nodiscard]] double compression_share(int i, int j);
  void add_wall(FixDembreakWall* wall);
  /// fix dembreak/discharge: told each fragment's parent when it is inserted (its origin).
  void add_discharge(FixDembreakDischarge* discharge);
  /// Owned atoms leave (a discharge), collective: their open contacts end on every rank and give
  /// their partners their energies (breakage_model::on_particle_removed for all at once); the
  /// caller deletes them afterwards, before any force computation.
  void remove(std::span<const int> ids);
  [[nodiscard]] const model_type& model() const { return *model_; }
  /// The model's ContactCloser: ends, on every rank, the open contacts of the atoms queued for
  /// breakage anywhere (SPEC §3); another round while any rank had atoms.
  bool close(std::span<const int> ids, dembreak::contact_sink<int> sink);

  // --- for the store (dembreak_lammps::store) ---
  friend struct dembreak::particle_store_traits<dembreak_lammps::store>;
  std::vector<dembreak::particle_state> states;
  std::vector<int> type_material; // per type: index into the model's materials, −1: NULL

private:
  void work_out_of_range(const char* what, double w, int i); // add_fixed_work's error
  void ghost_state_error(); // the state of a ghost asked for: error->one
  void initialise_new_atoms();
  void size_works(int nmax); // works_ or fixed_works_ to nmax atoms, the other empty
  void clear_works();        // every sum of works_ and fixed_works_ to zero
  /// Per atom, the model's queued breakages (they move with their atoms: sort, exchange,
  /// restart), and the model's queue from them, with the atoms' indices now.
  void stash_queue();
  /// Each owned atom's x, v, ω, f and torque now (after a step), and whether they are unchanged.
  void save_motion();
  [[nodiscard]] bool same_motion(int i) const;
  /// The fixes defined now, "ID:style" in order (a restart's forces are theirs).
  [[nodiscard]] std::string fixes() const;
  /// The simulated time (s) for the event log: LAMMPS's elapsed time, which restarts at 0 after
  /// read_restart, plus the time a restart file was written at.
  [[nodiscard]] double elapsed() const;
  std::size_t requeue();
  /// An atom's state (and queued breakage, if queued) into / from buf; the doubles used.
  int pack_atom(int i, double* buf, bool motion) const;
  int unpack_atom(int i, const double* buf);
  void break_pending();
  bool break_pending_anywhere();
  void process_events();
  /// Owned atom i's loaders of this step (compression::approach), for the stressing event's K:
  /// the pair style's and the walls' contacts, summed for all atoms at the first question of a
  /// step (end_of_step asks only when a particle breaks).
  [[nodiscard]] double loaders_energy(int i);
  void write_files();

  std::unique_ptr<model_type> model_;
  dembreak_lammps::store store_{this};
  PairGranularDembreak* pair_ = nullptr;
  std::vector<FixDembreakWall*> walls_;
  std::vector<FixDembreakDischarge*> discharges_;
  std::string prefix_;
  bool siblings_exist_ = false;
  bool inserted_at_setup_ = false; // this run's setup broke particles (placement_baseline)
  std::vector<model_type::pending_break> queued_; // per atom: its queued breakage, if pending
  // Per atom, this step's compression and signed work (SPEC §10, work_sums): in doubles, or in
  // fixed point under the pair style's `ordered` (ordered_sums_; the other vector stays empty).
  struct fixed_work {
    dembreak_lammps::fixed work = 0, net = 0; // work_sum counts
  };
  std::vector<step_work> works_;
  std::vector<fixed_work> fixed_works_;
  bool ordered_sums_ = false;
  std::vector<dembreak::compression::approach> approach_; // per atom: its loaders this step
  bigint approach_step_ = -1;                             // the step approach_ holds, −1: none
  std::vector<double> shares_; // (ntypes + 1)²: δ_i/δ by type pair, row ti
  struct queued_event {
    event e;
    bool begin;
    bool count_energy;
    contact_key key;
  };
  std::vector<queued_event> events_; // this step's contact begins and ends, as found
  /// events_ to the model in the order of their keys (begins before ends of the same key).
  void sort_events();
  bool forward_uids_ = false; // forward communication carries uids (order_key) too

  // Per-rank counters, summed over ranks for output (rank 0 adds those of a restart file).
  double begins_ = 0, ends_ = 0, energy_ = 0, broken_ = 0, fragments_ = 0;
  double time_offset_ = 0; // s, the elapsed time a restart file was written at (elapsed)
  // restart_forces: a run after read_restart starts from the file's forces (initial_integrate)
  // if every atom's x, v, ω and the atom count are the file's.
  struct motion {
    double x[3], v[3], omega[3], force[3], torque[3];
    bool valid = false;
  };
  std::vector<motion> motion_; // per atom
  bool restart_forces_ = true;
  bool replay_ = false;           // the next run's first step takes motion_'s forces
  bool motion_saved_ = false;     // some motion_ is valid
  bool integrator_first_ = false; // an earlier fix integrates: no replay
  bigint restart_natoms_ = -1;
  std::string restart_fixes_; // fixes() when the restart file was written
  bigint vector_step_ = -1;
  double vector_[11] = {};
};

} // namespace LAMMPS_NS

// The two the model reads for every atom in every step (on_compression), inline.
inline double dembreak::particle_store_traits<dembreak_lammps::store>::mass(const store& s,
                                                                            id_type i) {
  return s.fix->atom->rmass[i];
}
inline dembreak::particle_state&
dembreak::particle_store_traits<dembreak_lammps::store>::state(store& s, id_type i) {
  if (i >= s.fix->atom->nlocal) [[unlikely]] // a ghost is a remote body (FixDembreak::body)
    s.fix->ghost_state_error();
  return s.fix->states[static_cast<std::size_t>(i)];
}
