// Checkpoints of minidem (README "Checkpoint and resume"): the whole state of an engine between
// steps and of the run around it, in a dembreak::io::checkpoint file of kind "minidem <version>".
//
// One section per part, each written and read by one function that lists the part's fields once
// (checkpoint_access::particles_part, ...: the same list serves saving and loading):
//   particles   every per-particle array, the free slots (in heap order) and the mass flows;
//   bodies      per body its mutable state: plane, ball, travel, pose, reach, moves since the
//               rebuild, loads and work (name, shape, surface and motion come from the scenario);
//   neighbours  the pairs, contact histories (tangential springs, energies, overlaps), open
//               flags, incidence, reference positions and build count of the neighbour list;
//   engine      the force loop's arrays of the last rebuild (blocks, pair kinds, sibling flags,
//               overlap shares, cross-block slots, mesh triangles; of the per-step scratch only
//               the lengths), the energy sums, time, time step, step, broken count, next uid;
//   model       the breakage model's own state (breakage_model::save_state);
//   run         what the run loop holds (struct run_state): the scenario, steps, cycle, the
//               streamed files' lengths.
// Not saved: scratch and timing (the threads' split follows measured speeds and changes no
// result), and what the scenario rebuilds (materials, contact constants, family tables).
#pragma once

#include <dembreak/io/checkpoint.hpp>
#include <dembreak/version.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine.hpp"

