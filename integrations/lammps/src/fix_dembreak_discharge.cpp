// fix dembreak/discharge (see the header).
#include "fix_dembreak_discharge.h"

#include "fix_dembreak.h"
#include "gather.h"

#include "atom.h"
#include "atom_vec.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "modify.h"
#include "region.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numeric>

using namespace LAMMPS_NS;
using namespace FixConst;

FixDembreakDischarge::FixDembreakDischarge(LAMMPS* lmp, int narg, char** arg)
    : Fix(lmp, narg, arg) {
  if (narg < 4)
    error->all(FLERR, "fix dembreak/discharge: ID group dembreak/discharge REGION "
                      "[product FILE] [fines FILE] [every N]");
  if (igroup != 0)
    error->all(FLERR, "fix dembreak/discharge must use group all");
  region_id_ = arg[3];
  if (domain->find_region(region_id_) < 0)
    error->all(FLERR, "fix dembreak/discharge: region " + region_id_ + " does not exist");
  for (int k = 4; k < narg; k += 2) {
    const std::string key = arg[k];
    if (k + 1 >= narg)
      error->all(FLERR, "fix dembreak/discharge: missing value for " + key);
    if (key == "product")
      product_file_ = arg[k + 1];
    else if (key == "every") {
      every_ = utils::inumeric(FLERR, arg[k + 1], false, lmp);
      if (every_ < 1)
        error->all(FLERR, "fix dembreak/discharge: every " + std::to_string(every_) +
                              " is invalid: must be >= 1");
    } else if (key == "fines")
      fines_file_ = arg[k + 1];
    else
      error->all(FLERR, "fix dembreak/discharge: keyword " + key +
                            " is invalid: must be product, fines or every");
  }
  vector_flag = 1;
  size_vector = 7;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;
  force_reneighbor = 1;
  next_reneighbor = -1;
  nevery = 1;

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++)
    set_arrays(i);
}

FixDembreakDischarge::~FixDembreakDischarge() {
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
}

int FixDembreakDischarge::setmask() {
  return PRE_EXCHANGE | END_OF_STEP;
}

void FixDembreakDischarge::init() {
  const int ifix = modify->find_fix_by_style("^dembreak$");
  fix_ = ifix >= 0 ? dynamic_cast<FixDembreak*>(modify->fix[ifix]) : nullptr;
  if (fix_ == nullptr)
    error->all(FLERR, "fix dembreak/discharge requires fix dembreak");
  // Its end_of_step and pre_exchange must follow fix dembreak's (events, then breakages).
  if (ifix > modify->find_fix(id))
    error->all(FLERR, "fix dembreak/discharge must be defined after fix dembreak");
  if (domain->find_region(region_id_) < 0)
    error->all(FLERR, "fix dembreak/discharge: region " + region_id_ + " does not exist");
  fix_->add_discharge(this);
}

void FixDembreakDischarge::setup(int) {
  if (comm->me == 0 && !product_.is_open()) {
    product_.open(product_file_);
    if (!product_)
      error->one(FLERR, "fix dembreak/discharge: cannot write " + product_file_);
    product_.precision(17);
    product_ << "time,uid,origin,material,size,mass\n";
  }
  count_feed(); // fix dembreak gave the initial atoms their uids in setup_pre_force
}

bool FixDembreakDischarge::breaks(int i) const {
  return fix_->type_material[static_cast<std::size_t>(atom->type[i])] >= 0;
}

void FixDembreakDischarge::count_feed() {
  // An atom not seen before that is no fragment entered the run (its uid is its origin).
  for (int i = 0; i < atom->nlocal; i++) {
    auto& o = origin_[static_cast<std::size_t>(i)];
    const auto uid = fix_->states[static_cast<std::size_t>(i)].uid;
    if (o == 0 && uid != 0 && breaks(i)) {
      o = uid;
      feed_ += atom->rmass[i];
    }
  }
}

