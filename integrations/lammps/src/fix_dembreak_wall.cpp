// fix dembreak/wall (see the header).
#include "fix_dembreak_wall.h"

#include "fix_dembreak.h"
#include "pair_granular_dembreak.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

#include <dembreak/host/hertz_mindlin.hpp>
#include <dembreak/host/stl.hpp>

#include "history_slots.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;
namespace law = dembreak::host::hertz_mindlin;
using vec3 = dembreak::host::vec3;

namespace {
constexpr const char* usage =
    "fix dembreak/wall: ID group dembreak/wall xplane|yplane|zplane lo|hi POS Y nu e mu [move "
    "...], or plane px py pz nx ny nz Y nu e mu [move ...], or cylinder px py pz ax ay az R "
    "inside|outside Y nu e mu [spin OMEGA | move ...], or mesh FILE SCALE Y nu e mu [move ...]";
} // namespace

FixDembreakWall::FixDembreakWall(LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  if (narg < 4)
    error->all(FLERR, usage);
  const std::string geometry = arg[3];
  const auto number = [&](int k) { return utils::numeric(FLERR, arg[k], false, lmp); };
  const auto triple = [&](int k) { return vec3(number(k), number(k + 1), number(k + 2)); };
  int iarg = 0; // the first of Y nu e mu
  if (geometry == "xplane" || geometry == "yplane" || geometry == "zplane") {
    if (narg < 10)
      error->all(FLERR, usage);
    const std::string side = arg[4];
    if (side != "lo" && side != "hi")
      error->all(FLERR, "fix dembreak/wall: side " + side + " is invalid: must be lo or hi");
    const int axis = geometry[0] - 'x';
    plane_normal0_ = vec3::Zero();
    plane_normal0_[axis] = side == "lo" ? 1.0 : -1.0;
    plane_point0_ = vec3::Zero();
    plane_point0_[axis] = number(5);
    iarg = 6;
  } else if (geometry == "plane") {
    if (narg < 14)
      error->all(FLERR, usage);
    plane_point0_ = triple(4);
    plane_normal0_ = triple(7);
    if (!(plane_normal0_.norm() > 0.0))
      error->all(FLERR, "fix dembreak/wall: plane normal |n| = 0 is invalid: must be > 0");
    plane_normal0_.normalize();
    iarg = 10;
  } else if (geometry == "cylinder") {
    if (narg < 16)
      error->all(FLERR, usage);
    shape_ = shape::cylinder;
    cylinder0_.point = triple(4);
    cylinder0_.axis = triple(7);
    cylinder0_.radius = number(10);
    const std::string side = arg[11];
    if (side != "inside" && side != "outside")
      error->all(FLERR, "fix dembreak/wall: cylinder side " + side +
                            " is invalid: must be inside or outside");
    cylinder0_.inside = side == "inside";
    try {
      cylinder0_.validate("fix dembreak/wall cylinder");
    } catch (const dembreak::invalid_parameter& e) {
      error->all(FLERR, e.what());
    }
    iarg = 12;
  } else if (geometry == "mesh") {
    if (narg < 10)
      error->all(FLERR, usage);
    shape_ = shape::mesh;
    try {
      const std::string file = arg[4];
      mesh_ = std::make_unique<const dembreak::host::mesh_surface>(
          dembreak::host::stl::read(file, number(5)), file);
    } catch (const dembreak::error& e) {
      error->all(FLERR, std::string("fix dembreak/wall mesh: ") + e.what());
    }
    iarg = 6;
  } else {
    error->all(FLERR, "fix dembreak/wall: wall " + geometry +
                          " is unknown: must be xplane, yplane, zplane, plane, cylinder or mesh");
  }
  youngs_ = number(iarg);
  poisson_ = number(iarg + 1);
  restitution_ = number(iarg + 2);
  friction_ = number(iarg + 3);
  if (!(youngs_ > 0.0 && poisson_ > -1.0 && poisson_ < 0.5 && restitution_ > 0.0 &&
        restitution_ <= 1.0 && friction_ >= 0.0))
    error->all(FLERR, "fix dembreak/wall: need Y > 0, -1 < nu < 0.5, 0 < e <= 1, mu >= 0");
  parse_motion(narg, arg, iarg + 4);
  time_origin_ = update->ntimestep;
  cylinder_ = cylinder0_;
  plane_point_ = plane_point0_;
  plane_normal_ = plane_normal0_;

  scalar_flag = 1;
  extscalar = 1;
  vector_flag = 1;
  size_vector = 8;
  extvector = 1;
  global_freq = 1;
  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++)
    set_arrays(i);
}

