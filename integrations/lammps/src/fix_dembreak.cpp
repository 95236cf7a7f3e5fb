// fix dembreak (see the header).
#include "fix_dembreak.h"

#include "fix_dembreak_discharge.h"
#include "fix_dembreak_wall.h"
#include "gather.h"
#include "pair_granular_dembreak.h"

#include "atom.h"
#include "atom_vec.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "output.h"
#include "update.h"
#include "utils.h"

#include <dembreak/io/json.hpp>
#include <dembreak/io/options.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <utility>

using namespace LAMMPS_NS;
using namespace FixConst;

// --- the store: local atoms of this rank as the library sees them (SPEC §11) -------------------

using traits = dembreak::particle_store_traits<dembreak_lammps::store>;

double traits::diameter(const store& s, id_type i) {
  return 2.0 * s.fix->atom->radius[i];
}
Eigen::Vector3d traits::position(const store& s, id_type i) {
  const double* x = s.fix->atom->x[i];
  return {x[0], x[1], x[2]};
}
Eigen::Vector3d traits::velocity(const store& s, id_type i) {
  const double* v = s.fix->atom->v[i];
  return {v[0], v[1], v[2]};
}
Eigen::Vector3d traits::angular_velocity(const store& s, id_type i) {
  const double* w = s.fix->atom->omega[i];
  return {w[0], w[1], w[2]};
}
std::size_t traits::material(const store& s, id_type i) {
  return static_cast<std::size_t>(s.fix->type_material[s.fix->atom->type[i]]);
}

// --- the fix ------------------------------------------------------------------------------------

namespace {

std::uint64_t to_bits(double d) {
  return std::bit_cast<std::uint64_t>(d);
}
double from_bits(std::uint64_t u) {
  return std::bit_cast<double>(u);
}

// buf[0..10]: the library's state.
void pack_state(const dembreak::particle_state& s, double* buf) {
  buf[0] = s.fracture_energy;
  buf[1] = s.compression_energy;
  buf[2] = from_bits(s.uid);
  buf[3] = from_bits(s.events);
  buf[4] = from_bits(s.sibling_group);
  buf[5] = s.contacts;
  buf[6] = s.sibling_contacts;
  buf[7] = s.pending ? 1.0 : 0.0;
  buf[8] = s.credit;
  buf[9] = s.stroke_energy;
  buf[10] = s.stroke_peak;
}

dembreak::particle_state unpack_state(const double* buf) {
  dembreak::particle_state s;
  s.fracture_energy = buf[0];
  s.compression_energy = buf[1];
  s.uid = to_bits(buf[2]);
  s.events = to_bits(buf[3]);
  s.sibling_group = to_bits(buf[4]);
  s.contacts = static_cast<std::uint32_t>(buf[5]);
  s.sibling_contacts = static_cast<std::uint32_t>(buf[6]);
  s.pending = buf[7] != 0.0;
  s.credit = buf[8];
  s.stroke_energy = buf[9];
  s.stroke_peak = buf[10];
  return s;
}

// buf[0..8]: a queued breakage (the model's pending_break; its uid is the state's).
void pack_queued(const FixDembreak::model_type::pending_break& p, double* buf) {
  buf[0] = p.e_ef;
  buf[1] = p.absorbed;
  buf[2] = p.capacity;
  buf[3] = p.arriving;
  for (int k = 0; k < 3; k++)
    buf[4 + k] = p.normal[k];
  buf[7] = p.deepest;
  buf[8] = p.rule == dembreak::breakage_rule::impact ? 0.0 : 1.0;
}

FixDembreak::model_type::pending_break unpack_queued(const double* buf, std::uint64_t uid) {
  FixDembreak::model_type::pending_break p{};
  p.uid = uid;
  p.e_ef = buf[0];
  p.absorbed = buf[1];
  p.capacity = buf[2];
  p.arriving = buf[3];
  p.normal = {buf[4], buf[5], buf[6]};
  p.deepest = buf[7];
  p.rule = buf[8] == 0.0 ? dembreak::breakage_rule::impact : dembreak::breakage_rule::compression;
  return p;
}

} // namespace

FixDembreak::FixDembreak(LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  if (!domain->box_exist)
    error->all(FLERR, "fix dembreak must come after the simulation box is defined");
  if (igroup != 0)
    error->all(FLERR, "fix dembreak must use group all");
  const int ntypes = atom->ntypes;
  if (narg < 3 + ntypes)
    error->all(FLERR, "fix dembreak: one material file (or NULL) per atom type is needed");

  // Keywords: `file PREFIX` is the fix's own; every other is an option of dembreak/io/options.hpp
  // by its name (README "Options"), as minidem's "breakage" section spells it.
  std::vector<std::pair<std::string, std::string>> keywords;
  for (int k = 3 + ntypes; k < narg; k += 2) {
    const std::string key = arg[k];
    if (k + 1 >= narg)
      error->all(FLERR, "fix dembreak: missing value for " + key);
    if (key == "file")
      prefix_ = arg[k + 1];
    else if (key == "restart_forces") {
      const std::string v = arg[k + 1];
      if (v != "yes" && v != "no")
        error->all(FLERR, "fix dembreak: restart_forces is " + v + "; valid: yes, no");
      restart_forces_ = v == "yes";
    } else
      keywords.emplace_back(key, arg[k + 1]);
  }
  dembreak::io::model_settings settings;
  try {
    settings = dembreak::io::options_from_strings(keywords);
  } catch (const std::exception& e) {
    error->all(FLERR, std::string("fix dembreak: ") + e.what());
  }
  const auto& options = settings.model;
  const auto& balance = settings.mass_balance;

  // One material per distinct file; types sharing a file share the material (SPEC §3a).
  std::vector<dembreak::material> materials;
  std::map<std::string, int> by_file;
  type_material.assign(static_cast<std::size_t>(ntypes + 1), -1);
  try {
    for (int t = 1; t <= ntypes; t++) {
      const std::string file = arg[2 + t];
      if (file == "NULL")
        continue;
      auto it = by_file.find(file);
      if (it == by_file.end()) {
        it = by_file.emplace(file, static_cast<int>(materials.size())).first;
        materials.push_back(dembreak::io::read_material(file));
      }
      type_material[static_cast<std::size_t>(t)] = it->second;
    }
    if (materials.empty())
      error->all(FLERR, "fix dembreak: every type is NULL");
    model_ = std::make_unique<model_type>(materials, options, balance);
  } catch (const std::exception& e) {
    error->all(FLERR, std::string("fix dembreak: ") + e.what());
  }

  vector_flag = 1;
  size_vector = 11;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;
  force_reneighbor = 1;
  next_reneighbor = -1;
  nevery = 1;
  comm_forward = 2; // sibling groups, and uids at reneighbouring (order_key)

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++)
    set_arrays(i);
}

