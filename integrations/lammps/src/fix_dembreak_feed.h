// fix dembreak/feed: particles fed at a mass rate into a box, their sizes from a size distribution
// (issue 20; the same sizes as minidem's feed, examples/minidem/feed_sizes.hpp).
//
//   fix ID all dembreak/feed TYPE RATE xlo xhi ylo yhi zlo zhi
//       classes N lo1 hi1 f1 ... loN hiN fN | sizes N d1 ... dN
//       [within log|linear] [velocity vx vy vz] [seed S] [attempts N] [every N]
//       [start T] [stop T] [density RHO] [file FILE]
//
// RATE in kg/s; classes: diameters [lo, hi] (m) with their mass fractions (normalised), sizes
// inside a class uniform in log d (default) or in d; sizes: diameters taken in turn. A particle
// is due when RATE · (t − start) reaches the mass fed plus its own mass. Every `every` steps
// (default 100) while one is due, the fix inserts the due particles at the next step's
// pre_exchange: uniform positions in the box (the sphere inside it) where it overlaps no atom;
// after `attempts` (default 100) draws a particle waits for the next try (a full box: a choke
// feed). The box must be clear of walls. The density is the type's material's (fix dembreak),
// or `density`. New atoms get type TYPE, the group of this fix, velocity v, IDs above every ID
// present in the order of insertion (the same on any number of ranks), and their breakage state
// from fix dembreak (uid = atom ID). Global vector: 1 mass fed (kg), 2 particles fed, 3 tries
// that found a due particle no room. `file`: each fed particle a row of FILE (rank 0): time, uid,
// material (index in fix dembreak's materials), size, mass.
#pragma once

#include "fix.h"

#include "../../../examples/minidem/feed_sizes.hpp"

#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixDembreakFeed : public Fix {
public:
  /// The size distribution, as minidem's feed_options has it (basic_feed_sizes).
  struct size_options {
    std::vector<minidem::size_class> classes;
    bool log_uniform = true;
    std::vector<double> sizes;
    std::uint64_t seed = 1;
  };

  FixDembreakFeed(class LAMMPS*, int, char**);
  ~FixDembreakFeed() override;
  FixDembreakFeed(const FixDembreakFeed&) = delete;
  FixDembreakFeed& operator=(const FixDembreakFeed&) = delete;

  int setmask() override;
  void init() override;
  void end_of_step() override;
  void pre_exchange() override;
  double compute_vector(int) override;
  void* extract(const char*, int&) override;
  void write_restart(FILE*) override;
  void restart(char*) override;

private:
  [[nodiscard]] double time() const;
  [[nodiscard]] bool due() const;
  void draw_next();
  bool place(std::vector<double>& near);

  int type_ = 0;
  double rate_ = 0.0, start_ = 0.0, stop_ = 0.0, density_ = 0.0;
  double lo_[3] = {}, hi_[3] = {}, velocity_[3] = {};
  int attempts_ = 100, every_ = 100;
  size_options options_;
  std::unique_ptr<minidem::basic_feed_sizes<size_options>> sizes_;
  double next_diameter_ = 0.0, next_mass_ = 0.0, mass_ = 0.0, count_ = 0.0, waiting_ = 0.0;
  bigint insert_step_ = -1;
  bigint step0_ = -1; // the clock: t0_ at step step0_, then update->dt per step
  double t0_ = 0.0;
  std::string file_;
  std::ofstream csv_;
  int material_ = 0;
  double radius_ = 0.0; // extract("radius")
};

} // namespace LAMMPS_NS