void FixDembreakDischarge::end_of_step() {
  count_feed();
  if (update->ntimestep % every_ != 0)
    return;
  Region* region = domain->regions[domain->find_region(region_id_)];
  region->prematch();
  double** x = atom->x;
  std::vector<int> ids;
  std::vector<double> rows; // time, uid, origin, material, size, mass
  const double time =
      update->atime + static_cast<double>(update->ntimestep - update->atimestep) * update->dt;
  for (int i = 0; i < atom->nlocal; i++) {
    const auto& s = fix_->states[static_cast<std::size_t>(i)];
    if (!breaks(i) || s.pending || region->match(x[i][0], x[i][1], x[i][2]) == 0)
      continue;
    ids.push_back(i);
    leaving_[static_cast<std::size_t>(i)] = 1;
    product_mass_ += atom->rmass[i];
    product_count_ += 1.0;
    rows.insert(rows.end(),
                {time, std::bit_cast<double>(s.uid),
                 std::bit_cast<double>(origin_[static_cast<std::size_t>(i)]),
                 static_cast<double>(fix_->type_material[static_cast<std::size_t>(atom->type[i])]),
                 2.0 * atom->radius[i], atom->rmass[i]});
  }
  int mine = ids.empty() ? 0 : 1, any = 0;
  MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, world);
  if (any == 0)
    return;
  fix_->remove(ids); // collective: the contacts end on every rank
  leave_step_ = update->ntimestep + 1;
  next_reneighbor = leave_step_;
  fix_->next_reneighbor = leave_step_; // a partner may be queued for breakage now

  // Rows on rank 0, by uid: the same file on any number of ranks.
  constexpr std::size_t w = 6;
  const std::vector<double> all = dembreak_lammps::gather_rows(world, rows);
  if (comm->me != 0)
    return;
  std::vector<std::size_t> order(all.size() / w);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::bit_cast<std::uint64_t>(all[a * w + 1]) <
           std::bit_cast<std::uint64_t>(all[b * w + 1]);
  });
  for (const auto r : order) {
    const double* v = &all[r * w];
    product_ << v[0] << ',' << std::bit_cast<std::uint64_t>(v[1]) << ','
             << std::bit_cast<std::uint64_t>(v[2]) << ',' << static_cast<int>(v[3]) << ',' << v[4]
             << ',' << v[5] << '\n';
  }
  product_.flush();
}