FixDembreak::~FixDembreak() {
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
}

int FixDembreak::setmask() {
  return INITIAL_INTEGRATE | PRE_EXCHANGE | PRE_FORCE | END_OF_STEP;
}

void FixDembreak::init() {
  pair_ = dynamic_cast<PairGranularDembreak*>(force->pair_match("granular/dembreak", 1));
  if (pair_ == nullptr)
    error->all(FLERR, "fix dembreak requires pair_style granular/dembreak");
  ordered_sums_ = pair_->ordered(); // the work sums' kind follows the pair style
  size_works(atom->nmax);
  // The history fix must pack its per-pair data before this fix deletes and inserts atoms.
  const int mine = modify->find_fix(id);
  const int history = modify->find_fix("NEIGH_HISTORY_GRDB");
  if (history < 0 || history > mine)
    error->all(FLERR, "fix dembreak must be defined after pair_style granular/dembreak");
  for (int t = 1; t <= atom->ntypes; t++) {
    const int m = type_material[static_cast<std::size_t>(t)];
    if (m < 0)
      continue;
    const auto& el = *model_->material_of(static_cast<std::size_t>(m)).elastic;
    if (std::abs(el.youngs_modulus - pair_->type_youngs(t)) > 1e-9 * el.youngs_modulus ||
        std::abs(el.poisson_ratio - pair_->type_poisson(t)) > 1e-12)
      error->all(FLERR, "fix dembreak: the pair_coeff Y, nu of type " + std::to_string(t) +
                            " differ from its material file's elastic constants");
  }
  walls_.clear(); // the walls and discharges register again in their init(), which follows
  discharges_.clear();
  // The forces of a restart file replace the setup's before the integrator's first step.
  integrator_first_ = false;
  for (int k = 0; k < mine; k++)
    integrator_first_ = integrator_first_ || (modify->fmask[k] & INITIAL_INTEGRATE) != 0;

  // δ_i/δ by type pair (SPEC §10): the stiffness of a body is its material's (a NULL type: its
  // pair stiffness, as geometry), the same k that breakage_model::overlap_share uses.
  const int nt = atom->ntypes;
  shares_.assign(static_cast<std::size_t>((nt + 1) * (nt + 1)), 0.0);
  for (int ti = 1; ti <= nt; ti++) {
    const int mi = type_material[static_cast<std::size_t>(ti)];
    if (mi < 0)
      continue; // geometry never breaks: no share
    const double ki = model_->material_of(static_cast<std::size_t>(mi)).elastic->stiffness();
    for (int tj = 1; tj <= nt; tj++) {
      const int mj = type_material[static_cast<std::size_t>(tj)];
      const double kj = mj >= 0
                            ? model_->material_of(static_cast<std::size_t>(mj)).elastic->stiffness()
                            : pair_->type_stiffness(tj);
      shares_[static_cast<std::size_t>(ti * (nt + 1) + tj)] =
          dembreak::compression::overlap_share(ki, kj, mj < 0);
    }
  }
}

void FixDembreak::add_wall(FixDembreakWall* wall) {
  if (std::find(walls_.begin(), walls_.end(), wall) == walls_.end())
    walls_.push_back(wall);
}

void FixDembreak::add_discharge(FixDembreakDischarge* discharge) {
  if (std::find(discharges_.begin(), discharges_.end(), discharge) == discharges_.end())
    discharges_.push_back(discharge);
}

void FixDembreak::remove(std::span<const int> ids) {
  // As breakage_model::on_particle_removed, for the atoms of every rank in one collective round:
  // a leaving atom is skipped as pending while its partners' sides end.
  for (const int i : ids)
    states[static_cast<std::size_t>(i)].pending = true;
  auto on_end = [&](const event& e) { model_->on_contact_end(store_, e); };
  try {
    close(ids, dembreak::contact_sink<int>(on_end));
  } catch (const std::exception& e) {
    error->one(FLERR, std::string("fix dembreak: ") + e.what());
  }
  for (const int i : ids)
    states[static_cast<std::size_t>(i)].pending = false;
}

