// fix dembreak/wall: a plane or a cylinder, fixed or in a prescribed motion (host/motion.hpp),
// with the contact law of pair granular/dembreak (SPEC §13) and the same energy accounting; the
// wall's velocity at the contact point enters the law. Contact begins and ends go to fix
// dembreak (SPEC §11) with the wall as geometry of stiffness Y/(1 − ν²), the compression work
// into its per-atom sums (SPEC §10), the wall as a body in prescribed motion.
//
//   fix ID group dembreak/wall xplane|yplane|zplane lo|hi POS Y nu e mu [move ...]
//   fix ID group dembreak/wall plane px py pz nx ny nz Y nu e mu [move ...]
//   fix ID group dembreak/wall cylinder px py pz ax ay az R inside|outside Y nu e mu
//                              [spin OMEGA | move ...]
//   fix ID group dembreak/wall mesh FILE SCALE Y nu e mu [move ...]
//   move translate vx vy vz | move rotate px py pz ax ay az period
//        | move swing px py pz ax ay az amplitude frequency phase
//
// lo: the plane bounds the particles from below (they stay at coordinate > POS); hi: from above.
// plane: through p with the normal n pointing to the particles. cylinder: axis through p along
// a, radius R, particles inside (a drum) or outside; spin: turning about its own axis at Ω
// (rad/s, right-handed about a). mesh: an STL file (host/stl.hpp, coordinates × SCALE), a
// two-sided surface with one contact per sphere at its closest point (host/mesh.hpp). The motion's
// time is counted from the step the fix is defined. Per-atom contact history migrates with atoms
// and goes to restart files, the motion's time origin and the work too. Global scalar: the
// dissipated energy (J) of the wall contacts that have ended. Global vector (8), this step's loads:
// 1–3 force on the wall (N), 4–6 torque on the wall about its centre (N·m: the pivot of
// rotate/swing, else the plane's point, the cylinder's axis point or the origin for a mesh), 7
// power Σ F·v (W: force on each particle · wall velocity at its contact), 8 work ∫ power dt (J,
// trapezoidal: the energy the wall gave the particles). All summed over ranks, once per step when
// asked.
#pragma once

#include "fix.h"

#include "history_slots.h"

#include <dembreak/concepts.hpp>
#include <dembreak/host/cylinder.hpp>
#include <dembreak/host/mesh.hpp>
#include <dembreak/host/motion.hpp>

#include <array>
#include <memory>
#include <optional>
#include <vector>

namespace LAMMPS_NS {

class FixDembreak;

class FixDembreakWall : public Fix {
public:
  // δ_t (3), F_nd (3), F_t (3), E_norm, E_tang, δ, δ0, closing speed (history_slots.h), touching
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
  double compute_vector(int) override;
  void write_restart(FILE*) override;
  void restart(char*) override;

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
  /// Ends owned atom i's open contact with the wall, if any, and returns it for the model's
  /// cascade of a breaking particle's contacts (SPEC §3; fix dembreak reports it in order).
  [[nodiscard]] std::optional<dembreak::contact_event<int>> close_contact(int i);
  /// SPEC §10, the stressing event's K: adds to out[i], for each owned atom i the wall compresses,
  /// the wall as a body in prescribed motion closing at the last step's closing speed.
  void add_loaders(dembreak::compression::approach* out) const;

private:
  using vec3 = dembreak::host::vec3;
  /// Overlap, normal from the wall to atom i and contact point, in the wall's current pose.
  [[nodiscard]] dembreak::host::cylinder_touch contact(int i) const;
  void parse_motion(int narg, char** arg, int iarg);
  void place(); // the wall's pose at this step (pose_, plane_point_, plane_normal_, now_)

  enum class shape { plane, cylinder, mesh };
  shape shape_ = shape::plane;
  vec3 plane_point0_ = vec3::Zero(), plane_normal0_{0.0, 0.0, 1.0}; // plane, reference pose
  vec3 plane_point_ = vec3::Zero(), plane_normal_{0.0, 0.0, 1.0};   // plane, now
  dembreak::host::cylinder cylinder0_{}, cylinder_{};               // reference pose, now
  std::unique_ptr<const dembreak::host::mesh_surface> mesh_;        // mesh, reference pose
  dembreak::host::motion motion_{};
  dembreak::host::motion::pose pose_{}; // now; velocities at the middle of the step
  bigint time_origin_ = 0;              // step at which the motion's time is 0
  // This rank's loads of the last force evaluation: force (3), torque (3), power; the work so
  // far (J); the power of the force evaluation before (trapezoidal rule).
  std::array<double, 7> load_{};
  double work_ = 0.0, last_power_ = 0.0;
  bool stepped_ = false;          // a time step has been made (the trapezoid continues across runs)
  std::array<double, 8> total_{}; // summed over ranks at step reduced_step_
  bigint reduced_step_ = -1;
  double youngs_ = 0.0, poisson_ = 0.0, restitution_ = 1.0, friction_ = 0.0;
  std::vector<double> slots_;
  std::vector<dembreak::host::hertz_mindlin::pair_constants> constants_; // per particle type
  FixDembreak* fix_ = nullptr;
  double energy_ = 0.0; // this rank's ended contacts
};

} // namespace LAMMPS_NS
