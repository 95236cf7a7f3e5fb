// pair_style granular/dembreak (see the header).
#include "pair_granular_dembreak.h"

#include "fix_dembreak.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <dembreak/host/hertz_mindlin.hpp>

#include "history_slots.h"

#include <algorithm>
#include <cmath>
#include <compare>
#include <cstdint>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;
namespace law = dembreak::host::hertz_mindlin;
using vec3 = dembreak::host::vec3;

namespace {

const char* const history_id = "NEIGH_HISTORY_GRDB";

} // namespace

PairGranularDembreak::PairGranularDembreak(LAMMPS* lmp) : Pair(lmp) {
  single_enable = 0;
  no_virial_fdotr_compute = 1;
  finitecutflag = 1;
  restartinfo = 0;
  beyond_contact = 1;              // keep a contact's history until the pair style closes it
  nondefault_history_transfer = 1; // energies are not negated for the partner atom
  // The history fix must precede fix dembreak (its pre_exchange runs first): a placeholder now,
  // replaced in init_style, keeps its place in the fix list.
  modify->add_fix(std::string(history_id) + "_DUMMY all DUMMY");
}

PairGranularDembreak::~PairGranularDembreak() {
  if (modify->find_fix(std::string(history_id) + "_DUMMY") >= 0)
    modify->delete_fix(std::string(history_id) + "_DUMMY");
  else if (modify->find_fix(history_id) >= 0)
    modify->delete_fix(history_id);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

void PairGranularDembreak::allocate() {
  allocated = 1;
  const int n = atom->ntypes;
  ntypes_ = n;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++)
      setflag[i][j] = 0;
  coeffs_.assign(static_cast<std::size_t>((n + 1) * (n + 1)), coefficients{});
  youngs_.assign(static_cast<std::size_t>(n + 1), 0.0);
  poisson_.assign(static_cast<std::size_t>(n + 1), 0.0);
  maxrad_.assign(static_cast<std::size_t>(n + 1), 0.0);
}

void PairGranularDembreak::settings(int narg, char** arg) {
  if (narg > 1 || (narg == 1 && strcmp(arg[0], "ordered") != 0))
    error->all(FLERR, fmt::format("pair_style granular/dembreak: unknown setting '{}'; valid: "
                                  "none or 'ordered' (order-independent force sums)",
                                  narg > 0 ? arg[narg - 1] : ""));
  ordered_ = narg == 1;
}

void PairGranularDembreak::coeff(int narg, char** arg) {
  if (narg != 6 && narg != 8)
    error->all(FLERR, "pair_coeff I J Y nu e mu  or  pair_coeff I J Yi nui Yj nuj e mu");
  if (!allocated)
    allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double yi = utils::numeric(FLERR, arg[2], false, lmp);
  const double nui = utils::numeric(FLERR, arg[3], false, lmp);
  const double yj = narg == 8 ? utils::numeric(FLERR, arg[4], false, lmp) : yi;
  const double nuj = narg == 8 ? utils::numeric(FLERR, arg[5], false, lmp) : nui;
  const double e = utils::numeric(FLERR, arg[narg - 2], false, lmp);
  const double mu = utils::numeric(FLERR, arg[narg - 1], false, lmp);
  if (!(yi > 0.0 && yj > 0.0 && nui > -1.0 && nui < 0.5 && nuj > -1.0 && nuj < 0.5))
    error->all(FLERR, "pair granular/dembreak: need Y > 0 and -1 < nu < 0.5");
  if (!(e > 0.0 && e <= 1.0 && mu >= 0.0))
    error->all(FLERR, "pair granular/dembreak: need 0 < e <= 1 and mu >= 0");
  const auto c = law::pair_constants::make({yi, nui}, {yj, nuj}, e, mu);
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = std::max(jlo, i); j <= jhi; j++) {
      coeffs_[static_cast<std::size_t>(i * (atom->ntypes + 1) + j)] = c;
      coeffs_[static_cast<std::size_t>(j * (atom->ntypes + 1) + i)] = c;
      youngs_[i] = yi;
      poisson_[i] = nui;
      youngs_[j] = yj;
      poisson_[j] = nuj;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0)
    error->all(FLERR, "Incorrect args for pair coefficients");
}