FixDembreak::body_type FixDembreak::body(int i) const {
  const int t = atom->type[i];
  const int m = type_material[static_cast<std::size_t>(t)];
  if (m < 0)
    return body_type::geometry(pair_->type_stiffness(t));
  if (i < atom->nlocal)
    return body_type::particle(i);
  return body_type::remote(static_cast<std::size_t>(m),
                           states[static_cast<std::size_t>(i)].sibling_group);
}

std::uint64_t FixDembreak::order_key(int i) const {
  return type_material[static_cast<std::size_t>(atom->type[i])] >= 0
             ? states[static_cast<std::size_t>(i)].uid
             : static_cast<std::uint64_t>(atom->tag[i]);
}

FixDembreak::contact_key FixDembreak::pair_key(int i, int j) const {
  const auto a = order_key(i), b = order_key(j);
  return {.first = std::min(a, b), .second = std::max(a, b)};
}

FixDembreak::contact_key FixDembreak::wall_key(int i, const FixDembreakWall* wall) const {
  const auto at = std::find(walls_.begin(), walls_.end(), wall);
  return {.first = order_key(i), .wall = static_cast<std::uint32_t>(at - walls_.begin() + 1)};
}

void FixDembreak::ghost_state_error() {
  error->one(FLERR, "fix dembreak: the model asked for the state of a ghost atom");
}

void FixDembreak::work_out_of_range(const char* what, double w, int i) {
  using dembreak_lammps::work_sum;
  error->one(FLERR, fmt::format("fix dembreak: the {} of atom {} in one step (a contact's {} J, "
                                "or its sum) is beyond the range of the order-independent sums "
                                "(|w| < {} J)",
                                what, atom->tag[i], w, work_sum::limit));
}

void FixDembreak::begin(const event& e, const contact_key& key) {
  if (!e.first.is_geometry() || !e.second.is_geometry())
    events_.push_back({e, true, false, key});
}

void FixDembreak::end(const event& e, bool count_energy, const contact_key& key) {
  events_.push_back({e, false, count_energy, key});
}

void FixDembreak::sort_events() {
  std::stable_sort(events_.begin(), events_.end(), [](const auto& a, const auto& b) {
    return a.key != b.key ? a.key < b.key : a.begin && !b.begin;
  });
}

void FixDembreak::report_end(const event& e, bool count_energy,
                             const dembreak::contact_sink<int>& sink) {
  if (count_energy)
    energy_ += e.e_norm + e.e_tang;
  if (e.first.is_geometry() && e.second.is_geometry())
    return;
  for (const auto* b : {&e.first, &e.second})
    ends_ += b->is_particle() ? 1 : 0;
  sink(e);
}

void FixDembreak::process_events() {
  // In the order of their keys, whatever the order the pair style and the walls found them in
  // (SPEC §3–4, §9): a particle's events reach it in the same sequence on any number of ranks.
  sort_events();
  auto on_end = [&](const event& e) { model_->on_contact_end(store_, e); };
  const dembreak::contact_sink<int> to_model(on_end);
  try {
    for (const auto& q : events_)
      if (q.begin) {
        for (const auto* b : {&q.e.first, &q.e.second})
          begins_ += b->is_particle() ? 1 : 0;
        model_->on_contact_begin(store_, q.e);
      } else {
        report_end(q.e, q.count_energy, to_model);
      }
  } catch (const std::exception& ex) {
    error->one(FLERR, std::string("fix dembreak: ") + ex.what());
  }
  events_.clear();
}

bool FixDembreak::is_sibling_contact(int i, int j) {
  return body(i).is_particle() && model_->is_sibling_contact(store_, i, body(j));
}

double FixDembreak::sibling_scale(int i, int j) {
  return body(i).is_particle() ? model_->sibling_force_scale(store_, i, body(j)) : 1.0;
}

double FixDembreak::compression_share(int i, int j) {
  return body(i).is_particle() ? model_->compression_share(store_, i, body(j)) : 0.0;
}

void FixDembreak::initialise_new_atoms() {
  try {
    for (int i = 0; i < atom->nlocal; i++)
      if (type_material[static_cast<std::size_t>(atom->type[i])] >= 0 &&
          states[static_cast<std::size_t>(i)].uid == 0) // Ef on entry (SPEC §2), uid = atom ID
        model_->on_particle_created(store_, i, static_cast<std::uint64_t>(atom->tag[i]));
  } catch (const std::exception& e) {
    error->one(FLERR, std::string("fix dembreak: ") + e.what());
  }
}

void FixDembreak::setup_pre_force(int) {
  initialise_new_atoms();
  clear_works(); // then zero between steps (end_of_step)
  int any = 0, mine = 0;
  for (int i = 0; i < atom->nlocal && mine == 0; i++)
    mine = states[static_cast<std::size_t>(i)].sibling_group != 0 ? 1 : 0;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, world);
  siblings_exist_ = siblings_exist_ || any != 0;
  forward_uids_ = true; // the ghosts' order keys
  comm->forward_comm_fix(this, 2);
  forward_uids_ = false;
}

void FixDembreak::setup(int) {
  process_events(); // the contacts that began in the setup's force computation
  stash_queue();
  int mine = requeue() > 0 ? 1 : 0, any = 0;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, world);
  if (any != 0)
    next_reneighbor = update->ntimestep + 1; // queued before this run: break them in its first step
}