void FixDembreakWall::parse_motion(int narg, char** arg, int iarg) {
  using kind = dembreak::host::motion::kind;
  const auto number = [&](int k) { return utils::numeric(FLERR, arg[k], false, lmp); };
  const auto triple = [&](int k) { return vec3(number(k), number(k + 1), number(k + 2)); };
  const auto need = [&](int n, const std::string& what) {
    if (iarg + n > narg)
      error->all(FLERR, "fix dembreak/wall: " + what);
  };
  while (iarg < narg) {
    if (motion_.moves())
      error->all(FLERR, "fix dembreak/wall: one motion per wall (move or spin given twice)");
    const std::string keyword = arg[iarg];
    if (keyword == "spin") {
      if (shape_ != shape::cylinder)
        error->all(FLERR,
                   "fix dembreak/wall: keyword spin is for a cylinder (a plane: move rotate)");
      need(2, "spin needs 1 value: OMEGA (rad/s)");
      motion_.type = kind::rotation;
      motion_.pivot = cylinder0_.point;
      motion_.axis = cylinder0_.axis;
      motion_.angular_velocity = number(iarg + 1);
      iarg += 2;
    } else if (keyword == "move") {
      need(2, "move needs a style: translate, rotate or swing");
      const std::string style = arg[iarg + 1];
      if (style == "translate") {
        need(5, "move translate needs 3 values: vx vy vz (m/s)");
        motion_.type = kind::translation;
        motion_.velocity = triple(iarg + 2);
        iarg += 5;
      } else if (style == "rotate") {
        need(9, "move rotate needs 7 values: px py pz ax ay az period (m, -, s)");
        motion_.type = kind::rotation;
        motion_.pivot = triple(iarg + 2);
        motion_.axis = triple(iarg + 5);
        const double period = number(iarg + 8);
        if (!(period != 0.0 && std::isfinite(period)))
          error->all(FLERR,
                     "fix dembreak/wall: move rotate period = " + std::string(arg[iarg + 8]) +
                         " is invalid: must be non-zero and finite (s)");
        motion_.angular_velocity = 2.0 * std::numbers::pi / period;
        iarg += 9;
      } else if (style == "swing") {
        need(11, "move swing needs 9 values: px py pz ax ay az amplitude frequency phase (m, -, "
                 "rad, Hz, rad)");
        motion_.type = kind::swing;
        motion_.pivot = triple(iarg + 2);
        motion_.axis = triple(iarg + 5);
        motion_.amplitude = number(iarg + 8);
        motion_.frequency = number(iarg + 9);
        motion_.phase = number(iarg + 10);
        iarg += 11;
      } else {
        error->all(FLERR, "fix dembreak/wall: move style " + style +
                              " is unknown: must be translate, rotate or swing");
      }
    } else {
      error->all(FLERR, "fix dembreak/wall: keyword " + keyword + " is unknown: must be move" +
                            std::string(shape_ == shape::cylinder ? " or spin" : ""));
    }
  }
  try {
    motion_.validate("fix dembreak/wall move");
  } catch (const dembreak::invalid_parameter& e) {
    error->all(FLERR, e.what());
  }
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

void FixDembreakWall::place() {
  // Positions at this step's time, velocities at the middle of the step (the particles' v at
  // post_force is v(t − dt/2), SPEC §13's velocity Verlet); in a setup both at t.
  const double dt = update->dt;
  const double t = static_cast<double>(update->ntimestep - time_origin_) * dt;
  pose_ = motion_.at(t);
  if (update->setupflag == 0) {
    const auto mid = motion_.at(t - 0.5 * dt);
    pose_.velocity = mid.velocity, pose_.spin = mid.spin;
  }
  if (shape_ == shape::cylinder) {
    cylinder_.point = pose_.place(cylinder0_.point);
    cylinder_.axis = pose_.rotation * cylinder0_.axis;
  } else if (shape_ == shape::plane) {
    plane_point_ = pose_.place(plane_point0_);
    plane_normal_ = pose_.rotation * plane_normal0_;
  }
}

dembreak::host::cylinder_touch FixDembreakWall::contact(int i) const {
  const vec3 x(atom->x[i][0], atom->x[i][1], atom->x[i][2]);
  const double r = atom->radius[i];
  if (shape_ == shape::cylinder)
    return cylinder_.contact_with(x, r);
  if (shape_ == shape::mesh) { // the closest point within 2r of the centre, else apart
    const auto s = mesh_->closest(pose_.reference(x), 2.0 * r);
    if (!s)
      return {.overlap = -r, .normal = pose_.rotation * mesh_->normal(0), .point = x};
    return {.overlap = r - s->distance,
            .normal = pose_.rotation * s->normal,
            .point = pose_.place(s->point)};
  }
  const double gap = (x - plane_point_).dot(plane_normal_);
  return {.overlap = r - gap, .normal = plane_normal_, .point = x - gap * plane_normal_};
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
  place();
  const bool moves = motion_.moves();
  // The loads' centre: the motion's pivot, else the wall's point.
  const vec3 centre = motion_.turns()             ? pose_.centre
                      : shape_ == shape::cylinder ? cylinder_.point
                      : shape_ == shape::plane    ? plane_point_
                                                  : vec3::Zero();
  // A wall: E* and G* with the wall's constants, R → ∞, m → ∞ (SPEC §13).
  const double k_wall = youngs_ / (1.0 - poisson_ * poisson_);
  using event = FixDembreak::event;
  const bool setup = update->setupflag != 0;
  // This step's compression work per atom (SPEC §10), summed with the pair style's; none in setup.
  const bool work = fix_ != nullptr && !setup;
  const bool fixed = work && fix_->ordered_sums(); // fixed point (`ordered`)
  const bool doubles = work && !fixed;
  auto* const sums = doubles ? fix_->work_sums() : nullptr;
  load_.fill(0.0);
  reduced_step_ = -1; // compute_vector reduces the new loads

  const auto wall = FixDembreak::body_type::geometry(k_wall);
  // The contacts go through the contact law eight at a time (the host kit's hertz_mindlin::batch).
  law::batch lanes{};
  int atoms[law::batch::lanes];
  dembreak::host::cylinder_touch touches[law::batch::lanes];
  int loaded = 0;
  // A run's setup is no time step: contacts open and close, forces come from the stored
  // state, but δ_t and the energies do not advance (dt = 0). Contacts that begin in the setup
  // are real (their history is stored) unless the setup inserted fragments (as the pair style).
  const bool baseline = FixDembreak::placement_baseline(fix_, setup);
  const auto finish = [&] {
    law::evaluate(lanes, setup ? 0.0 : dt, baseline);
    for (int l = 0; l < loaded; l++) {
      const int i = atoms[l];
      const vec3& n = touches[l].normal;
      double* s = &slots_[static_cast<std::size_t>(i) * slot_size];
      const bool touching = s[slot_size - 1] != 0.0;
      if (lanes.touching[l] == 0.0) { // the contact ends (SPEC §11)
        const double e_norm = std::max(lanes.e_norm[l], 0.0);
        const double e_tang = std::max(lanes.e_tang[l], 0.0);
        energy_ += e_norm + e_tang;
        if (fix_ != nullptr) {
          event e{.first = fix_->body(i), .second = wall, .e_norm = e_norm, .e_tang = e_tang};
          e.normal = n;
          fix_->end(e, true, fix_->wall_key(i, this));
        }
        std::memset(s, 0, sizeof(double) * slot_size);
        continue;
      }
      if (!touching && fix_ != nullptr)
        fix_->begin({.first = fix_->body(i), .second = wall, .normal = n}, fix_->wall_key(i, this));
      if (!setup || !touching)
        dembreak_lammps::store_lane(lanes, l, s);
      s[slot_size - 1] = 1.0;
      if (work && lanes.share_i[l] > 0.0) { // SPEC §10: the whole overlap
        if (doubles) {
          sums[i].work += lanes.work_i[l];
          sums[i].net += lanes.net_i[l];
        } else if (fixed) {
          fix_->add_fixed_work(i, lanes.work_i[l], lanes.net_i[l]);
        }
      }
      // Force and torque: added after the pair style's sums, one contact per atom and wall, the
      // walls in the order of the fixes, so independent of the atom order too.
      const vec3 force = law::batch::at(lanes.force, l); // on the particle
      for (int k = 0; k < 3; ++k) {
        f[i][k] += force[k];
        torque[i][k] -= radius[i] * lanes.lever[k][l];
      }
      // The wall's loads (the reaction) and the power it gives the particle.
      const vec3 arm = touches[l].point - centre;
      const vec3 on_wall_torque = -arm.cross(force);
      for (int k = 0; k < 3; ++k) {
        load_[k] -= force[k];
        load_[3 + k] += on_wall_torque[k];
      }
      if (moves)
        load_[6] += force.dot(pose_.velocity_at(touches[l].point));
    }
    loaded = 0;
  };

  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit))
      continue;
    const double* s = &slots_[static_cast<std::size_t>(i) * slot_size];
    const auto touch = contact(i);
    const bool touching = s[slot_size - 1] != 0.0;
    if (touch.overlap <= 0.0 && !touching)
      continue;
    const int l = loaded;
    // The relative velocity: the particle's less the wall's at the contact point (SPEC §13).
    const vec3 wall_velocity = moves ? pose_.velocity_at(touch.point) : vec3::Zero();
    lanes.load_body(l, constants_[atom->type[i]], touch.normal, touch.overlap, radius[i], rmass[i],
                    vec3(v[i][0], v[i][1], v[i][2]) - wall_velocity,
                    radius[i] * vec3(omega[i][0], omega[i][1], omega[i][2]));
    lanes.share_i[l] = work ? fix_->wall_share(atom->type[i]) : 0.0;
    lanes.share_j[l] = 0.0;
    lanes.load_history(l, dembreak_lammps::load_history(s, touching));
    atoms[l] = i;
    touches[l] = touch;
    if (++loaded == law::batch::lanes)
      finish();
  }
  if (loaded > 0)
    finish();
  // The work by the trapezoidal rule on the power over the steps; a run's setup (forces from the
  // full-step velocities) starts the trapezoid only before the first step.
  if (!setup) {
    work_ += 0.5 * dt * (last_power_ + load_[6]);
    stepped_ = true;
  }
  if (!setup || !stepped_)
    last_power_ = load_[6];
}