void FixDembreakDischarge::pre_exchange() {
  if (update->ntimestep != leave_step_)
    return;
  // fix dembreak's pre_exchange (before this one) may have moved atoms: the flags moved too.
  bigint gone = 0;
  for (int i = atom->nlocal - 1; i >= 0; i--)
    if (leaving_[static_cast<std::size_t>(i)] != 0) {
      atom->avec->copy(atom->nlocal - 1, i, 1);
      atom->nlocal--;
      gone++;
    }
  bigint total = 0;
  MPI_Allreduce(&gone, &total, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  atom->natoms -= total;
  atom->nghost = 0;
  if (atom->map_style != Atom::MAP_NONE) {
    atom->map_init();
    atom->map_set();
  }
  vector_step_ = -1;
}

double FixDembreakDischarge::compute_vector(int n) {
  if (vector_step_ != update->ntimestep) {
    vector_step_ = update->ntimestep;
    count_feed();
    double hold_up = 0.0;
    for (int i = 0; i < atom->nlocal; i++)
      if (breaks(i) && leaving_[static_cast<std::size_t>(i)] == 0)
        hold_up += atom->rmass[i];
    const double local[4] = {feed_, product_mass_, hold_up, product_count_};
    double sum[4];
    MPI_Allreduce(local, sum, 4, MPI_DOUBLE, MPI_SUM, world);
    const double banked = fix_->compute_vector(2), lost = fix_->compute_vector(3);
    vector_[0] = sum[0];
    vector_[1] = sum[1];
    vector_[2] = sum[2];
    vector_[3] = banked;
    vector_[4] = lost;
    vector_[5] = sum[0] > 0.0 ? std::abs(sum[0] - sum[1] - sum[2] - banked - lost) / sum[0] : 0.0;
    vector_[6] = sum[3];
  }
  return vector_[n];
}

void FixDembreakDischarge::post_run() {
  if (fines_file_.empty())
    return;
  // Each rank banks its own breakages' fines: the per-class sums over ranks.
  const auto& bank = fix_->model().fines();
  std::vector<double> local, edges;
  for (std::size_t m = 0; m < bank.materials(); ++m) {
    const auto mass = bank.mass(m);
    for (std::size_t k = 0; k < mass.size(); ++k) {
      local.push_back(mass[k]);
      edges.push_back(bank.upper_edge(k));
    }
  }
  std::vector<double> sum(local.size());
  MPI_Allreduce(local.data(), sum.data(), static_cast<int>(local.size()), MPI_DOUBLE, MPI_SUM,
                world);
  if (comm->me != 0)
    return;
  std::ofstream f(fines_file_);
  f.precision(17);
  f << "material,upper_edge,mass\n";
  std::size_t r = 0;
  for (std::size_t m = 0; m < bank.materials(); ++m)
    for (std::size_t k = 0; k < bank.mass(m).size(); ++k, ++r)
      f << m << ',' << edges[r] << ',' << sum[r] << '\n';
}

// --- per-atom origin: growth, migration, restart ------------------------------------------------

void FixDembreakDischarge::grow_arrays(int nmax) {
  origin_.resize(static_cast<std::size_t>(nmax), 0);
  leaving_.resize(static_cast<std::size_t>(nmax), 0);
}

void FixDembreakDischarge::copy_arrays(int i, int j, int) {
  origin_[static_cast<std::size_t>(j)] = origin_[static_cast<std::size_t>(i)];
  leaving_[static_cast<std::size_t>(j)] = leaving_[static_cast<std::size_t>(i)];
}

void FixDembreakDischarge::set_arrays(int i) {
  origin_[static_cast<std::size_t>(i)] = 0;
  leaving_[static_cast<std::size_t>(i)] = 0;
}

int FixDembreakDischarge::pack_exchange(int i, double* buf) {
  buf[0] = std::bit_cast<double>(origin_[static_cast<std::size_t>(i)]);
  return 1;
}

int FixDembreakDischarge::unpack_exchange(int nlocal, double* buf) {
  origin_[static_cast<std::size_t>(nlocal)] = std::bit_cast<std::uint64_t>(buf[0]);
  leaving_[static_cast<std::size_t>(nlocal)] = 0;
  return 1;
}

int FixDembreakDischarge::pack_restart(int i, double* buf) {
  buf[0] = 2;
  buf[1] = std::bit_cast<double>(origin_[static_cast<std::size_t>(i)]);
  return 2;
}

void FixDembreakDischarge::unpack_restart(int nlocal, int nth) {
  double** extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++)
    m += static_cast<int>(extra[nlocal][m]);
  origin_[static_cast<std::size_t>(nlocal)] = std::bit_cast<std::uint64_t>(extra[nlocal][m + 1]);
  leaving_[static_cast<std::size_t>(nlocal)] = 0;
}

void FixDembreakDischarge::write_restart(FILE* fp) {
  const double local[3] = {feed_, product_mass_, product_count_};
  double sum[3];
  MPI_Allreduce(local, sum, 3, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me == 0) {
    const int size = static_cast<int>(sizeof(sum));
    std::fwrite(&size, sizeof(int), 1, fp);
    std::fwrite(sum, sizeof(double), 3, fp);
  }
}

void FixDembreakDischarge::restart(char* buf) {
  // The totals so far, added once (on rank 0).
  if (comm->me != 0)
    return;
  double sum[3];
  std::memcpy(sum, buf, sizeof(sum));
  feed_ += sum[0];
  product_mass_ += sum[1];
  product_count_ += sum[2];
}

double FixDembreakDischarge::memory_usage() {
  return static_cast<double>(origin_.size() * (sizeof(std::uint64_t) + 1));
}