void PairGranularDembreak::init_style() {
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "pair granular/dembreak requires atom_style sphere");
  if (force->newton_pair)
    error->all(FLERR, "pair granular/dembreak requires newton off (contact ends are reported "
                      "once per particle side by the rank that owns it)");
  if (!comm->ghost_velocity)
    error->all(FLERR, "pair granular/dembreak requires comm_modify vel yes");
  if (strcmp(update->unit_style, "si") != 0)
    error->all(FLERR, "pair granular/dembreak requires units si (dembreak is SI throughout)");
  if (atom->tag_enable == 0)
    error->all(FLERR, "pair granular/dembreak requires atom IDs");

  const int irequest = neighbor->request(this, instance_me);
  neighbor->requests[irequest]->size = 1;
  neighbor->requests[irequest]->history = 1;

  if (fix_history_ == nullptr) {
    fix_history_ = dynamic_cast<FixNeighHistory*>(modify->replace_fix(
        std::string(history_id) + "_DUMMY",
        std::string(history_id) + " all NEIGH_HISTORY " + std::to_string(history_size), 1));
    if (fix_history_ == nullptr)
      error->all(FLERR, "pair granular/dembreak: could not create its neighbour-history fix");
    fix_history_->pair = this;
  }

  // Cut-offs from the largest radius of each type now present (fragments are smaller) or to be
  // inserted by a fix (extract("radius", type), as fix pour and fix dembreak/feed give it).
  std::vector<double> local(maxrad_.size(), 0.0);
  for (int i = 0; i < atom->nlocal; i++)
    local[atom->type[i]] = std::max(local[atom->type[i]], atom->radius[i]);
  for (int f = 0; f < modify->nfix; f++)
    for (int t = 1; t < static_cast<int>(local.size()); t++) {
      int type = t;
      if (const auto* r = static_cast<const double*>(modify->fix[f]->extract("radius", type)))
        local[static_cast<std::size_t>(t)] = std::max(local[static_cast<std::size_t>(t)], *r);
    }
  MPI_Allreduce(local.data(), maxrad_.data(), static_cast<int>(local.size()), MPI_DOUBLE, MPI_MAX,
                world);

  const int ifix = modify->find_fix_by_style("^dembreak$");
  fix_ = ifix >= 0 ? dynamic_cast<FixDembreak*>(modify->fix[ifix]) : nullptr;
}

double PairGranularDembreak::init_one(int i, int j) {
  if (setflag[i][j] == 0)
    error->all(FLERR, "pair granular/dembreak: all pair coeffs are not set");
  return std::max(maxrad_[i] + maxrad_[j], 1e-300);
}

double PairGranularDembreak::type_stiffness(int type) const {
  return youngs_[type] / (1.0 - poisson_[type] * poisson_[type]);
}

void PairGranularDembreak::transfer_history(double* source, double* target) {
  for (int k = 0; k < 9; k++)
    target[k] = -source[k]; // vectors: the partner sees them from the other side
  for (int k = 9; k < history_size; k++)
    target[k] = source[k]; // energies and overlap are the pair's
}

inline PairGranularDembreak::shares_type
PairGranularDembreak::compression_shares(int i, int j, int ti, int tj, bool sibling,
                                         const double* shares) {
  if (!sibling) { // fixed per pair of types (the stiffnesses are the materials')
    const int n = ntypes_ + 1;
    return {shares[ti * n + tj], shares[tj * n + ti]};
  }
  // A sibling release is no compression (the model's answer); a ghost's side is its owner's.
  return {fix_->compression_share(i, j), j < atom->nlocal ? fix_->compression_share(j, i) : 0.0};
}