void FixDembreak::pre_force(int) {
  const bool rebuilt = neighbor->ago == 0;
  if (rebuilt)
    initialise_new_atoms(); // atoms other fixes inserted at this reneighbouring
  process_events();         // any left from the setup (a wall's, computed after setup())
  approach_step_ = -1;      // the loaders of this step are summed when asked (loaders_energy)
  // Ghosts' sibling groups for the model's answers (SPEC §9) and, for new ghosts, their uids
  // (order_key: a ghost keeps its atom and uid until the next reneighbouring).
  forward_uids_ = rebuilt;
  if (rebuilt || siblings_exist_)
    comm->forward_comm_fix(this, rebuilt ? 2 : 1);
  forward_uids_ = false;
}

void FixDembreak::end_of_step() {
  // SPEC §10: once per owned atom, its contacts' summed work of this step, then the step's
  // contact begins and ends (minidem's order). The model takes the work of the particles with
  // ≥ 2 contacts at the start of the step: the contact counts are still those here, since the
  // step's events wait for process_events and fix dembreak/discharge, which removes atoms, must
  // come after this fix.
  int at = -1; // the atom handed to the model, for an error (a NaN work names the atom)
  try {
    const bool net = uses_net_work();
    using dembreak_lammps::work_sum;
    const auto compress = [&](int i, double work, double signed_work) {
      at = i;
      model_->on_compression(
          store_, i, work, [this, i] { return loaders_energy(i); },
          net ? std::optional<double>(signed_work) : std::nullopt);
    };
    const int nlocal = atom->nlocal; // the model inserts and removes no atoms here
    // Each sum is read once and zeroed for the next step.
    if (ordered_sums_)
      for (int i = 0; i < nlocal; i++) {
        const auto q = std::exchange(fixed_works_[static_cast<std::size_t>(i)], fixed_work{});
        compress(i, work_sum::to(q.work), work_sum::to(q.net));
      }
    else
      for (int i = 0; i < nlocal; i++) {
        const auto w = std::exchange(works_[static_cast<std::size_t>(i)], step_work{});
        compress(i, w.work, w.net);
      }
  } catch (const std::exception& e) {
    error->one(FLERR, at < 0 ? std::string("fix dembreak: ") + e.what()
                             : fmt::format("fix dembreak: atom {}: {}", atom->tag[at], e.what()));
  }
  process_events();
  stash_queue();
  if (output->restart_flag != 0 && output->next_restart == update->ntimestep)
    save_motion(); // for the restart file written after this step
  int mine = model_->pending() > 0 ? 1 : 0, any = 0;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, world);
  if (any != 0)
    next_reneighbor = update->ntimestep + 1; // break them in the next pre_exchange
}

double FixDembreak::loaders_energy(int i) {
  if (approach_step_ != update->ntimestep) {
    std::fill(approach_.begin(), approach_.begin() + atom->nlocal,
              dembreak::compression::approach{});
    pair_->add_loaders(approach_.data());
    for (const auto* w : walls_)
      w->add_loaders(approach_.data());
    approach_step_ = update->ntimestep;
  }
  return approach_[static_cast<std::size_t>(i)].kinetic_energy();
}

void FixDembreak::setup_pre_exchange() {
  // The forces of the restart file just read continue the run that wrote it, if nothing moved
  // or went since (the setup's would take full-step velocities in the damping, SPEC §13).
  int mine = 1, all = 0;
  for (int i = 0; i < atom->nlocal; i++)
    mine = mine != 0 && same_motion(i) ? 1 : 0;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, world);
  if (replay_) {
    std::string why;
    if (all == 0)
      why = "atoms moved since the file was written (or it holds no forces)";
    else if (atom->natoms != restart_natoms_)
      why = "atoms were added or deleted";
    else if (fixes() != restart_fixes_)
      why = "the fixes differ from those of the run that wrote it (" + restart_fixes_ + ")";
    else if (integrator_first_)
      why = "an integrator's fix is defined before fix dembreak";
    replay_ = why.empty() && update->nsteps > 0;
    if (!why.empty())
      error->warning(FLERR, "fix dembreak: the run after read_restart starts from the setup's "
                            "forces, not the restart file's: " +
                                why);
  }
  if (!replay_) {
    for (auto& m : motion_)
      m.valid = false;
    motion_saved_ = false;
  }
  // A run of steps breaks the queued particles in its first step's pre_exchange, as one run
  // through the same step would; `run 0` has no step, so its setup breaks them.
  inserted_at_setup_ = update->nsteps == 0 && break_pending_anywhere();
}

void FixDembreak::initial_integrate(int) {
  // Before the integrator's first kick: the restart file's forces, if they continue the run. A
  // motion saved for a restart output is stale now (and need not migrate).
  if (!motion_saved_)
    return;
  for (int i = 0; i < atom->nlocal; i++) {
    auto& m = motion_[static_cast<std::size_t>(i)];
    if (replay_) {
      std::copy_n(m.force, 3, atom->f[i]);
      std::copy_n(m.torque, 3, atom->torque[i]);
    }
    m.valid = false;
  }
  replay_ = motion_saved_ = false;
}

void FixDembreak::save_motion() {
  for (int i = 0; i < atom->nlocal; i++) {
    auto& m = motion_[static_cast<std::size_t>(i)];
    std::copy_n(atom->x[i], 3, m.x);
    std::copy_n(atom->v[i], 3, m.v);
    std::copy_n(atom->omega[i], 3, m.omega);
    std::copy_n(atom->f[i], 3, m.force);
    std::copy_n(atom->torque[i], 3, m.torque);
    m.valid = true;
  }
  motion_saved_ = true;
}

std::string FixDembreak::fixes() const {
  std::string list;
  for (int k = 0; k < modify->nfix; k++)
    list += std::string(k > 0 ? " " : "") + modify->fix[k]->id + ":" + modify->fix[k]->style;
  return list;
}