namespace minidem {

namespace ck = dembreak::io::checkpoint;

/// The kind a minidem checkpoint is written as: a checkpoint of another version is refused.
inline std::string checkpoint_kind() {
  return std::string("minidem ") + dembreak::version_string;
}

/// What the run loop of minidem (minidem.cpp) holds besides the engine.
struct run_state {
  std::string scenario_file; // absolute path: the scenario's relative paths start from it
  std::string scenario;      // its JSON after --set, as run
  std::uint64_t seed = 0;    // --seed, if has_seed
  bool has_seed = false;
  std::uint64_t threads = 0;        // --threads (0: the scenario's)
  std::uint64_t next = 0;           // the loop's counter k of the next step
  std::uint64_t steps = 0;          // steps to run (without "run": {"time"})
  std::uint64_t cycle = 0;          // repeated impacts: cycles done
  std::uint64_t start_count = 0;    // particles at the start
  std::uint64_t particle_steps = 0; // Σ particles per step so far (the speed in the summary)
  std::uint64_t impact_breakages = 0, compression_breakages = 0; // logged so far, by rule
  std::string flow; // the feed's, the discharge's and the flow window's state (minidem.cpp)
  // The files written as the run goes (walls.csv, breakages.csv, ...) and their lengths in bytes
  // at the checkpoint: resume cuts them there and appends.
  std::vector<std::pair<std::string, std::uint64_t>> files;
};

namespace checkpoint_io {

// A writer's and a reader's view of one list of fields (Io(x, y, ...)).
struct saver;
struct loader;

// Every field type, declared first so that the visitors below find them all.
template <class T>
requires std::is_arithmetic_v<T>
void put(ck::writer& w, T x) {
  w.value(x);
}
template <class T>
requires std::is_arithmetic_v<T>
void get(ck::reader& r, T& x) {
  x = r.value<T>();
}
inline void put(ck::writer& w, const vec3& x);
inline void get(ck::reader& r, vec3& x);
inline void put(ck::writer& w, const Eigen::Vector3f& x);
inline void get(ck::reader& r, Eigen::Vector3f& x);
inline void put(ck::writer& w, const Eigen::Matrix3d& x);
inline void get(ck::reader& r, Eigen::Matrix3d& x);
inline void put(ck::writer& w, const std::string& x) {
  w.text(x);
}
inline void get(ck::reader& r, std::string& x) {
  x = r.text();
}
inline void get(ck::reader& r, dembreak::particle_state& x) {
  x = ck::get_particle_state(r);
}
template <class T, std::size_t N> void put(ck::writer& w, const std::array<T, N>& x);
template <class T, std::size_t N> void get(ck::reader& r, std::array<T, N>& x);
template <class T> void put(ck::writer& w, const std::vector<T>& x);
template <class T> void get(ck::reader& r, std::vector<T>& x);
template <class A, class B> void put(ck::writer& w, const std::pair<A, B>& x);
template <class A, class B> void get(ck::reader& r, std::pair<A, B>& x);
inline void put(ck::writer& w, const contact_law::history& x);
inline void get(ck::reader& r, contact_law::history& x);
// Structs, by a list of their fields (fields_of below).
template <class T>
requires requires(saver& s, T& x) {
  fields_of(s, x);
}
void put(ck::writer& w, const T& x);
template <class T>
requires requires(loader& l, T& x) {
  fields_of(l, x);
}
void get(ck::reader& r, T& x);

struct saver {
  ck::writer& w;
  template <class... T> void operator()(const T&... x) { (put(w, x), ...); }
};
struct loader {
  ck::reader& r;
  template <class... T> void operator()(T&... x) { (get(r, x), ...); }
};

inline void put(ck::writer& w, const vec3& x) {
  w.f64(x[0]), w.f64(x[1]), w.f64(x[2]);
}
inline void get(ck::reader& r, vec3& x) {
  x[0] = r.f64(), x[1] = r.f64(), x[2] = r.f64();
}
inline void put(ck::writer& w, const Eigen::Vector3f& x) {
  for (int k = 0; k < 3; ++k)
    w.value(x[k]);
}
inline void get(ck::reader& r, Eigen::Vector3f& x) {
  for (int k = 0; k < 3; ++k)
    x[k] = r.value<float>();
}
inline void put(ck::writer& w, const Eigen::Matrix3d& x) {
  for (int k = 0; k < 9; ++k)
    w.f64(x.data()[k]);
}
inline void get(ck::reader& r, Eigen::Matrix3d& x) {
  for (int k = 0; k < 9; ++k)
    x.data()[k] = r.f64();
}
template <class T, std::size_t N> void put(ck::writer& w, const std::array<T, N>& x) {
  for (const auto& e : x)
    put(w, e);
}
template <class T, std::size_t N> void get(ck::reader& r, std::array<T, N>& x) {
  for (auto& e : x)
    get(r, e);
}
template <class T> void put(ck::writer& w, const std::vector<T>& x) {
  if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>)
    w.values(x);
  else
    w.each(x, [](ck::writer& o, const T& e) { put(o, e); });
}
template <class T> void get(ck::reader& r, std::vector<T>& x) {
  if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>)
    x = r.values<T>();
  else
    x = r.each<T>([](ck::reader& i) {
      T e{};
      get(i, e);
      return e;
    });
}
template <class A, class B> void put(ck::writer& w, const std::pair<A, B>& x) {
  put(w, x.first), put(w, x.second);
}
template <class A, class B> void get(ck::reader& r, std::pair<A, B>& x) {
  get(r, x.first), get(r, x.second);
}
// The library's structs, field by field.
template <class Io, class H> void history_fields(Io& io, H& x) {
  io(x.tangential_displacement, x.e_norm, x.e_tang, x.overlap, x.baseline, x.normal_damping_force,
     x.tangential_force);
}
inline void put(ck::writer& w, const contact_law::history& x) {
  saver s{w};
  history_fields(s, x);
}
inline void get(ck::reader& r, contact_law::history& x) {
  loader l{r};
  history_fields(l, x);
}
template <class T>
requires requires(saver& s, T& x) {
  fields_of(s, x);
}
void put(ck::writer& w, const T& x) {
  saver s{w};
  fields_of(s, const_cast<T&>(x)); // the saver only reads
}
template <class T>
requires requires(loader& l, T& x) {
  fields_of(l, x);
}
void get(ck::reader& r, T& x) {
  loader l{r};
  fields_of(l, x);
}

} // namespace checkpoint_io

