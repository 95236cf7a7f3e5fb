// fix dembreak/wall (see the header).
#include "fix_dembreak_wall.h"

#include "fix_dembreak.h"
#include "pair_granular_dembreak.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

#include <dembreak/host/hertz_mindlin.hpp>

#include "history_slots.h"

#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
using namespace FixConst;
namespace law = dembreak::host::hertz_mindlin;
using vec3 = dembreak::host::vec3;

FixDembreakWall::FixDembreakWall(LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  if (narg != 10)
    error->all(FLERR, "fix dembreak/wall: ID group dembreak/wall xplane|yplane|zplane lo|hi POS Y "
                      "nu e mu");
  const std::string plane = arg[3];
  if (plane == "xplane")
    axis_ = 0;
  else if (plane == "yplane")
    axis_ = 1;
  else if (plane == "zplane")
    axis_ = 2;
  else
    error->all(FLERR, "fix dembreak/wall: unknown plane " + plane);
  const std::string side = arg[4];
  if (side != "lo" && side != "hi")
    error->all(FLERR, "fix dembreak/wall: side must be lo or hi");
  side_ = side == "lo" ? 1.0 : -1.0;
  position_ = utils::numeric(FLERR, arg[5], false, lmp);
  youngs_ = utils::numeric(FLERR, arg[6], false, lmp);
  poisson_ = utils::numeric(FLERR, arg[7], false, lmp);
  restitution_ = utils::numeric(FLERR, arg[8], false, lmp);
  friction_ = utils::numeric(FLERR, arg[9], false, lmp);
  if (!(youngs_ > 0.0 && poisson_ > -1.0 && poisson_ < 0.5 && restitution_ > 0.0 &&
        restitution_ <= 1.0 && friction_ >= 0.0))
    error->all(FLERR, "fix dembreak/wall: need Y > 0, -1 < nu < 0.5, 0 < e <= 1, mu >= 0");

  scalar_flag = 1;
  extscalar = 1;
  global_freq = 1;
  restart_peratom = 1;
  create_attribute = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++)
    set_arrays(i);
}

FixDembreakWall::~FixDembreakWall() {
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
}

int FixDembreakWall::setmask() {
  return POST_FORCE;
}

void FixDembreakWall::init() {
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag)
    error->all(FLERR, "fix dembreak/wall requires atom_style sphere");
  const int ifix = modify->find_fix_by_style("^dembreak$");
  fix_ = ifix >= 0 ? dynamic_cast<FixDembreak*>(modify->fix[ifix]) : nullptr;
  if (fix_ != nullptr)
    fix_->add_wall(this);
  // E*, G* of each particle type against the wall (SPEC §13), the particle's constants from its
  // pair_coeff of pair granular/dembreak.
  auto* pair = dynamic_cast<PairGranularDembreak*>(force->pair_match("granular/dembreak", 1));
  if (pair == nullptr)
    error->all(FLERR, "fix dembreak/wall requires pair_style granular/dembreak");
  constants_.clear();
  for (int t = 0; t <= atom->ntypes; t++)
    constants_.push_back(
        t == 0 ? law::pair_constants{}
               : law::pair_constants::make({pair->type_youngs(t), pair->type_poisson(t)},
                                           {youngs_, poisson_}, restitution_, friction_));
}

void FixDembreakWall::setup(int vflag) {
  post_force(vflag);
}

double FixDembreakWall::gap(int i) const {
  return side_ * (atom->x[i][axis_] - position_);
}

