// fix dembreak/feed (see the header).
#include "fix_dembreak_feed.h"

#include "fix_dembreak.h"
#include "gather.h"

#include "atom.h"
#include "atom_vec.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
constexpr const char* usage =
    "fix dembreak/feed: ID group dembreak/feed TYPE RATE xlo xhi ylo yhi zlo zhi "
    "classes N lo hi fraction ... | sizes N d ... [within log|linear] [velocity vx vy vz] "
    "[seed S] [attempts N] [every N] [start T] [stop T] [density RHO] [file FILE]";
} // namespace

FixDembreakFeed::FixDembreakFeed(LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  if (narg < 12)
    error->all(FLERR, usage);
  if (domain->triclinic)
    error->all(FLERR, "fix dembreak/feed: the box must be orthogonal");
  type_ = utils::inumeric(FLERR, arg[3], false, lmp);
  if (type_ < 1 || type_ > atom->ntypes)
    error->all(FLERR, "fix dembreak/feed: TYPE " + std::to_string(type_) +
                          " is invalid: must be 1.." + std::to_string(atom->ntypes));
  rate_ = utils::numeric(FLERR, arg[4], false, lmp);
  if (!(rate_ > 0.0) || !std::isfinite(rate_))
    error->all(FLERR, "fix dembreak/feed: RATE " + std::to_string(rate_) +
                          " is invalid: must be > 0 (kg/s)");
  for (int k = 0; k < 3; k++) {
    lo_[k] = utils::numeric(FLERR, arg[5 + 2 * k], false, lmp);
    hi_[k] = utils::numeric(FLERR, arg[6 + 2 * k], false, lmp);
    if (!(lo_[k] < hi_[k]))
      error->all(FLERR, "fix dembreak/feed: the box needs lo < hi on every axis");
  }
  stop_ = std::numeric_limits<double>::infinity();
  const auto need = [&](int k, int n) {
    if (k + n >= narg)
      error->all(FLERR, std::string("fix dembreak/feed: missing values for ") + arg[k]);
  };
  for (int k = 11; k < narg;) {
    const std::string key = arg[k];
    need(k, 1);
    if (key == "classes" || key == "sizes") {
      const int n = utils::inumeric(FLERR, arg[k + 1], false, lmp);
      const int per = key == "classes" ? 3 : 1;
      if (n < 1)
        error->all(FLERR, "fix dembreak/feed: " + key + " N must be >= 1");
      need(k + 1, n * per);
      for (int c = 0; c < n; c++) {
        if (per == 3)
          options_.classes.push_back(
              {.lower = utils::numeric(FLERR, arg[k + 2 + 3 * c], false, lmp),
               .upper = utils::numeric(FLERR, arg[k + 3 + 3 * c], false, lmp),
               .mass_fraction = utils::numeric(FLERR, arg[k + 4 + 3 * c], false, lmp)});
        else
          options_.sizes.push_back(utils::numeric(FLERR, arg[k + 2 + c], false, lmp));
      }
      k += 2 + n * per;
    } else if (key == "within") {
      const std::string w = arg[k + 1];
      if (w != "log" && w != "linear")
        error->all(FLERR, "fix dembreak/feed: within " + w + " is invalid: must be log or linear");
      options_.log_uniform = w == "log";
      k += 2;
    } else if (key == "velocity") {
      need(k, 3);
      for (int c = 0; c < 3; c++)
        velocity_[c] = utils::numeric(FLERR, arg[k + 1 + c], false, lmp);
      k += 4;
    } else if (key == "seed") {
      const auto s = utils::bnumeric(FLERR, arg[k + 1], false, lmp);
      if (s < 1)
        error->all(FLERR, "fix dembreak/feed: seed must be >= 1");
      options_.seed = static_cast<std::uint64_t>(s);
      k += 2;
    } else if (key == "attempts" || key == "every") {
      const int v = utils::inumeric(FLERR, arg[k + 1], false, lmp);
      if (v < 1)
        error->all(FLERR, "fix dembreak/feed: " + key + " " + std::to_string(v) +
                              " is invalid: must be >= 1");
      (key == "attempts" ? attempts_ : every_) = v;
      k += 2;
    } else if (key == "file") {
      file_ = arg[k + 1];
      k += 2;
    } else if (key == "start" || key == "stop" || key == "density") {
      const double v = utils::numeric(FLERR, arg[k + 1], false, lmp);
      if (key == "density" && !(v > 0.0))
        error->all(FLERR, "fix dembreak/feed: density must be > 0 (kg/m^3)");
      (key == "start" ? start_ : key == "stop" ? stop_ : density_) = v;
      k += 2;
    } else {
      error->all(FLERR, "fix dembreak/feed: keyword " + key + " is invalid; " + usage);
    }
  }
  try {
    sizes_ = std::make_unique<minidem::basic_feed_sizes<size_options>>(options_);
  } catch (const std::exception& e) {
    error->all(FLERR, std::string("fix dembreak/feed: ") + e.what());
  }
  for (int k = 0; k < 3; k++)
    if (!(sizes_->largest() < hi_[k] - lo_[k]))
      error->all(FLERR, "fix dembreak/feed: the box must be wider than the largest size (" +
                            std::to_string(sizes_->largest()) + " m) on every axis");
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  force_reneighbor = 1;
  next_reneighbor = -1;
  nevery = 1;
}