bool FixDembreak::same_motion(int i) const {
  const auto& m = motion_[static_cast<std::size_t>(i)];
  return m.valid && std::equal(m.x, m.x + 3, atom->x[i]) && std::equal(m.v, m.v + 3, atom->v[i]) &&
         std::equal(m.omega, m.omega + 3, atom->omega[i]);
}

double FixDembreak::elapsed() const {
  return time_offset_ + update->atime +
         static_cast<double>(update->ntimestep - update->atimestep) * update->dt;
}

void FixDembreak::stash_queue() {
  for (const auto& p : model_->queue())
    queued_[static_cast<std::size_t>(p.id)] = p;
}

std::size_t FixDembreak::requeue() {
  // The queued atoms where they are now (sorted, migrated or read from a restart file since).
  std::vector<model_type::pending_break> queue;
  for (int i = 0; i < atom->nlocal; i++)
    if (states[static_cast<std::size_t>(i)].pending) {
      queue.push_back(queued_[static_cast<std::size_t>(i)]);
      queue.back().id = i;
    }
  try {
    model_->set_queue(store_, std::move(queue));
  } catch (const std::exception& e) {
    error->one(FLERR, std::string("fix dembreak: ") + e.what());
  }
  return model_->pending();
}

void FixDembreak::pre_exchange() {
  break_pending_anywhere();
}

bool FixDembreak::break_pending_anywhere() {
  int mine = requeue() > 0 ? 1 : 0, any = 0;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, world);
  if (any != 0)
    break_pending();
  return any != 0;
}

bool FixDembreak::close(std::span<const int> ids, dembreak::contact_sink<int> sink) {
  // Every rank learns which atoms go (by tag), then ends its atoms' sides of their contacts: a
  // partner that breaks in turn is closed in the next round (the model runs the rounds).
  const tagint* tag = atom->tag;
  std::vector<double> tags;
  for (const int i : ids)
    tags.push_back(static_cast<double>(tag[i]));
  std::vector<double> all = dembreak_lammps::gather_rows(world, tags);
  int count = static_cast<int>(all.size());
  MPI_Bcast(&count, 1, MPI_INT, 0, world);
  if (count == 0)
    return false;
  all.resize(static_cast<std::size_t>(count));
  MPI_Bcast(all.data(), count, MPI_DOUBLE, 0, world);
  std::vector<tagint> going(all.begin(), all.end());
  std::sort(going.begin(), going.end());
  const auto goes = [&](int k) { return std::binary_search(going.begin(), going.end(), tag[k]); };

  NeighList* list = pair_->list;
  FixNeighHistory* history = pair_->neigh_history();
  // A rank without atoms may have no per-pair history yet; it still joins every collective.
  const bool pairs = list != nullptr && history != nullptr && history->firstflag != nullptr;
  double** x = atom->x;
  const int nlocal = atom->nlocal;
  // The ends go to `sink` in the order of their keys (a partner of two going atoms is damaged
  // by them in the same sequence on any number of ranks), after all are found.
  std::vector<queued_event> ends;
  for (int ii = 0; pairs && ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    int* touch = history->firstflag[i];
    double* values = history->firstvalue[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      if (touch[jj] == 0)
        continue;
      const int j = list->firstneigh[i][jj] & NEIGHMASK;
      if (!goes(i) && !goes(j))
        continue;
      double* slot = &values[PairGranularDembreak::history_size * jj];
      Eigen::Vector3d n(x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]);
      event e{.first = body(i), .second = body(j)};
      e.e_norm = std::max(slot[9], 0.0);
      e.e_tang = std::max(slot[10], 0.0);
      e.normal = n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d(0, 0, 1);
      e.overlap = std::max(slot[11] - slot[12], 0.0);
      ends.push_back({e, false, j < nlocal || tag[i] < tag[j], pair_key(i, j)});
      touch[jj] = 0; // and the slot cleared, as the pair style does at a contact's end
      std::fill_n(slot, PairGranularDembreak::history_size, 0.0);
    }
  }
  for (const int i : ids)
    for (auto* w : walls_)
      if (const auto e = w->close_contact(i))
        ends.push_back({*e, false, true, wall_key(i, w)});
  std::stable_sort(ends.begin(), ends.end(),
                   [](const auto& a, const auto& b) { return a.key < b.key; });
  for (const auto& q : ends)
    report_end(q.e, q.count_energy, sink);
  return true;
}