void FixDembreakWall::post_force(int) {
  double** v = atom->v;
  double** f = atom->f;
  double** omega = atom->omega;
  double** torque = atom->torque;
  const double* radius = atom->radius;
  const double* rmass = atom->rmass;
  const int* mask = atom->mask;
  const double dt = update->dt;
  // A wall: E* and G* with the wall's constants, R → ∞, m → ∞ (SPEC §13).
  vec3 n = vec3::Zero();
  n[axis_] = side_; // from the wall to the particle
  const double k_wall = youngs_ / (1.0 - poisson_ * poisson_);
  using event = FixDembreak::event;
  const bool setup = update->setupflag != 0;
  // This step's compression work per atom (SPEC §10), summed with the pair style's; none in setup.
  double* work = fix_ != nullptr && !setup ? fix_->compression_work() : nullptr;

  const auto wall = FixDembreak::body_type::geometry(k_wall);
  // The contacts go through the contact law eight at a time (the host kit's hertz_mindlin::batch).
  law::batch lanes{};
  int atoms[law::batch::lanes];
  int loaded = 0;
  // A run's setup is no time step: contacts open and close, forces come from the stored
  // state, but δ_t and the energies do not advance (dt = 0). Contacts that begin in the setup
  // are real (their history is stored) unless the setup inserted fragments (as the pair style).
  const bool baseline = FixDembreak::placement_baseline(fix_, setup);
  const auto finish = [&] {
    law::evaluate(lanes, setup ? 0.0 : dt, baseline);
    for (int l = 0; l < loaded; l++) {
      const int i = atoms[l];
      double* s = &slots_[static_cast<std::size_t>(i) * slot_size];
      const bool touching = s[slot_size - 1] != 0.0;
      if (lanes.touching[l] == 0.0) { // the contact ends (SPEC §11)
        const double e_norm = std::max(lanes.e_norm[l], 0.0);
        const double e_tang = std::max(lanes.e_tang[l], 0.0);
        energy_ += e_norm + e_tang;
        if (fix_ != nullptr) {
          event e{.first = fix_->body(i), .second = wall, .e_norm = e_norm, .e_tang = e_tang};
          e.normal = n;
          fix_->end(e, true);
        }
        std::memset(s, 0, sizeof(double) * slot_size);
        continue;
      }
      if (!touching && fix_ != nullptr)
        fix_->begin({.first = fix_->body(i), .second = wall, .normal = n});
      if (!setup || !touching)
        dembreak_lammps::store_lane(lanes, l, s);
      s[slot_size - 1] = 1.0;
      if (work != nullptr && lanes.share_i[l] > 0.0) { // SPEC §10: the whole overlap
        work[i] += lanes.work_i[l];
        fix_->compression_approach()[i].add_prescribed(lanes.closing[l]); // a fixed wall
      }
      for (int k = 0; k < 3; ++k) {
        f[i][k] += lanes.force[k][l];
        torque[i][k] -= radius[i] * lanes.lever[k][l];
      }
    }
    loaded = 0;
  };

  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit))
      continue;
    const double* s = &slots_[static_cast<std::size_t>(i) * slot_size];
    const double overlap = radius[i] - gap(i);
    const bool touching = s[slot_size - 1] != 0.0;
    if (overlap <= 0.0 && !touching)
      continue;
    const int l = loaded;
    lanes.load_body(l, constants_[atom->type[i]], n, overlap, radius[i], rmass[i],
                    vec3(v[i][0], v[i][1], v[i][2]),
                    radius[i] * vec3(omega[i][0], omega[i][1], omega[i][2]));
    lanes.share_i[l] = work != nullptr ? fix_->wall_share(atom->type[i]) : 0.0;
    lanes.share_j[l] = 0.0;
    lanes.load_history(l, dembreak_lammps::load_history(s, touching));
    atoms[l] = i;
    if (++loaded == law::batch::lanes)
      finish();
  }
  if (loaded > 0)
    finish();
}

double FixDembreakWall::compute_scalar() {
  double total = 0.0;
  MPI_Allreduce(&energy_, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  return total;
}

long FixDembreakWall::count_overlaps() const {
  long count = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && atom->radius[i] - gap(i) > 0.0 &&
        (fix_ == nullptr || fix_->body(i).is_particle()))
      count++;
  return count;
}

void FixDembreakWall::close_contact(int i, const dembreak::contact_sink<int>& sink) {
  double* s = &slots_[static_cast<std::size_t>(i) * slot_size];
  if (s[slot_size - 1] == 0.0)
    return;
  vec3 n = vec3::Zero();
  n[axis_] = side_;
  FixDembreak::event e{.first = fix_->body(i),
                       .second =
                           FixDembreak::body_type::geometry(youngs_ / (1.0 - poisson_ * poisson_)),
                       .e_norm = std::max(s[9], 0.0),
                       .e_tang = std::max(s[10], 0.0),
                       .normal = n,
                       .overlap = std::max(s[11] - s[12], 0.0)};
  energy_ += e.e_norm + e.e_tang;
  fix_->report_end(e, true, sink);
  std::memset(s, 0, sizeof(double) * slot_size);
}

void FixDembreakWall::grow_arrays(int nmax) {
  slots_.resize(static_cast<std::size_t>(nmax) * slot_size, 0.0);
}

void FixDembreakWall::copy_arrays(int i, int j, int) {
  std::memcpy(&slots_[static_cast<std::size_t>(j) * slot_size],
              &slots_[static_cast<std::size_t>(i) * slot_size], sizeof(double) * slot_size);
}

void FixDembreakWall::set_arrays(int i) {
  std::memset(&slots_[static_cast<std::size_t>(i) * slot_size], 0, sizeof(double) * slot_size);
}

int FixDembreakWall::pack_exchange(int i, double* buf) {
  std::memcpy(buf, &slots_[static_cast<std::size_t>(i) * slot_size], sizeof(double) * slot_size);
  return slot_size;
}

int FixDembreakWall::unpack_exchange(int nlocal, double* buf) {
  std::memcpy(&slots_[static_cast<std::size_t>(nlocal) * slot_size], buf,
              sizeof(double) * slot_size);
  return slot_size;
}

int FixDembreakWall::pack_restart(int i, double* buf) {
  buf[0] = slot_size + 1;
  std::memcpy(buf + 1, &slots_[static_cast<std::size_t>(i) * slot_size],
              sizeof(double) * slot_size);
  return slot_size + 1;
}

void FixDembreakWall::unpack_restart(int nlocal, int nth) {
  double** extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++)
    m += static_cast<int>(extra[nlocal][m]);
  std::memcpy(&slots_[static_cast<std::size_t>(nlocal) * slot_size], &extra[nlocal][m + 1],
              sizeof(double) * slot_size);
}

double FixDembreakWall::memory_usage() {
  return static_cast<double>(slots_.size() * sizeof(double));
}