FixDembreakFeed::~FixDembreakFeed() = default;

int FixDembreakFeed::setmask() {
  return PRE_EXCHANGE | END_OF_STEP;
}

void FixDembreakFeed::init() {
  const int ifix = modify->find_fix_by_style("^dembreak$");
  auto* fix = ifix >= 0 ? dynamic_cast<FixDembreak*>(modify->fix[ifix]) : nullptr;
  if (fix == nullptr)
    error->all(FLERR, "fix dembreak/feed requires fix dembreak");
  const int m = fix->type_material[static_cast<std::size_t>(type_)];
  if (m < 0)
    error->all(FLERR, "fix dembreak/feed: TYPE " + std::to_string(type_) + " has no material");
  if (!(density_ > 0.0)) {
    const auto& density = fix->model().material_of(static_cast<std::size_t>(m)).density;
    if (!density)
      error->all(FLERR, "fix dembreak/feed: the material of TYPE has no density: give density");
    density_ = *density;
  }
  if (next_diameter_ == 0.0)
    draw_next();
  if (step0_ < 0) {
    step0_ = update->ntimestep;
    t0_ = update->atime + static_cast<double>(update->ntimestep - update->atimestep) * update->dt;
  } else { // from here on at the current dt
    t0_ = time();
    step0_ = update->ntimestep;
  }
  if (!file_.empty() && comm->me == 0 && !csv_.is_open()) {
    csv_.open(file_);
    if (!csv_)
      error->one(FLERR, "fix dembreak/feed: cannot write " + file_);
    csv_.precision(17);
    csv_ << "time,uid,material,size,mass\n";
    material_ = m;
  }
}

double FixDembreakFeed::time() const {
  // The fix's own clock: LAMMPS's `time` restarts after read_restart and a `timestep` command.
  return t0_ + static_cast<double>(update->ntimestep - step0_) * update->dt;
}

bool FixDembreakFeed::due() const {
  const double t = std::min(time(), stop_) - start_;
  return t >= 0.0 && rate_ * t >= mass_ + next_mass_;
}