void FixDembreak::break_pending() {
  const dembreak::breakage_plan<int>* plan = nullptr;
  try {
    model_->set_time(elapsed());
    plan = &model_->break_pending(store_, *this); // SPEC §5–9, the cascade through close()
  } catch (const std::exception& e) {
    error->one(FLERR, std::string("fix dembreak: ") + e.what());
  }
  // The plan: fragments in (each of its parent's type, image and group), then parents out.
  Atom* a = atom;
  for (const auto& f : plan->fragments) {
    const int p = f.parent;
    double coord[3] = {f.position[0], f.position[1], f.position[2]};
    a->avec->create_atom(a->type[p], coord); // tag 0: set by tag_extend afterwards
    const int n = a->nlocal - 1;
    a->radius[n] = 0.5 * f.diameter;
    a->rmass[n] = f.mass;
    for (int k = 0; k < 3; k++) {
      a->v[n][k] = f.velocity[k];
      a->omega[n][k] = f.angular_velocity[k];
    }
    a->image[n] = a->image[p];
    a->mask[n] = a->mask[p];
    modify->create_attribute(n); // other fixes' per-atom defaults (no contact history)
    states[static_cast<std::size_t>(n)] = f.state;
    for (auto* d : discharges_)
      d->inherit(n, p);
  }
  broken_ += static_cast<double>(plan->removals.size());
  fragments_ += static_cast<double>(plan->fragments.size());

  // New IDs above every ID now present (parents included, so none is reused in this step).
  atom->tag_extend();
  std::vector<int> removed(plan->removals.begin(), plan->removals.end());
  std::sort(removed.begin(), removed.end(), std::greater<>());
  for (const int i : removed) {
    atom->avec->copy(atom->nlocal - 1, i, 1); // moves every fix's per-atom data too
    atom->nlocal--;
  }
  // natoms by the change, so that LAMMPS still notices atoms lost through open boundaries.
  bigint change =
      static_cast<bigint>(plan->fragments.size()) - static_cast<bigint>(plan->removals.size());
  bigint total_change = 0;
  MPI_Allreduce(&change, &total_change, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  atom->natoms += total_change;
  atom->nghost = 0;
  if (atom->map_style != Atom::MAP_NONE) {
    atom->map_init();
    atom->map_set();
  }
  long local = static_cast<long>(removed.size()), total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_LONG, MPI_SUM, world);
  if (total > 0)
    siblings_exist_ = true;
}

double FixDembreak::compute_vector(int n) {
  if (vector_step_ != update->ntimestep) {
    vector_step_ = update->ntimestep;
    const auto t = model_->ledger().totals();
    double open = 0.0;
    for (int i = 0; i < atom->nlocal; i++)
      if (type_material[static_cast<std::size_t>(atom->type[i])] >= 0)
        open += states[static_cast<std::size_t>(i)].contacts;
    double live = static_cast<double>(pair_ != nullptr ? pair_->count_overlaps() : 0);
    for (const auto* w : walls_)
      live += static_cast<double>(w->count_overlaps());
    const double local[12] = {
        broken_,  fragments_, t.parent, t.fragments,
        t.banked, t.lost,     energy_,  static_cast<double>(model_->log().damages.size()),
        begins_,  ends_,      open,     live};
    double sum[12];
    MPI_Allreduce(local, sum, 12, MPI_DOUBLE, MPI_SUM, world);
    const double parent = sum[2];
    vector_[0] = sum[0];
    vector_[1] = sum[1];
    vector_[2] = sum[4];
    vector_[3] = sum[5];
    vector_[4] = parent > 0.0 ? std::abs(parent - sum[3] - sum[4] - sum[5]) / parent : 0.0;
    vector_[5] = sum[8];
    vector_[6] = sum[9];
    vector_[7] = sum[10];
    vector_[8] = sum[11];
    vector_[9] = sum[6];
    vector_[10] = sum[7];
  }
  return vector_[n];
}

void FixDembreak::post_run() {
  inserted_at_setup_ = false; // setups without setup_pre_exchange (run every, minimize) follow
  save_motion();              // for a restart file written now
  if (!prefix_.empty())
    write_files();
}

void FixDembreak::write_files() {
  // Particles, sorted by uid: identical for any number of ranks when the physics is (SPEC §11).
  constexpr int pw = 8;
  std::vector<double> rows;
  for (int i = 0; i < atom->nlocal; i++) {
    const auto& s = states[static_cast<std::size_t>(i)];
    rows.insert(rows.end(),
                {from_bits(s.uid), static_cast<double>(atom->type[i]), 2.0 * atom->radius[i],
                 atom->rmass[i], s.fracture_energy, atom->x[i][0], atom->x[i][1], atom->x[i][2]});
  }
  std::vector<double> all = dembreak_lammps::gather_rows(world, rows);
  constexpr int bw = 16;
  std::vector<double> brows;
  for (const auto& b : model_->log().breakages)
    brows.insert(brows.end(), {from_bits(b.uid), static_cast<double>(b.material), b.size, b.mass,
                               b.e_ef, b.t10, static_cast<double>(b.fragments), b.mass_error,
                               b.rule == dembreak::breakage_rule::impact ? 0.0 : 1.0,
                               b.max_sibling_overlap, b.sibling_energy, b.table_t10,
                               static_cast<double>(b.family), b.time, b.absorbed, b.capacity});
  std::vector<double> ball = dembreak_lammps::gather_rows(world, brows);
  constexpr int dw = 4;
  std::vector<double> drows;
  for (const auto& d : model_->log().damages)
    drows.insert(drows.end(), {from_bits(d.uid), d.ratio, d.damage, d.fracture_energy});
  std::vector<double> dall = dembreak_lammps::gather_rows(world, drows);
  if (comm->me != 0)
    return;
  // By uid, then by the last column descending (a damaged particle's Ef only falls: its damages
  // in the order they happened), then by the other columns (damages too small to change Ef: in
  // the same order whichever rank logged them).
  const auto sorted = [](const std::vector<double>& v, int w) {
    const auto n = static_cast<std::size_t>(w);
    std::vector<std::size_t> order(v.size() / n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      const auto ua = to_bits(v[a * n]), ub = to_bits(v[b * n]);
      if (ua != ub)
        return ua < ub;
      if (v[a * n + n - 1] != v[b * n + n - 1])
        return v[a * n + n - 1] > v[b * n + n - 1];
      return std::lexicographical_compare(&v[a * n + 1], &v[a * n + n - 1], &v[b * n + 1],
                                          &v[b * n + n - 1]);
    });
    return order;
  };
  std::ofstream p(prefix_ + ".particles.csv");
  p.precision(17);
  p << "uid,type,diameter,mass,fracture_energy,x,y,z\n";
  for (const auto r : sorted(all, pw)) {
    const double* v = &all[r * pw];
    p << to_bits(v[0]) << ',' << static_cast<int>(v[1]);
    for (int k = 2; k < pw; k++)
      p << ',' << v[k];
    p << '\n';
  }
  std::ofstream b(prefix_ + ".breakages.csv");
  b.precision(17);
  b << "uid,material,size,mass,e_ef,t10,fragments,mass_error,rule,max_sibling_overlap,"
       "sibling_energy,table_t10,family,time,e_absorbed,capacity\n";
  for (const auto r : sorted(ball, bw)) {
    const double* v = &ball[r * bw];
    b << to_bits(v[0]) << ',' << static_cast<int>(v[1]) << ',' << v[2] << ',' << v[3] << ',' << v[4]
      << ',' << v[5] << ',' << static_cast<int>(v[6]) << ',' << v[7] << ','
      << (v[8] == 0.0 ? "impact" : "compression") << ',' << v[9] << ',' << v[10] << ',' << v[11]
      << ',' << static_cast<long>(v[12]) << ',' << v[13] << ',' << v[14] << ',' << v[15] << '\n';
  }
  std::ofstream d(prefix_ + ".damages.csv");
  d.precision(17);
  d << "uid,ratio,damage,fracture_energy\n";
  for (const auto r : sorted(dall, dw)) {
    const double* v = &dall[r * dw];
    d << to_bits(v[0]) << ',' << v[1] << ',' << v[2] << ',' << v[3] << '\n';
  }
}