double FixDembreakWall::compute_scalar() {
  double total = 0.0;
  MPI_Allreduce(&energy_, &total, 1, MPI_DOUBLE, MPI_SUM, world);
  return total;
}

double FixDembreakWall::compute_vector(int n) {
  if (reduced_step_ != update->ntimestep) { // one reduction per force evaluation
    std::array<double, 8> local{};
    std::copy(load_.begin(), load_.end(), local.begin());
    local[7] = work_;
    MPI_Allreduce(local.data(), total_.data(), 8, MPI_DOUBLE, MPI_SUM, world);
    reduced_step_ = update->ntimestep;
  }
  return total_[static_cast<std::size_t>(n)];
}

void FixDembreakWall::write_restart(FILE* fp) {
  // The motion's time origin, the work and the last step's power summed over ranks, and whether
  // a step was made (rank 0 writes).
  const double local[2] = {work_, last_power_};
  double total[2] = {0.0, 0.0};
  MPI_Allreduce(local, total, 2, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me == 0) {
    const double data[4] = {static_cast<double>(time_origin_), total[0], total[1],
                            stepped_ ? 1.0 : 0.0};
    const int size = sizeof(data);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(data, sizeof(double), 4, fp);
  }
}

void FixDembreakWall::restart(char* buf) {
  const auto* data = reinterpret_cast<const double*>(buf);
  time_origin_ = static_cast<bigint>(data[0]);
  const bool root = comm->me == 0; // the sums over ranks stay the totals
  work_ = root ? data[1] : 0.0;
  last_power_ = root ? data[2] : 0.0;
  stepped_ = data[3] != 0.0;
}