void PairGranularDembreak::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  // Each per-atom vector is one block, row j at 3j (as LAMMPS allocates them and its OPENMP
  // styles read them): one load per value, not two.
  const auto block = [this](double** a) { return atom->nmax > 0 && a != nullptr ? a[0] : nullptr; };
  const double* const x = block(atom->x);
  const double* const v = block(atom->v);
  const double* const omega = block(atom->omega);
  double* const f = block(atom->f);
  double* const torque = block(atom->torque);
  const auto row = [](const double* a, int j) {
    return vec3(a[3 * j], a[3 * j + 1], a[3 * j + 2]);
  };
  const auto add_row = [](double* a, int j, const vec3& value) {
    for (int k = 0; k < 3; k++)
      a[3 * j + k] += value[k];
  };
  const double* radius = atom->radius;
  const double* rmass = atom->rmass;
  const int* type = atom->type;
  const tagint* tag = atom->tag;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  const int inum = list->inum;
  const int* ilist = list->ilist;
  const int* numneigh = list->numneigh;
  int** firstneigh = list->firstneigh;
  int** firsttouch = fix_history_->firstflag;
  double** firsthistory = fix_history_->firstvalue;
  using event = dembreak::contact_event<int>;
  const bool setup = update->setupflag != 0;
  // This step's compression and signed work per owned atom (SPEC §10), zero between steps,
  // added to by this loop and fix dembreak/wall, handed to the model (and zeroed) at the end of
  // the step: double sums, or fixed-point ones under `ordered` (sums null). The loaders' kinetic
  // energy is the model's question after the step, from the closing speeds (add_loaders).
  const bool work = fix_ != nullptr && !setup;
  const bool fixed = work && fix_->ordered_sums();
  const bool doubles = work && !fixed;
  auto* const sums = doubles ? fix_->work_sums() : nullptr;
  const double* const type_shares = work ? fix_->overlap_shares() : nullptr;
  const bool siblings = fix_ != nullptr && fix_->siblings_exist(); // SPEC §9, fixed in a step
  using dembreak_lammps::force_sum;
  if (ordered_ && sums_.size() < static_cast<std::size_t>(nlocal))
    sums_.resize(static_cast<std::size_t>(nlocal)); // zero
  // The contacts go through the contact law eight at a time (the host kit's hertz_mindlin::batch);
  // per lane: i, j and j's place in i's list.
  law::batch lanes{};
  struct lane_pair {
    int i, j, jj;
  } pairs[law::batch::lanes];
  int loaded = 0;
  // A run's setup is no time step: contacts open and close, forces come from the stored state,
  // but δ_t and the energies do not advance (dt = 0). Contacts that begin in the setup are the
  // run's initial configuration, real contacts whose history is stored (unless the setup
  // inserted fragments: then they start from the placement baseline); the others keep theirs.
  const bool baseline = FixDembreak::placement_baseline(fix_, setup);
  const auto finish = [&] {
    law::evaluate(lanes, setup ? 0.0 : dt, baseline);
    for (int l = 0; l < loaded; l++) {
      const auto [i, j, jj] = pairs[l];
      int& touch = firsttouch[i][jj];
      double* slot = &firsthistory[i][history_size * jj];
      if (lanes.touching[l] == 0.0) {        // the contact ends: its last trapezoid, then report
        if (fix_ != nullptr && touch != 0) { // (a pair listed in range by rounding only: none)
          event e{.first = fix_->body(i), .second = fix_->body(j)};
          e.e_norm = std::max(lanes.e_norm[l], 0.0);
          e.e_tang = std::max(lanes.e_tang[l], 0.0);
          e.normal = law::batch::at(lanes.normal, l);
          fix_->end(e, j < nlocal || tag[i] < tag[j], fix_->pair_key(i, j));
        }
        std::memset(slot, 0, sizeof(double) * history_size);
        touch = 0;
        continue;
      }
      if (touch == 0 && fix_ != nullptr)
        fix_->begin({.first = fix_->body(i),
                     .second = fix_->body(j),
                     .normal = law::batch::at(lanes.normal, l)},
                    fix_->pair_key(i, j));
      if (!setup || touch == 0)
        dembreak_lammps::store_lane(lanes, l, slot);
      touch = 1;
      // SPEC §10: each owned side's work, summed per atom (fix dembreak hands the sums to the
      // model at the end of the step). A ghost's side is counted by its owner, where the pair is
      // computed too (newton off).
      if (doubles) {
        sums[i].work += lanes.work_i[l];
        sums[i].net += lanes.net_i[l];
        if (j < nlocal) {
          sums[j].work += lanes.work_j[l];
          sums[j].net += lanes.net_j[l];
        }
      } else if (fixed) {
        fix_->add_fixed_work(i, lanes.work_i[l], lanes.net_i[l]);
        if (j < nlocal)
          fix_->add_fixed_work(j, lanes.work_j[l], lanes.net_j[l]);
      }
      // Force and lever on i (and, newton off, on j only when j is owned), each converted once:
      // j gets exactly the negated force and the same lever (d, v and the history are exactly
      // antisymmetric under i ↔ j, so is the pair's result whichever atom is i).
      if (!ordered_) { // double sums, in the neighbour list's order
        // The lane's values first: the stores below could alias them for the compiler.
        const vec3 fl = law::batch::at(lanes.force, l), ll = law::batch::at(lanes.lever, l);
        add_row(f, i, fl);
        add_row(torque, i, -radius[i] * ll);
        if (j < nlocal) {
          add_row(f, j, -fl);
          add_row(torque, j, -radius[j] * ll);
        }
      }
      for (int k = 0; ordered_ && k < 3; k++) {
        atom_sums& si = sums_[static_cast<std::size_t>(i)];
        const double fk = lanes.force[k][l], lk = lanes.lever[k][l];
        if (!force_sum::in_range(fk) || !force_sum::in_range(lk)) [[unlikely]]
          out_of_range(i, j, force_sum::in_range(fk) ? lk : fk);
        const auto qf = force_sum::from(fk), ql = force_sum::from(lk);
        bool fits = force_sum::add(si.force[k], qf) && force_sum::add(si.lever[k], ql);
        if (j < nlocal) {
          atom_sums& sj = sums_[static_cast<std::size_t>(j)];
          fits = fits && force_sum::add(sj.force[k], -qf) && force_sum::add(sj.lever[k], ql);
        }
        if (!fits) [[unlikely]]
          out_of_range(i, j, fk);
      }
      if (evflag)
        ev_tally_xyz(i, j, nlocal, 0, 0.0, 0.0, lanes.force[0][l], lanes.force[1][l],
                     lanes.force[2][l], lanes.dx[l], lanes.dy[l], lanes.dz[l]);
    }
    loaded = 0;
  };

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int* jlist = firstneigh[i];
    const int* touch = firsttouch[i];
    const double* allhistory = firsthistory[i];
    // i's values, read once (the stores to f, torque and the history could alias them).
    const vec3 xi = row(x, i), vi = row(v, i), wi = row(omega, i);
    const double ri = radius[i], mi = rmass[i];
    const int ti = type[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const vec3 d = xi - row(x, j);
      const double rj = radius[j];
      const double radsum = ri + rj;
      if (d.squaredNorm() >= radsum * radsum && touch[jj] == 0)
        continue; // apart and never touched: nothing to do
      const int l = loaded;
      const int tj = type[j];
      // SPEC §9–10, the model's answers: the sibling repulsion factor and each side's share of
      // the overlap change in its compression work. Contacts that begin overlapped (fragments)
      // start from that overlap (the placement baseline).
      const bool sibling = siblings && fix_->is_sibling_contact(i, j);
      lanes.load_pair(l, at(ti, tj), d, ri, rj, mi, rmass[j], vi - row(v, j),
                      ri * wi + rj * row(omega, j), sibling ? fix_->sibling_scale(i, j) : 1.0);
      const auto share =
          work ? compression_shares(i, j, ti, tj, sibling, type_shares) : shares_type{};
      lanes.share_i[l] = share[0];
      lanes.share_j[l] = share[1];
      lanes.load_history(
          l, dembreak_lammps::load_history(&allhistory[history_size * jj], touch[jj] != 0));
      pairs[l] = {i, j, jj};
      // The contact events of the step reach the model after the step (fix dembreak), so the
      // sibling groups are fixed within it and batches may span sibling pairs.
      if (++loaded == law::batch::lanes)
        finish();
    }
  }
  if (loaded > 0)
    finish();
  // The sums onto f and torque (which other styles may have filled), once per atom.
  for (int i = 0; ordered_ && i < nlocal; i++) {
    atom_sums& s = sums_[static_cast<std::size_t>(i)];
    for (int k = 0; k < 3; k++) {
      f[3 * i + k] += force_sum::to(s.force[k]);
      torque[3 * i + k] -= radius[i] * force_sum::to(s.lever[k]);
    }
    s = {};
  }
}