// --- per-atom state: growth, migration, restart, ghosts -----------------------------------------

void FixDembreak::grow_arrays(int nmax) {
  states.resize(static_cast<std::size_t>(nmax));
  queued_.resize(static_cast<std::size_t>(nmax));
  motion_.resize(static_cast<std::size_t>(nmax));
  size_works(nmax);
  approach_.resize(static_cast<std::size_t>(nmax));
}

void FixDembreak::size_works(int nmax) {
  const auto n = static_cast<std::size_t>(nmax);
  works_.resize(ordered_sums_ ? 0 : n);
  fixed_works_.resize(ordered_sums_ ? n : 0);
}

void FixDembreak::clear_works() {
  std::fill(fixed_works_.begin(), fixed_works_.end(), fixed_work{});
  std::fill(works_.begin(), works_.end(), step_work{});
}

void FixDembreak::copy_arrays(int i, int j, int) {
  states[static_cast<std::size_t>(j)] = states[static_cast<std::size_t>(i)];
  queued_[static_cast<std::size_t>(j)] = queued_[static_cast<std::size_t>(i)];
  motion_[static_cast<std::size_t>(j)] = motion_[static_cast<std::size_t>(i)];
}

void FixDembreak::set_arrays(int i) {
  states[static_cast<std::size_t>(i)] = {};
  motion_[static_cast<std::size_t>(i)].valid = false;
}

int FixDembreak::pack_atom(int i, double* buf, bool motion) const {
  // The state, whether the motion follows, the queued breakage if queued, the motion.
  const auto& s = states[static_cast<std::size_t>(i)];
  pack_state(s, buf);
  int n = state_size;
  buf[n++] = motion ? 1.0 : 0.0;
  if (s.pending) {
    pack_queued(queued_[static_cast<std::size_t>(i)], buf + n);
    n += queued_size;
  }
  if (motion) {
    const auto& m = motion_[static_cast<std::size_t>(i)];
    for (const double* part : {m.x, m.v, m.omega, m.force, m.torque})
      for (int k = 0; k < 3; k++)
        buf[n++] = part[k];
  }
  return n;
}

int FixDembreak::unpack_atom(int i, const double* buf) {
  auto& s = states[static_cast<std::size_t>(i)];
  s = unpack_state(buf);
  int n = state_size;
  const bool motion = buf[n++] != 0.0;
  if (s.pending) {
    queued_[static_cast<std::size_t>(i)] = unpack_queued(buf + n, s.uid);
    n += queued_size;
  }
  auto& m = motion_[static_cast<std::size_t>(i)];
  m.valid = motion;
  if (motion)
    for (double* part : {m.x, m.v, m.omega, m.force, m.torque})
      for (int k = 0; k < 3; k++)
        part[k] = buf[n++];
  return n;
}

int FixDembreak::pack_exchange(int i, double* buf) {
  return pack_atom(i, buf, motion_[static_cast<std::size_t>(i)].valid);
}

int FixDembreak::unpack_exchange(int nlocal, double* buf) {
  return unpack_atom(nlocal, buf);
}

int FixDembreak::pack_restart(int i, double* buf) {
  buf[0] = 1 + pack_atom(i, buf + 1, restart_forces_ && same_motion(i));
  return static_cast<int>(buf[0]);
}

void FixDembreak::unpack_restart(int nlocal, int nth) {
  double** extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++)
    m += static_cast<int>(extra[nlocal][m]);
  unpack_atom(nlocal, &extra[nlocal][m + 1]);
  replay_ = motion_saved_ = restart_forces_;
}

int FixDembreak::size_restart(int i) {
  return 1 + state_size + 1 + (states[static_cast<std::size_t>(i)].pending ? queued_size : 0) +
         (restart_forces_ && same_motion(i) ? motion_size : 0);
}

namespace {
constexpr char restart_kind[] = "dembreak.lammps.fix_dembreak";
}