// The fields of the engine's small structs (found by argument-dependent lookup).
template <class Io> void fields_of(Io& io, pair_entry& x) {
  io(x.i, x.j, x.with_body);
}
template <class Io> void fields_of(Io& io, plane& x) {
  io(x.point, x.normal, x.velocity, x.travel);
}
template <class Io> void fields_of(Io& io, sphere_body& x) {
  io(x.centre, x.velocity, x.force, x.radius, x.mass, x.fixed);
}
template <class Io> void fields_of(Io& io, wall_load& x) {
  io(x.force, x.torque, x.power, x.work);
}
template <class Io> void fields_of(Io& io, particles::flow& x) {
  io(x.mass, x.momentum);
}
template <class Io> void fields_of(Io& io, energy_split& x) {
  io(x.normal, x.tangential);
}

/// The parts of the state, each one function listing its fields for saving and loading alike.
struct checkpoint_access {
  template <class Io, class P> static void particles_part(Io& io, P& p) {
    io(p.position, p.velocity, p.angular_velocity, p.force, p.torque, p.radius, p.mass,
       p.inverse_mass, p.inverse_inertia, p.material, p.alive, p.state, p.origin, p.inserted,
       p.removed, p.free_);
  }
  template <class Io, class B> static void body_part(Io& io, B& b) {
    io(b.wall, b.ball, b.travelled, b.moved_since_rebuild, b.pose.rotation, b.pose.translation,
       b.pose.centre, b.pose.angle, b.pose.velocity, b.pose.spin, b.reach, b.swept_since_rebuild,
       b.load);
  }
  template <class Io, class L> static void neighbours_part(Io& io, L& l) {
    io(l.pairs, l.history, l.open, l.start, l.incidence, l.builds, l.reference_);
  }
  template <class Io, class E> static void engine_part(Io& io, E& e) {
    io(e.kind_, e.siblings_, e.pair_shares_, e.body_shares_, e.block_start_, e.block_of_,
       e.block_pairs_, e.cross_start_, e.cross_slot_, e.mesh_start_, e.mesh_near_,
       e.compression_work_, e.net_work_, e.body_pairs_, e.dissipated_, e.supplied_.kinetic,
       e.supplied_.stored, e.supplied_.walls, e.supplied_.potential_in, e.supplied_.potential_out,
       e.time_, e.dt_, e.set_up_, e.added_mass_, e.removed_mass_, e.steps_, e.broken_, e.next_uid_,
       e.structure_changed_);
    length_only(io, e.cross_);      // zero between steps (finish_block clears each slot)
    length_only(io, e.body_force_); // of one step: read only for pairs it set in that step
    length_only(io, e.closing_);    // of one step: phase 1 sets what phase 2 reads
  }
  /// A vector whose elements are all default values between steps or are set before they are
  /// read in the next: only its length.
  template <class Io, class V> static void length_only(Io& io, V& v) {
    std::uint64_t n = v.size();
    io(n);
    if constexpr (std::is_same_v<Io, checkpoint_io::loader>)
      v.assign(std::size_t(n), {});
  }
  template <class Io, class R> static void run_part(Io& io, R& r) {
    io(r.scenario_file, r.scenario, r.seed, r.has_seed, r.threads, r.next, r.steps, r.cycle,
       r.start_count, r.particle_steps, r.impact_breakages, r.compression_breakages, r.flow,
       r.files);
  }

  template <class Part, class T> static ck::writer save_part(const Part& part, const T& x) {
    ck::writer w;
    checkpoint_io::saver s{w};
    part(s, x);
    return w;
  }
  template <class Part, class T>
  static void load_part(const ck::file& f, const char* name, const Part& part, T& x) {
    auto r = f.section(name);
    checkpoint_io::loader l{r};
    part(l, x);
    r.finish();
  }

  /// The checkpoint of engine `e` and run `run`.
  static ck::file save(const engine& e, const run_state& run) {
    ck::file f;
    const auto particles = [](auto& io, auto& p) { particles_part(io, p); };
    const auto bodies = [](auto& io, auto& b) {
      io(std::uint64_t(b.size()));
      for (auto& x : b)
        body_part(io, x);
    };
    const auto neighbours = [](auto& io, auto& l) { neighbours_part(io, l); };
    const auto state = [](auto& io, auto& x) { engine_part(io, x); };
    const auto loop = [](auto& io, auto& r) { run_part(io, r); };
    f.add("particles", save_part(particles, e.particles_));
    f.add("bodies", save_part(bodies, e.bodies_));
    f.add("neighbours", save_part(neighbours, e.list_));
    f.add("engine", save_part(state, e));
    f.add("run", save_part(loop, run));
    if (e.model_) {
      std::ostringstream model;
      e.model_->save_state(model);
      f.add_bytes("model", model.str());
    }
    return f;
  }