void PairGranularDembreak::out_of_range(int i, int j, double value) const {
  error->one(FLERR,
             fmt::format("pair granular/dembreak: the contact of atoms {} and {} (a force "
                         "or torque lever component of {} N, or an atom's sum of them) is "
                         "beyond the range of the order-independent sums (|F| < {} N)",
                         atom->tag[i], atom->tag[j], value, dembreak_lammps::force_sum::limit));
}

void PairGranularDembreak::add_loaders(dembreak::compression::approach* out) {
  if (list == nullptr || fix_history_ == nullptr || fix_history_->firstflag == nullptr)
    return;
  const double* rmass = atom->rmass;
  const int* type = atom->type;
  const int nlocal = atom->nlocal;
  const bool siblings = fix_->siblings_exist();
  // Each atom's loaders, then summed in the order of (atom, partner's key, values).
  struct loader {
    int atom;
    std::uint64_t key;
    double mass, closing;
    auto operator<=>(const loader&) const = default;
  };
  std::vector<loader> loaders;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int* touch = fix_history_->firstflag[i];
    const double* values = fix_history_->firstvalue[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      if (touch[jj] == 0)
        continue;
      const int j = list->firstneigh[i][jj] & NEIGHMASK;
      const double a = values[history_size * jj + dembreak_lammps::closing_slot];
      const auto share =
          compression_shares(i, j, type[i], type[j], siblings && fix_->is_sibling_contact(i, j),
                             fix_->overlap_shares());
      if (share[0] > 0.0)
        loaders.push_back({i, fix_->order_key(j), rmass[j], a});
      if (j < nlocal && share[1] > 0.0)
        loaders.push_back({j, fix_->order_key(i), rmass[i], a});
    }
  }
  std::sort(loaders.begin(), loaders.end());
  for (const auto& l : loaders)
    out[l.atom].add_free(l.mass, l.closing);
}

long PairGranularDembreak::count_overlaps() const {
  if (list == nullptr)
    return 0;
  double** x = atom->x;
  const double* radius = atom->radius;
  const int nlocal = atom->nlocal;
  long count = 0;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = list->firstneigh[i][jj] & NEIGHMASK;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double radsum = radius[i] + radius[j];
      if (dx * dx + dy * dy + dz * dz < radsum * radsum) {
        count += fix_ == nullptr || fix_->body(i).is_particle() ? 1 : 0;
        count += j < nlocal && (fix_ == nullptr || fix_->body(j).is_particle()) ? 1 : 0;
      }
    }
  }
  return count;
}

double PairGranularDembreak::memory_usage() {
  return static_cast<double>(coeffs_.size() * sizeof(coefficients));
}