void FixDembreak::write_restart(FILE* fp) {
  // The model's state of every rank (its fingerprint, ledger, fines bank, event log, time), and
  // the fix's counters summed; the queued breakages travel with their atoms (pack_restart).
  namespace ck = dembreak::io::checkpoint;
  std::ostringstream mine;
  model_->save_state(mine);
  const std::string bytes = mine.str();
  const int count = static_cast<int>(bytes.size());
  std::vector<int> counts(static_cast<std::size_t>(comm->nprocs)), offsets(counts.size(), 0);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  std::string all;
  if (comm->me == 0) {
    std::partial_sum(counts.begin(), counts.end() - 1, offsets.begin() + 1);
    all.resize(static_cast<std::size_t>(offsets.back() + counts.back()));
  }
  MPI_Gatherv(bytes.data(), count, MPI_CHAR, all.data(), counts.data(), offsets.data(), MPI_CHAR, 0,
              world);
  const double local[5] = {broken_, fragments_, energy_, begins_, ends_};
  double sum[5];
  MPI_Reduce(local, sum, 5, MPI_DOUBLE, MPI_SUM, 0, world);
  if (comm->me != 0)
    return;
  ck::file f;
  ck::writer w;
  for (const double x : sum)
    w.f64(x);
  w.f64(elapsed());
  w.value(static_cast<std::int64_t>(atom->natoms));
  w.text(fixes());
  f.add("counters", w);
  w = {};
  w.u64(counts.size());
  f.add("ranks", w);
  for (std::size_t k = 0; k < counts.size(); k++)
    f.add_bytes("model " + std::to_string(k), all.substr(static_cast<std::size_t>(offsets[k]),
                                                         static_cast<std::size_t>(counts[k])));
  std::ostringstream out;
  ck::write_file(out, restart_kind, f);
  const std::string file = out.str();
  // LAMMPS's global section: its size, then (a u64 length and) the checkpoint.
  const std::uint64_t length = file.size();
  const int size = static_cast<int>(sizeof(length) + file.size());
  std::fwrite(&size, sizeof(int), 1, fp);
  std::fwrite(&length, sizeof(length), 1, fp);
  std::fwrite(file.data(), 1, file.size(), fp);
}

void FixDembreak::restart(char* buf) {
  // Rank 0 takes the whole model state: rank 0's of the run that wrote it, then every other
  // rank's added (the ledger, the fines bank and the event log are sums over the ranks).
  namespace ck = dembreak::io::checkpoint;
  std::string message;
  if (std::memcmp(buf + sizeof(std::uint64_t), ck::magic, sizeof(ck::magic)) != 0)
    message = "the restart file's state of fix " + std::string(id) +
              " is not a dembreak checkpoint (written by another version of the plugin?)";
  else if (comm->me == 0) {
    std::uint64_t length = 0;
    std::memcpy(&length, buf, sizeof(length));
    try {
      std::istringstream in(std::string(buf + sizeof(length), length));
      const std::string source = "restart file, fix " + std::string(id);
      const auto f = ck::read_file(in, source, restart_kind);
      auto r = f.section("counters");
      double c[5];
      for (double& x : c)
        x = r.f64();
      time_offset_ = r.f64();
      restart_natoms_ = r.value<std::int64_t>();
      restart_fixes_ = r.text();
      r.finish();
      r = f.section("ranks");
      const auto ranks = r.u64();
      r.finish();
      for (std::uint64_t k = 0; k < ranks; k++) {
        std::istringstream model(f.bytes("model " + std::to_string(k)));
        const std::string from = source + ", rank " + std::to_string(k);
        if (k == 0)
          model_->load_state(model, from);
        else
          model_->merge_state(model, from);
      }
      model_->set_queue(store_, {}); // the queued atoms bring their entries (unpack_restart)
      broken_ += c[0], fragments_ += c[1], energy_ += c[2], begins_ += c[3], ends_ += c[4];
    } catch (const std::exception& e) {
      message = e.what();
    }
  }
  MPI_Bcast(&time_offset_, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&restart_natoms_, 1, MPI_LMP_BIGINT, 0, world);
  int length = static_cast<int>(restart_fixes_.size());
  MPI_Bcast(&length, 1, MPI_INT, 0, world);
  restart_fixes_.resize(static_cast<std::size_t>(length));
  MPI_Bcast(restart_fixes_.data(), length, MPI_CHAR, 0, world);
  int n = static_cast<int>(message.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, world);
  message.resize(static_cast<std::size_t>(n));
  MPI_Bcast(message.data(), n, MPI_CHAR, 0, world);
  if (n > 0)
    error->all(FLERR, "fix dembreak: " + message);
}

int FixDembreak::pack_forward_comm(int n, int* list, double* buf, int, int*) {
  int m = 0;
  for (int k = 0; k < n; k++) {
    const auto& s = states[static_cast<std::size_t>(list[k])];
    buf[m++] = from_bits(s.sibling_group);
    if (forward_uids_)
      buf[m++] = from_bits(s.uid);
  }
  return m;
}

void FixDembreak::unpack_forward_comm(int n, int first, double* buf) {
  int m = 0;
  for (int k = 0; k < n; k++) {
    auto& s = states[static_cast<std::size_t>(first + k)];
    s.sibling_group = to_bits(buf[m++]);
    if (forward_uids_)
      s.uid = to_bits(buf[m++]);
  }
}

double FixDembreak::memory_usage() {
  return static_cast<double>(states.size() * sizeof(dembreak::particle_state));
}