void FixDembreakFeed::draw_next() {
  next_diameter_ = sizes_->draw();
  const double r = 0.5 * next_diameter_;
  next_mass_ = density_ * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

void FixDembreakFeed::end_of_step() {
  if (update->ntimestep % every_ == 0 && due()) {
    insert_step_ = update->ntimestep + 1;
    next_reneighbor = insert_step_;
  }
}

bool FixDembreakFeed::place(std::vector<double>& near) {
  // As minidem's feed: uniform draws in the box (the sphere inside it) until one touches nothing.
  const double r = 0.5 * next_diameter_;
  for (int a = 0; a < attempts_; a++) {
    double x[3];
    for (int k = 0; k < 3; k++)
      x[k] = lo_[k] + r + (hi_[k] - lo_[k] - 2.0 * r) * sizes_->uniform();
    bool free = true;
    for (std::size_t j = 0; free && j < near.size(); j += 4) {
      const double dx = near[j] - x[0], dy = near[j + 1] - x[1], dz = near[j + 2] - x[2];
      const double s = r + near[j + 3];
      free = dx * dx + dy * dy + dz * dz >= s * s;
    }
    if (!free)
      continue;
    near.insert(near.end(), {x[0], x[1], x[2], r});
    bool mine = true;
    for (int k = 0; k < 3; k++)
      mine = mine && x[k] >= domain->sublo[k] && x[k] < domain->subhi[k];
    if (mine) {
      atom->avec->create_atom(type_, x);
      const int n = atom->nlocal - 1;
      atom->radius[n] = r;
      atom->rmass[n] = next_mass_;
      for (int k = 0; k < 3; k++) {
        atom->v[n][k] = velocity_[k];
        atom->omega[n][k] = 0.0;
      }
      atom->mask[n] = 1 | groupbit;
      modify->create_attribute(n);
    }
    return true;
  }
  return false;
}

void FixDembreakFeed::pre_exchange() {
  if (update->ntimestep != insert_step_)
    return;
  // The atoms that can touch a sphere in the box, from every rank (x, y, z, r).
  double rmax = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    rmax = std::max(rmax, atom->radius[i]);
  double reach = 0.0;
  MPI_Allreduce(&rmax, &reach, 1, MPI_DOUBLE, MPI_MAX, world);
  reach += 0.5 * sizes_->largest();
  std::vector<double> mine;
  tagint maxtag = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    maxtag = std::max(maxtag, atom->tag[i]);
    const double* x = atom->x[i];
    bool near = true;
    for (int k = 0; k < 3; k++)
      near = near && x[k] > lo_[k] - reach && x[k] < hi_[k] + reach;
    if (near)
      mine.insert(mine.end(), {x[0], x[1], x[2], atom->radius[i]});
  }
  std::vector<double> near = dembreak_lammps::allgather_rows(world, mine);
  tagint next_tag = 0;
  MPI_Allreduce(&maxtag, &next_tag, 1, MPI_LMP_TAGINT, MPI_MAX, world);
  bigint added = 0;
  while (due()) {
    const int nlocal = atom->nlocal;
    if (!place(near)) {
      waiting_ += 1.0;
      break;
    }
    ++next_tag;
    if (atom->nlocal > nlocal)
      atom->tag[atom->nlocal - 1] = next_tag;
    if (csv_.is_open()) // every rank drew the same particle: rank 0 writes it
      csv_ << time() << ',' << next_tag << ',' << material_ << ',' << next_diameter_ << ','
           << next_mass_ << '\n';
    mass_ += next_mass_;
    count_ += 1.0;
    ++added;
    draw_next();
  }
  atom->natoms += added; // the same on every rank
  if (csv_.is_open() && added > 0)
    csv_.flush();
  if (added > 0) {
    atom->nghost = 0;
    if (atom->map_style != Atom::MAP_NONE) {
      atom->map_init();
      atom->map_set();
    }
  }
}

void* FixDembreakFeed::extract(const char* name, int& type) {
  // The largest radius this fix inserts of a type (pair granular/dembreak's cut-off).
  if (std::strcmp(name, "radius") != 0)
    return nullptr;
  radius_ = type == type_ ? 0.5 * sizes_->largest() : 0.0;
  type = 0;
  return &radius_;
}

double FixDembreakFeed::compute_vector(int n) {
  const double v[3] = {mass_, count_, waiting_};
  return v[n];
}

void FixDembreakFeed::write_restart(FILE* fp) {
  // The totals, the stream's place (basic_feed_sizes::state_fields) and the clock, identical on
  // every rank.
  double s[8] = {mass_, count_, waiting_, next_diameter_, next_mass_, 0.0, 0.0, time()};
  std::uint64_t draws = 0, next = 0;
  auto get = [&](auto& d, auto& k) {
    draws = d;
    next = k;
  };
  sizes_->state_fields(get);
  s[5] = static_cast<double>(draws);
  s[6] = static_cast<double>(next);
  if (comm->me == 0) {
    const int size = static_cast<int>(sizeof(s));
    std::fwrite(&size, sizeof(int), 1, fp);
    std::fwrite(s, sizeof(double), 8, fp);
  }
}

void FixDembreakFeed::restart(char* buf) {
  double s[8];
  std::memcpy(s, buf, sizeof(s));
  t0_ = s[7]; // at the restart's step
  step0_ = update->ntimestep;
  mass_ = s[0];
  count_ = s[1];
  waiting_ = s[2];
  next_diameter_ = s[3];
  next_mass_ = s[4];
  auto set = [&](auto& d, auto& k) {
    d = static_cast<std::uint64_t>(s[5]);
    k = static_cast<std::size_t>(s[6]);
  };
  sizes_->state_fields(set);
  sizes_->replay();
}