long FixDembreakWall::count_overlaps() const {
  long count = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && contact(i).overlap > 0.0 &&
        (fix_ == nullptr || fix_->body(i).is_particle()))
      count++;
  return count;
}

std::optional<dembreak::contact_event<int>> FixDembreakWall::close_contact(int i) {
  double* s = &slots_[static_cast<std::size_t>(i) * slot_size];
  if (s[slot_size - 1] == 0.0)
    return std::nullopt;
  const vec3 n = contact(i).normal;
  FixDembreak::event e{.first = fix_->body(i),
                       .second =
                           FixDembreak::body_type::geometry(youngs_ / (1.0 - poisson_ * poisson_)),
                       .e_norm = std::max(s[9], 0.0),
                       .e_tang = std::max(s[10], 0.0),
                       .normal = n,
                       .overlap = std::max(s[11] - s[12], 0.0)};
  energy_ += e.e_norm + e.e_tang;
  std::memset(s, 0, sizeof(double) * slot_size);
  return e;
}

void FixDembreakWall::add_loaders(dembreak::compression::approach* out) const {
  for (int i = 0; i < atom->nlocal; i++) {
    const double* s = &slots_[static_cast<std::size_t>(i) * slot_size];
    if (s[slot_size - 1] != 0.0 && fix_->wall_share(atom->type[i]) > 0.0)
      out[i].add_prescribed(s[dembreak_lammps::closing_slot]);
  }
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