  /// The run state of a verified checkpoint.
  static run_state run_of(const ck::file& f) {
    run_state run;
    load_part(
        f, "run", [](auto& io, auto& r) { run_part(io, r); }, run);
    return run;
  }

  /// Restores engine `e`, built from the checkpoint's scenario (a fresh engine: on an error,
  /// discard it), from checkpoint `f`, verified whole by read_checkpoint.
  static void restore(const ck::file& f, engine& e) {
    if (f.has("model") != bool(e.model_))
      throw dembreak::parse_error(f.source() + ": the checkpoint has " +
                                  (f.has("model") ? "" : "no ") +
                                  "breakage and its scenario the other");
    // First what may refuse it (the bodies' count, the model's fingerprint); the model's state
    // is swapped in whole or not at all. Then the rest, from a file already verified whole.
    if (const auto count = f.section("bodies").u64(); count != e.bodies_.size())
      throw dembreak::parse_error(f.source() + ": " + std::to_string(count) +
                                  " bodies, the scenario has " + std::to_string(e.bodies_.size()));
    if (e.model_) {
      std::istringstream model(f.bytes("model"));
      e.model_->load_state(model, f.source() + ": section 'model'");
    }
    load_part(
        f, "particles", [](auto& io, auto& p) { particles_part(io, p); }, e.particles_);
    const auto n = e.particles_.slots();
    for (const auto size :
         {e.particles_.velocity.size(), e.particles_.angular_velocity.size(),
          e.particles_.force.size(), e.particles_.torque.size(), e.particles_.radius.size(),
          e.particles_.mass.size(), e.particles_.inverse_mass.size(),
          e.particles_.inverse_inertia.size(), e.particles_.material.size(),
          e.particles_.alive.size(), e.particles_.state.size(), e.particles_.origin.size()})
      if (size != n)
        throw dembreak::parse_error(f.source() + ": particle arrays of unequal length");
    load_part(
        f, "bodies",
        [](auto& io, auto& b) {
          std::uint64_t count = 0;
          io(count);
          for (auto& x : b)
            body_part(io, x);
        },
        e.bodies_);
    load_part(
        f, "neighbours", [](auto& io, auto& l) { neighbours_part(io, l); }, e.list_);
    load_part(
        f, "engine", [](auto& io, auto& x) { engine_part(io, x); }, e);
  }
};

/// Writes the checkpoint of `e` and `run` to dir/checkpoint atomically: to dir/checkpoint.tmp,
/// fsync, rename over dir/checkpoint, fsync of the directory. Throws naming the file on failure.
inline void write_checkpoint(const std::filesystem::path& dir, const engine& e,
                             const run_state& run) {
  std::ostringstream bytes;
  ck::write_file(bytes, checkpoint_kind(), checkpoint_access::save(e, run));
  const std::string text = bytes.str();
  const auto tmp = (dir / "checkpoint.tmp").string(), file = (dir / "checkpoint").string();
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error("minidem: writing " + tmp + " failed: " + what + " (" +
                             std::strerror(errno) + ")");
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    fail("open");
  for (std::size_t at = 0; at < text.size();) {
    const auto n = ::write(fd, text.data() + at, text.size() - at);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0) {
      ::close(fd);
      fail("write");
    }
    at += std::size_t(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("fsync");
  }
  if (::close(fd) != 0)
    fail("close");
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec)
    throw std::runtime_error("minidem: renaming " + tmp + " to " + file + " failed (" +
                             ec.message() + ")");
  if (const int d = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); d >= 0) {
    ::fsync(d); // the rename itself on disk
    ::close(d);
  }
}

/// Reads and verifies checkpoint `file` whole (ck::read_file).
inline ck::file read_checkpoint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw dembreak::parse_error(file.string() + ": cannot read the checkpoint");
  return ck::read_file(in, file.string(), checkpoint_kind());
}

} // namespace minidem
