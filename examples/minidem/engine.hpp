// The minidem engine: particles, bodies, neighbour list, contact law and integrator tied together,
// and the host side of dembreak (SPEC §9–11, DESIGN "The reference mini-DEM"); the members
// that talk to the breakage model are defined in breakage_host.hpp.
//
// One step (velocity Verlet, integrator.hpp), in one parallel region with barriers between the
// parts (each thread takes the particles of its blocks throughout, a contiguous range sized to
// the threads' measured speeds, balance.hpp; kick and drift those of the last rebuild):
//   1. kick + drift of particles; then on one thread: free bodies kick and drift, a piston moves
//      by its prescribed velocity, queued particles break (below), and the neighbour list is
//      rebuilt if stale (or after insertion / deletion);
//   2. contact forces over blocks of particle ids (engine_options::block_size): phase 1
//      takes the pairs (i, j) of a block's particles i in pair order and adds each force to i,
//      and to j when j is in the same block; phase 2 adds, per particle, the pairs from earlier
//      blocks in pair order, and then kicks the particle (its force is complete). The blocks,
//      not the threads, fix every sum, so results are bit-identical for any thread count. The
//      contacts go through the contact law eight at a time (contact_law::batch: gathered,
//      evaluated in one vectorized loop, scattered in pair order). With breakage, the loading
//      contacts of particles with ≥ 2 contacts (counted at the start of the step) give their
//      work to E_comp (SPEC §10) in the same loops, summed per particle and handed to the model
//      once per particle (on_compression);
//   3. after the region: the bodies' second kick; contact begins and ends in pair order (ends
//      with the contact's dissipated energies);
//   4. between steps: particles that left the bounds are removed (lost), and the time step
//      follows the smallest particle (a fraction of its Rayleigh time, SPEC §9, §13).
// The particles queued for breakage in a step are replaced by the model's fragments in the next,
// right after its first kick and drift, in the serial part of 1 (break_pending, which ends their
// contacts through the engine's closer, breakage_host.hpp): as a LAMMPS step does in
// pre_exchange, so that the parent's force acts on it for that half step and the fragments start
// from there.
// Before the first step that has particles, parts 1–3 run once with dt = 0 for the forces F(0)
// of the first kick (as LAMMPS's setup does): the overlaps of that initial configuration are
// real contacts. A particle inserted later starts with its weight as its force
// (particles::insert); with overlap_baseline its contacts begin from the overlap beyond one
// step of approach, with no force.
// With breakage switched off (no enable_breakage) it is a plain DEM.
#pragma once

#include <dembreak/breakage_model.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "adapter.hpp"
#include "balance.hpp"
#include "integrator.hpp"
#include "law.hpp"
#include "neighbours.hpp"
#include "particles.hpp"
#include "schedule.hpp"
#include "walls.hpp"

namespace minidem {

/// A particle material as the engine needs it.
struct material {
  std::string name;
  double density;            // kg/m³
  elastic_constants elastic; // E, ν
};

struct engine_options {
  vec3 gravity{0.0, 0.0, -9.81};   // m/s²
  double skin = 1e-3;              // m, Verlet skin
  double restitution = 0.5;        // -, particle–particle
  double friction = 0.5;           // -, particle–particle
  double time_step = 0.0;          // s; 0: rayleigh_fraction · T_R of the smallest particle
  double rayleigh_fraction = 0.05; // -, SPEC §9: 5 % for drops, 1 % for the confined DWT
  int threads = 1;
  // Contacts that begin overlapped (fragments, SPEC §9) start from that overlap as a baseline
  // (contact_law.hpp), so that placement creates no energy; false: the full overlap repels.
  // The contacts of the particles present at the first step always repel (step).
  bool overlap_baseline = true;
  std::optional<std::pair<vec3, vec3>> bounds; // m, particles leaving this box are lost
  // Particle ids per block of the force loop; 0: as many blocks as max(1024, ⌈n/8⌉) ids would
  // give for n particle slots, cut at equal work at each rebuild (see make_blocks). The blocks,
  // not the threads, fix the order of every force sum, so results are bit-identical for any
  // thread count (at one block size); larger blocks have fewer pairs across blocks (on the 40k
  // bed, blocks of 1024 ids are thinner than a layer), smaller ones balance threads better. The
  // automatic size gives at most 8 blocks above 8192 particles: with more than 8 threads, set a
  // size.
  std::size_t block_size = 0;
  // The threads' relative speeds (one per thread, > 0): each thread runs a contiguous range of
  // blocks sized to its speed, fixed. Empty: the speeds are measured every step and the ranges
  // follow them (balance.hpp), so that a slower core gets fewer blocks. Results do not depend on
  // it.
  std::vector<double> thread_weights;
};

/// Dissipated energy (J), normal and tangential parts (SPEC §13).
struct energy_split {
  double normal = 0.0;
  double tangential = 0.0;
};

class engine {
public:
  using model_type = dembreak::breakage_model<particles, dembreak::selectable_config>;
  using event = model_type::event;
  using body_of = dembreak::contact_body<std::size_t>;
  using approach_sums = dembreak::compression::approach; // a particle's loaders this step

  engine(std::vector<material> materials, engine_options options)
      : materials_(std::move(materials)), options_(options), list_(options.skin) {
    particles_.gravity = options_.gravity;
    if (materials_.empty())
      throw std::invalid_argument("minidem: at least one material");
    if (!(options_.skin > 0.0))
      throw std::invalid_argument("minidem: skin must be > 0 (m)");
    if (!(options_.restitution > 0.0 && options_.restitution <= 1.0))
      throw std::invalid_argument("minidem: restitution must be in (0, 1]");
    if (!(options_.friction >= 0.0))
      throw std::invalid_argument("minidem: friction must be >= 0");
    if (!(options_.time_step >= 0.0) ||
        !(options_.rayleigh_fraction > 0.0 && options_.rayleigh_fraction <= 1.0))
      throw std::invalid_argument("minidem: time_step >= 0 and rayleigh_fraction in (0, 1]");
    if (options_.threads < 1)
      throw std::invalid_argument("minidem: threads must be >= 1");
    if (!options_.thread_weights.empty() &&
        options_.thread_weights.size() != std::size_t(options_.threads))
      throw std::invalid_argument(
          "minidem: thread_weights has " + std::to_string(options_.thread_weights.size()) +
          " values for " + std::to_string(options_.threads) + " threads (one per thread, or none)");
    for (const double w : options_.thread_weights)
      if (!(w > 0.0) || !std::isfinite(w))
        throw std::invalid_argument("minidem: thread_weights must be finite and > 0, not " +
                                    std::to_string(w));
    balance_ = balance::tracker(options_.thread_weights);
    const std::size_t nm = materials_.size();
    pair_constants_.resize(nm * nm);
    for (std::size_t a = 0; a < nm; ++a)
      for (std::size_t b = 0; b < nm; ++b)
        pair_constants_[a * nm + b] = contact_law::pair_constants::make(
            materials_[a].elastic, materials_[b].elastic, options_.restitution, options_.friction);
  }

  /// Switches breakage on: one dembreak material per engine material, in the same order.
  /// Call before adding particles.
  void enable_breakage(std::vector<dembreak::material> m, const dembreak::model_options& o,
                       dembreak::mass_balance::selectable balance = {});

  std::size_t add_body(const body& b) {
    if (b.kind == body::shape::sphere && !b.ball.fixed && !(b.ball.mass > 0.0))
      throw std::invalid_argument("minidem: body '" + b.name + "' needs a mass > 0 (kg)");
    if (!(b.restitution > 0.0 && b.restitution <= 1.0) || !(b.friction >= 0.0))
      throw std::invalid_argument("minidem: body '" + b.name +
                                  "': restitution in (0, 1], "
                                  "friction >= 0");
    if (b.kind == body::shape::mesh && !b.surface)
      throw std::invalid_argument("minidem: mesh body '" + b.name + "' has no surface");
    if (b.motion.moves() && (b.kind == body::shape::sphere || b.wall.velocity.norm() > 0.0))
      throw std::invalid_argument("minidem: body '" + b.name +
                                  "': a motion is for a plane without a velocity or a mesh");
    bodies_.push_back(b);
    place_body(bodies_.back());
    if (b.kind == body::shape::sphere && !b.ball.fixed)
      supply(b.ball.mass, b.ball.centre, 0.5 * b.ball.mass * b.ball.velocity.squaredNorm());
    // k = Y/(1 − ν²) of the body, as the model sees geometry (eq. III.4).
    body_stiffness_.push_back(b.elastic.youngs_modulus /
                              (1.0 - b.elastic.poisson_ratio * b.elastic.poisson_ratio));
    // A free loader's mass for the stressing-event energy; 0: in prescribed motion.
    body_mass_.push_back(b.kind == body::shape::sphere && !b.ball.fixed ? b.ball.mass : 0.0);
    for (const auto& m : materials_)
      body_constants_.push_back(
          contact_law::pair_constants::make(m.elastic, b.elastic, b.restitution, b.friction));
    structure_changed_ = true;
    return bodies_.size() - 1;
  }

  /// Adds a particle between steps; returns its id.
  std::size_t add_particle(particle_init p) {
    if (p.material >= materials_.size())
      throw std::invalid_argument("minidem: particle material index out of range");
    if (p.mass <= 0.0 && p.density <= 0.0)
      p.density = materials_[p.material].density;
    const std::size_t id = particles_.insert(p);
    const std::uint64_t uid = next_uid_++;
    if (model_)
      model_->on_particle_created(particles_, id, uid);
    else
      particles_.state[id].uid = uid;
    particles_.origin[id] = uid;
    added_mass_ += particles_.mass[id];
    supply(id);
    structure_changed_ = true;
    return id;
  }

  /// Removes a particle between steps: its contacts end (its partners get their energies, it
  /// is not damaged), its mass is lost.
  void remove_particle(std::size_t id);

  /// Puts a particle somewhere else between steps, with new velocities; its contacts end first
  /// and its force is its weight until the next step evaluates it.
  void relocate(std::size_t id, const vec3& position, const vec3& velocity,
                const vec3& angular_velocity) {
    if (id >= particles_.slots() || !particles_.alive[id])
      throw std::out_of_range("minidem: relocating a particle that does not exist");
    end_contacts_of(id, [&](const event& e) {
      if (model_)
        model_->on_contact_end(particles_, e);
    });
    take_back(id);
    particles_.position[id] = position;
    particles_.velocity[id] = velocity;
    particles_.angular_velocity[id] = angular_velocity;
    supply(id);
    particles_.start_force(id);
    structure_changed_ = true;
  }

  /// One step (see the top of this header). If it throws (a non-finite position, an error of
  /// the model), do not step the engine again: the contact begins and ends of that step are
  /// lost, so the model's contact counts would no longer match.
  void step() {
    if (structure_changed_)
      update_time_step();
    if (!set_up_) {
      // F(0), for the first kick of velocity Verlet: the same parts with dt = 0 move nothing
      // and add no energy. The contacts of the initial configuration are real (a bed read from
      // a data file keeps its forces); the overlap baseline is for particles inserted later.
      advance(0.0, false);
      set_up_ = particles_.count() > 0;   // else the particles added later are the initial ones
      supplied_.stored = stored_energy(); // of the initial overlaps
    }
    advance(dt_, options_.overlap_baseline);
    time_ += dt_;
    ++steps_;
    between_steps();
  }

  /// Replaces the particles queued for breakage by the model's fragments now. Each step does it
  /// after its first kick and drift (where a LAMMPS step does, in pre_exchange); call it between
  /// steps to count or move particles without the queued ones. The log gives them time `at`.
  void break_pending(double at);
  void break_pending() { break_pending(time_); }

  void run(std::size_t steps) {
    for (std::size_t k = 0; k < steps; ++k)
      step();
  }

  // --- state -----------------------------------------------------------------------------------
  [[nodiscard]] const particles& store() const noexcept { return particles_; }
  /// Mutable particles, for set-up between steps (positions, velocities); do not insert or
  /// remove through it (use add_particle / remove_particle), nor change radius or material (the
  /// neighbour list's cut-offs and per-pair material index come from them) or mass (the model's
  /// overlap shares are kept per pair of materials).
  [[nodiscard]] particles& store() noexcept { return particles_; }
  [[nodiscard]] const std::vector<body>& bodies() const noexcept { return bodies_; }
  [[nodiscard]] std::vector<body>& bodies() noexcept { return bodies_; }
  [[nodiscard]] const std::vector<material>& materials() const noexcept { return materials_; }
  [[nodiscard]] const engine_options& options() const noexcept { return options_; }
  [[nodiscard]] double time() const noexcept { return time_; }
  [[nodiscard]] std::size_t steps() const noexcept { return steps_; }
  [[nodiscard]] std::size_t broken() const noexcept { return broken_; }
  [[nodiscard]] std::size_t neighbour_builds() const noexcept { return list_.builds; }
  [[nodiscard]] const model_type* model() const noexcept { return model_.get(); }
  [[nodiscard]] const neighbour_list& neighbours() const noexcept { return list_; }
  /// The time step of the last step (s).
  [[nodiscard]] double last_time_step() const noexcept { return dt_; }
  /// The time step of the next step (s).
  [[nodiscard]] double time_step() {
    if (structure_changed_)
      update_time_step();
    return dt_;
  }

  /// Mass (kg): added with add_particle, in particles now, removed by remove_particle or by
  /// leaving the bounds.
  [[nodiscard]] double added_mass() const noexcept { return added_mass_; }
  [[nodiscard]] double removed_mass() const noexcept { return removed_mass_; }
  [[nodiscard]] double particle_mass() const {
    double m = 0.0;
    for (std::size_t k = 0; k < particles_.slots(); ++k)
      m += particles_.alive[k] ? particles_.mass[k] : 0.0;
    return m;
  }
  [[nodiscard]] vec3 momentum() const {
    vec3 p = vec3::Zero();
    for (std::size_t k = 0; k < particles_.slots(); ++k)
      if (particles_.alive[k])
        p += particles_.mass[k] * particles_.velocity[k];
    return p;
  }
  /// Translational + rotational kinetic energy of particles and free bodies (J).
  [[nodiscard]] double kinetic_energy() const {
    double e = 0.0;
    for (std::size_t k = 0; k < particles_.slots(); ++k)
      if (particles_.alive[k])
        e += 0.5 * particles_.mass[k] * particles_.velocity[k].squaredNorm() +
             0.5 * particles_.angular_velocity[k].squaredNorm() / particles_.inverse_inertia[k];
    for (const auto& b : bodies_)
      if (b.kind == body::shape::sphere && !b.ball.fixed)
        e += 0.5 * b.ball.mass * b.ball.velocity.squaredNorm();
    return e;
  }
  /// Gravitational potential energy −Σ m g·x (J).
  [[nodiscard]] double potential_energy() const {
    double e = 0.0;
    for (std::size_t k = 0; k < particles_.slots(); ++k)
      if (particles_.alive[k])
        e -= particles_.mass[k] * options_.gravity.dot(particles_.position[k]);
    for (const auto& b : bodies_)
      if (b.kind == body::shape::sphere && !b.ball.fixed)
        e -= b.ball.mass * options_.gravity.dot(b.ball.centre);
    return e;
  }
  /// Elastic energy stored in the open contacts (J): Hertz (8/15) E* √R* δ^(5/2) plus the
  /// tangential spring ½ S_t δ_t², from the last force evaluation.
  [[nodiscard]] double stored_energy() const {
    double e = 0.0;
    for (std::size_t c = 0; c < list_.pairs.size(); ++c) {
      const auto& h = list_.history[c];
      if (!h.touching())
        continue;
      const auto g = pair_geometry(c);
      const double delta = h.overlap - h.baseline;
      const double root = std::sqrt(g.r_star * delta);
      e += 8.0 / 15.0 * g.constants->e_star * root * delta * delta +
           0.5 * 8.0 * g.constants->g_star * root * h.tangential_displacement.squaredNorm();
    }
    return e;
  }
  /// Energy dissipated so far (J): ended contacts plus the open contacts' share.
  [[nodiscard]] energy_split dissipated() const {
    energy_split e = dissipated_;
    for (const auto& h : list_.history)
      if (h.touching()) {
        e.normal += h.e_norm;
        e.tangential += h.e_tang;
      }
    return e;
  }
  /// The energy supplied so far (J), an upper bound on kinetic + dissipated energy: the kinetic
  /// energy of every particle and free body when added (or relocated), the elastic energy of the
  /// initial overlaps, the work of gravity (potential energy when added − when removed − now) and
  /// of moving walls (|F · Δx| summed).
  [[nodiscard]] double supplied_energy() const {
    return supplied_.kinetic + supplied_.stored + supplied_.walls + supplied_.potential_in -
           supplied_.potential_out - potential_energy();
  }
  /// Throws, naming the energies, when kinetic + dissipated energy exceed 1.5 × supplied_energy()
  /// (+ 1 µJ): the run has blown up (a time step too large). O(particles + contacts): call it
  /// every so many steps.
  void check_energy() const {
    const auto d = dissipated();
    const double kinetic = kinetic_energy(), lost = d.normal + d.tangential;
    const double supplied = supplied_energy();
    if (kinetic + lost <= 1.5 * supplied + 1e-6)
      return;
    throw std::runtime_error(
        "minidem: the run has blown up at step " + std::to_string(steps_) + " (t = " +
        std::to_string(time_) + " s): kinetic (" + std::to_string(kinetic) + " J) + dissipated (" +
        std::to_string(lost) + " J) energy exceed 1.5 times the " + std::to_string(supplied) +
        " J that the initial motion, gravity and moving walls supplied; use a smaller time step "
        "(time_step.dt or time_step.rayleigh_fraction)");
  }

  /// Number of open contacts.
  [[nodiscard]] std::size_t contacts() const {
    std::size_t k = 0;
    for (const auto& h : list_.history)
      k += h.touching() ? 1 : 0;
    return k;
  }

  /// Moves the event log's records out of the model (none without breakage), for a host that
  /// writes them as it goes.
  [[nodiscard]] dembreak::event_log take_log() {
    return model_ ? model_->take_log() : dembreak::event_log{};
  }

private:
  friend struct checkpoint_access; // checkpoint.hpp: saves and restores the whole state
  struct geometry {
    const contact_law::pair_constants* constants;
    double r_star, m_star;
  };
  geometry pair_geometry(std::size_t c) const {
    const auto& e = list_.pairs[c];
    const auto& p = particles_;
    const std::size_t nm = materials_.size();
    if (e.with_body) {
      const auto t = bodies_[e.j].contact_with(p.position[e.i], p.radius[e.i]);
      return {&body_constants_[e.j * nm + p.material[e.i]], harmonic(p.radius[e.i], t.radius),
              harmonic(p.mass[e.i], t.mass)};
    }
    return {&pair_constants_[p.material[e.i] * nm + p.material[e.j]],
            harmonic(p.radius[e.i], p.radius[e.j]), harmonic(p.mass[e.i], p.mass[e.j])};
  }

  using clock = schedule::clock;
  using thread_scratch = schedule::thread_scratch;
  enum status : std::uint8_t { none = 0, began = 1, ended = 2 };

  void update_time_step() {
    if (options_.time_step > 0.0) {
      dt_ = options_.time_step;
      return;
    }
    double t_r = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < particles_.slots(); ++k)
      if (particles_.alive[k]) {
        const auto& m = materials_[particles_.material[k]];
        t_r = std::min(t_r, contact_law::rayleigh_time(particles_.radius[k], m.density, m.elastic));
      }
    if (std::isfinite(t_r))
      dt_ = options_.rayleigh_fraction * t_r;
    else if (!(dt_ > 0.0))
      dt_ = 1e-6; // no particles yet: any step, recomputed when some enter
  }

  /// One step of length dt (0: the forces now, moving nothing), parts 1–3 at the top; with
  /// `baseline` contacts that begin overlapped start from that overlap (contact_law.hpp).
  void advance(double dt, bool baseline) {
    const double half = 0.5 * dt;
    const std::size_t n = particles_.slots();
    constexpr std::size_t chunk = 128; // particles per pass of the first kick and the drift
    // Kick and drift take the blocks of the last rebuild (one before the first); the force loop
    // those after this step's rebuild, if any. One block: one thread.
    const std::size_t before = std::max<std::size_t>(1, block_start_.size() - 1);
    const int threads = before > 1 ? options_.threads : 1;
    scratch_.resize(std::size_t(threads));
    for (auto& s : scratch_)
      s.clear();
    // Each thread's blocks (balance.hpp), for the threads asked; OpenMP may give fewer, which
    // then split the blocks equally and measure nothing.
    if (threads > 1)
      balance_.split_for(std::size_t(threads), before);
    const auto& cut = balance_.cut();
    std::size_t ran = 1; // threads OpenMP gave the step
    // One parallel region per step (a barrier costs less than a region, and each thread keeps
    // its particles in its core's cache from the first kick to the second). Each part keeps its
    // own errors, so that a check after a barrier reads nothing the next part writes.
    auto phases = [&](std::size_t t, std::size_t nt) {
      auto& s = scratch_[t];
      if (t == 0)
        ran = nt;
      const auto share = [&](std::size_t blocks) {
        return nt > 1 && cut.size() == nt + 1 ? std::pair{cut[t], cut[t + 1]}
                                              : std::pair{blocks * t / nt, blocks * (t + 1) / nt};
      };
      const auto edge = [&](std::size_t k) { return k == before ? n : block_start_[k]; };
      const auto [kick_first, kick_last] = share(before);
      const std::size_t b = edge(kick_first), e = edge(kick_last);
      // Kick, drift and the move since the rebuild, a chunk at a time: each chunk's velocities
      // and positions are still in L1 for the second and third pass.
      s.displacement2 = 0.0;
      for (std::size_t c = b; c < e; c += chunk) {
        const std::size_t ce = std::min(e, c + chunk);
        integrator::kick(particles_, half, c, ce);
        integrator::drift(particles_, dt, c, ce);
        if (!structure_changed_)
          s.displacement2 = std::max(s.displacement2, list_.displacement2(particles_, c, ce));
      }
      schedule::barrier(nt);
      if (t == 0)
        s.guard(schedule::serial, [&] {
          move_bodies(half, dt);
          break_pending(time_ + dt); // where LAMMPS breaks them (pre_exchange): after the drift
          double d2 = 0.0;
          for (const auto& o : scratch_)
            d2 = std::max(d2, o.displacement2);
          const bool stale = structure_changed_ || list_.stale(particles_, bodies_, d2);
          structure_changed_ = true; // until done: after an exception the next step rebuilds
          if (stale)
            rebuild();
          if (nt == std::size_t(threads) && nt > 1) // the rebuild may change the blocks
            balance_.split_for(nt, block_pairs_.size() - 1);
        });
      schedule::barrier(nt);
      if (scratch_[0].error[schedule::serial])
        return;
      // Not a structured binding: the lambdas below capture them (clang before 16 cannot).
      const auto blocks = share(block_pairs_.size() - 1);
      const std::size_t first = blocks.first, last = blocks.second;
      const auto start = clock::now();
      s.guard(schedule::phase_1, [&] {
        for (std::size_t k = first; k < last; ++k)
          uses_net_work() ? force_block<true>(k, dt, baseline, s)
                          : force_block<false>(k, dt, baseline, s);
      });
      s.busy = clock::now() - start;
      schedule::barrier(nt);
      if (std::any_of(scratch_.begin(), scratch_.end(),
                      [](const auto& o) { return o.error[schedule::phase_1]; }))
        return;
      const auto second = clock::now();
      s.guard(schedule::phase_2, [&] {
        for (std::size_t k = first; k < last; ++k)
          finish_block(k, half);
      });
      s.busy += clock::now() - second;
    };
    if (threads == 1)
      phases(0, 1);
    else
      schedule::in_parallel(threads, phases);
    for (auto& s : scratch_)
      for (const auto& error : s.error)
        if (error)
          std::rethrow_exception(error);
    if (threads > 1 && ran == std::size_t(threads)) {
      busy_.resize(scratch_.size());
      for (std::size_t t = 0; t < scratch_.size(); ++t)
        busy_[t] = std::chrono::duration<double>(scratch_[t].busy).count();
      balance_.measured(busy_);
    }
    structure_changed_ = false;
    sum_body_loads(dt);
    for (auto& b : bodies_)
      if (b.kind == body::shape::sphere && !b.ball.fixed)
        b.ball.velocity += half * (b.ball.force / b.ball.mass + options_.gravity);
    process_events();
  }

  /// A body just added: its plane's unit normal, and a wall in a motion where the motion has
  /// it now (walls.hpp).
  void place_body(body& b) {
    b.wall.normal.normalize();
    b.motion.validate("body '" + b.name + "' motion");
    b.reference = b.wall;
    b.margin = options_.skin;
    if (b.kind == body::shape::mesh)
      b.reach = b.surface->reach_from(b.motion.at(0.0).centre);
    b.move_to(time_, time_);
  }

  void move_bodies(double half, double dt) {
    if (!(dt > 0.0))
      return; // the forces F(0) (step)
    for (auto& b : bodies_) {
      vec3 move = vec3::Zero();
      if (b.motion.moves()) { // a wall in a prescribed motion (walls.hpp)
        const auto before = b.pose;
        b.move_to(time_ + dt, time_ + half);
        b.swept_since_rebuild += (b.pose.translation - before.translation).norm() +
                                 std::abs(b.pose.angle - before.angle) * b.reach;
        continue;
      }
      if (b.kind == body::shape::sphere) {
        if (b.ball.fixed)
          continue;
        b.ball.velocity += half * (b.ball.force / b.ball.mass + options_.gravity);
        move = dt * b.ball.velocity;
        b.ball.centre += move;
      } else if (b.kind == body::shape::plane) {
        const double speed = b.wall.velocity.norm();
        if (speed == 0.0)
          continue;
        const double left = b.wall.travel - b.travelled;
        const double frac = std::min(1.0, left / (speed * dt));
        move = frac * dt * b.wall.velocity;
        b.wall.point += move;
        b.travelled += frac * speed * dt;
        if (frac < 1.0)
          b.wall.velocity.setZero(); // the piston has arrived
      }
      b.moved_since_rebuild += move;
    }
  }

  /// Pair c's list of the near triangles of its mesh (rebuild); none for another body.
  [[gnu::always_inline]] std::optional<std::span<const std::uint32_t>>
  near_triangles(std::uint32_t c) const {
    if (bodies_[list_.pairs[c].j].kind != body::shape::mesh)
      return std::nullopt;
    return std::span<const std::uint32_t>(mesh_near_.data() + mesh_start_[c],
                                          mesh_start_[c + 1] - mesh_start_[c]);
  }

  /// The bodies' forces of this force evaluation (ball.force) and the walls' loads (walls.hpp,
  /// wall_load), in pair order; a wall's work over the step by the trapezoidal rule on the power.
  void sum_body_loads(double dt) {
    for (auto& b : bodies_) {
      b.ball.force.setZero();
      supply_wall_work(b, dt);
      b.load.force.setZero(), b.load.torque.setZero(), b.load.power = 0.0;
    }
    for (const auto c : body_pairs_) {
      if (!list_.open[c])
        continue;
      auto& b = bodies_[list_.pairs[c].j];
      const vec3& f = body_force_[c]; // on the particle
      b.ball.force -= f;
      if (b.kind == body::shape::sphere)
        continue;
      const auto& e = list_.pairs[c];
      const vec3 q =
          b.contact_with(particles_.position[e.i], particles_.radius[e.i], near_triangles(c)).point;
      b.load.force -= f;
      b.load.torque -= (q - b.pose.centre).cross(f);
      if (b.motion.moves() || b.wall.velocity != vec3::Zero()) // else no power
        b.load.power += f.dot(b.velocity_at(q));
    }
    for (auto& b : bodies_)
      supply_wall_work(b, dt);
  }

  /// Half a step of a wall's work (trapezoidal on its power); its magnitude is energy supplied
  /// to the particles (supplied_energy), whether the wall is a piston or in a motion.
  void supply_wall_work(body& b, double dt) {
    const double half = 0.5 * b.load.power * dt;
    b.load.work += half;
    supplied_.walls += std::abs(half);
  }

  /// The unit normal of a listed pair from the positions now (from j, or the body, to i).
  vec3 contact_normal(const pair_entry& e) const {
    const vec3& x = particles_.position[e.i];
    const vec3 n =
        e.with_body ? bodies_[e.j].contact_with(x, 0.0).normal : vec3(x - particles_.position[e.j]);
    return n.squaredNorm() > 0.0 ? vec3(n.normalized()) : vec3(0.0, 0.0, 1.0);
  }

  void rebuild() {
    for (auto& b : bodies_) // a turning plane reaches as far as the particles (walls.hpp)
      if (b.kind == body::shape::plane && b.motion.turns()) {
        double r2 = 0.0;
        for (std::size_t k = 0; k < particles_.slots(); ++k)
          if (particles_.alive[k])
            r2 = std::max(r2, (particles_.position[k] - b.pose.centre).squaredNorm());
        b.reach = std::sqrt(r2) + options_.skin;
      }
    for (auto& [pair, h] : list_.rebuild(particles_, bodies_))
      report_end(pair, h, contact_normal(pair)); // a touching pair left the list (skin exceeded)
    body_pairs_.clear();
    const auto& p = particles_;
    const std::size_t np = list_.pairs.size(), n = p.slots(), nm = materials_.size();
    kind_.resize(np);
    // Without breakage: no siblings, shares 0 (the same loop, nothing to branch on).
    siblings_.assign(np, 0);
    pair_shares_.assign(nm * nm, {0.0, 0.0});
    body_shares_.assign(bodies_.size() * nm, 0.0);
    make_blocks();
    block_pairs_.assign(block_start_.size(), std::uint32_t(np));
    cross_start_.assign(n + 1, 0);
    for (std::size_t c = np; c-- > 0;) {
      const auto& e = list_.pairs[c];
      block_pairs_[block_of_[e.i]] = std::uint32_t(c); // pairs are sorted by i
      if (e.with_body) {
        body_pairs_.push_back(std::uint32_t(c));
        if (model_)
          body_shares_[e.j * nm + p.material[e.i]] =
              model_->overlap_share(p, e.i, body_of::geometry(body_stiffness_[e.j]));
        continue;
      }
      const std::size_t i = e.i, j = e.j;
      kind_[c] = std::uint32_t(p.material[i] * nm + p.material[j]);
      if (model_) {
        pair_shares_[kind_[c]] = {model_->overlap_share(p, i, body_of::particle(j)),
                                  model_->overlap_share(p, j, body_of::particle(i))};
        // Groups are set when fragments are made (a rebuild follows) and cleared later, never
        // joined: a pair apart at the rebuild stays apart until the next.
        siblings_[c] = model_->is_sibling_contact(particles_, i, body_of::particle(j));
      }
      if (block_of_[i] != block_of_[j])
        ++cross_start_[j + 1];
    }
    std::reverse(body_pairs_.begin(), body_pairs_.end());
    for (std::size_t b = block_pairs_.size() - 1; b-- > 0;) // blocks without pairs
      block_pairs_[b] = std::min(block_pairs_[b], block_pairs_[b + 1]);
    for (std::size_t k = 0; k < n; ++k)
      cross_start_[k + 1] += cross_start_[k];
    cross_.assign(cross_start_[n], {});
    cross_slot_.resize(np);
    std::vector<std::uint32_t> fill(cross_start_.begin(), cross_start_.end() - 1);
    for (std::size_t c = 0; c < np; ++c) {
      const auto& e = list_.pairs[c];
      if (!e.with_body && block_of_[e.i] != block_of_[e.j])
        cross_slot_[c] = fill[e.j]++;
    }
    body_force_.resize(np);
    // Per pair with a mesh, its triangles within reach: the others stay out of contact until
    // the list is stale (neighbours.hpp: particle and surface have moved less than the skin).
    mesh_start_.assign(np + 1, 0);
    mesh_near_.clear();
    for (std::size_t c = 0; c < np; ++c) {
      mesh_start_[c] = std::uint32_t(mesh_near_.size());
      const auto& e = list_.pairs[c];
      if (!e.with_body || bodies_[e.j].kind != body::shape::mesh)
        continue;
      const auto& b = bodies_[e.j];
      b.surface->near(b.pose.reference(p.position[e.i]), p.radius[e.i] + options_.skin, mesh_near_);
    }
    mesh_start_[np] = std::uint32_t(mesh_near_.size());
    compression_work_.resize(model_ ? n : 0);
    net_work_.resize(model_ ? n : 0);
    closing_.resize(model_ ? np : 0);
  }

  /// The blocks of the force loop for the list just built (block_start_, block_of_): with
  /// engine_options::block_size, that many ids each; else max(1024, ⌈n/8⌉) ids' worth of
  /// blocks, cut at equal work. A particle's work is 1 + its pairs (as i) + 8 per pair that
  /// force_block would evaluate now (open, in contact range or with a body): an evaluated
  /// contact cost about 8 scanned pairs (per-block times on the 10k bed). The top of a bed has
  /// pairs within the skin but fewer contacts: blocks of equal ids gave one thread of two 53 %
  /// of the work there.
  void make_blocks() {
    const std::size_t n = particles_.slots(), np = list_.pairs.size();
    const std::size_t size =
        options_.block_size > 0 ? options_.block_size : std::max<std::size_t>(1024, (n + 7) / 8);
    const std::size_t blocks = std::max<std::size_t>(1, (n + size - 1) / size);
    block_start_.assign(blocks + 1, n);
    block_start_[0] = 0;
    if (options_.block_size > 0) {
      for (std::size_t b = 1; b < blocks; ++b)
        block_start_[b] = b * size;
    } else {
      const auto p = arrays_now();
      auto& work = block_work_; // of the particles before k
      work.assign(n + 1, 0.0);
      for (std::uint32_t c = 0; c < np; ++c)
        work[p.pairs[c].i + 1] += 1.0 + 8.0 * double(evaluated(c, p));
      for (std::size_t k = 0; k < n; ++k)
        work[k + 1] += work[k] + 1.0;
      for (std::size_t b = 1; b < blocks; ++b)
        block_start_[b] = std::size_t(
            std::lower_bound(work.begin(), work.end(), work[n] * double(b) / double(blocks)) -
            work.begin());
    }
    block_of_.resize(n);
    for (std::size_t b = 0; b < blocks; ++b)
      std::fill(block_of_.begin() + block_start_[b], block_of_.begin() + block_start_[b + 1],
                std::uint32_t(b));
  }

  /// The arrays of the force loop as raw pointers: Eigen's stores may alias anything, so through
  /// the vectors every store would make the compiler reload their data pointers.
  struct arrays {
    const vec3 *position, *velocity, *angular_velocity;
    const double *radius, *mass;
    const std::uint32_t* material;
    const std::uint8_t* alive;
    vec3 *force, *torque;
    const pair_entry* pairs;
    contact_law::history* history;
    std::uint8_t* open;
    const std::uint32_t* kind;
  };
  arrays arrays_now() {
    auto& p = particles_;
    return {p.position.data(),  p.velocity.data(),    p.angular_velocity.data(),
            p.radius.data(),    p.mass.data(),        p.material.data(),
            p.alive.data(),     p.force.data(),       p.torque.data(),
            list_.pairs.data(), list_.history.data(), list_.open.data(),
            kind_.data()};
  }

  /// Whether force_block evaluates pair c now: open, in contact range, or with a body (always).
  /// Without branches: most pairs of a dense bed are within the skin but apart, in no
  /// predictable order.
  [[gnu::always_inline]] static bool evaluated(std::uint32_t c, const arrays& p) {
    const auto& e = p.pairs[c];
    const std::uint32_t j = e.with_body ? e.i : e.j;
    const double reach = p.radius[e.i] + p.radius[j];
    return e.with_body | p.open[c] |
           ((p.position[e.i] - p.position[j]).squaredNorm() < reach * reach);
  }

  /// Whether the model ends strokes by the signed work (breakage_model::uses_net_work): only
  /// then are the contacts' net works summed.
  [[nodiscard]] bool uses_net_work() const { return model_ && model_->uses_net_work(); }

  /// Phase 1 for the particles of block b: gravity, then the pairs of its particles in pair
  /// order, added to both particles when j is in the block too (else kept for phase 2). Net:
  /// the contacts' signed work is summed too (uses_net_work).
  template <bool Net>
  void force_block(std::size_t b, double dt, bool baseline, thread_scratch& out) {
    const auto p = arrays_now();
    const std::size_t lo = block_start_[b], hi = block_start_[b + 1];
    double* const work = model_ ? compression_work_.data() : nullptr; // SPEC §10, with breakage
    double* const net = Net ? net_work_.data() : nullptr;             // stroke_end unloading
    for (std::size_t k = lo; k < hi; ++k) {
      p.force[k] = p.alive[k] ? vec3(p.mass[k] * options_.gravity) : vec3::Zero();
      p.torque[k].setZero();
      if (work)
        work[k] = 0.0;
      if constexpr (Net)
        net[k] = 0.0;
    }
    // The pairs to evaluate (see evaluated), found without branches.
    auto& active = out.active;
    if (active.size() < block_pairs_[b + 1] - block_pairs_[b])
      active.resize(block_pairs_[b + 1] - block_pairs_[b]);
    std::size_t count = 0;
    for (std::uint32_t c = block_pairs_[b]; c < block_pairs_[b + 1]; ++c) {
      if (c + 16 < block_pairs_[b + 1]) { // j's position and radius ahead, as below
        const std::uint32_t j = p.pairs[c + 16].j;
        __builtin_prefetch(p.position + j);
        __builtin_prefetch(p.radius + j);
      }
      active[count] = c;
      count += evaluated(c, p);
    }
    // Then evaluated side by side (contact_law::batch), and added up in pair order.
    auto& x = out.lanes;
    int loaded = 0;
    for (std::size_t a = 0; a < count; ++a) {
      // The history and j's particle data two batches ahead: on a large bed they come from
      // memory, with gaps the hardware prefetcher does not follow (bench/README.md, "Speed at
      // scale").
      if (a + 16 < count) {
        const char* h = reinterpret_cast<const char*>(p.history + active[a + 16]);
        __builtin_prefetch(h);
        __builtin_prefetch(h + sizeof(contact_law::history) - 1);
        const auto& e = p.pairs[active[a + 16]];
        __builtin_prefetch(p.velocity + e.j);
        __builtin_prefetch(p.angular_velocity + e.j);
        __builtin_prefetch(p.mass + e.j);
        __builtin_prefetch(p.force + e.j, 1);
        __builtin_prefetch(p.torque + e.j, 1);
        if (work)
          __builtin_prefetch(work + e.j, 1);
        if constexpr (Net)
          __builtin_prefetch(net + e.j, 1);
      }
      if (load(active[a], loaded, p, x))
        out.lane_pairs[loaded++] = active[a];
      if (loaded == 0 || (loaded < contact_law::batch::lanes && a + 1 < count))
        continue;
      contact_law::evaluate(x, dt, baseline);
      for (int l = 0; l < loaded; ++l) {
        const std::uint32_t c = out.lane_pairs[l];
        if (const status r = finish(c, l, p, x); r != none)
          out.changes.push_back({c, r, x.at(x.normal, l)});
        if (x.touching[l] == 0.0)
          continue;
        // Component by component: a vec3 made of the lane's values would go through the stack.
        const auto& e = p.pairs[c];
        for (int k = 0; k < 3; ++k) {
          p.force[e.i][k] += x.force[k][l];
          p.torque[e.i][k] += x.lever[k][l];
        }
        if (work) { // 0 unless loading: no branch on it, it is unpredictable
          work[e.i] += x.work_i[l];
          closing_[c] = x.closing[l];
          if constexpr (Net)
            net[e.i] += x.net_i[l];
        }
        if (e.with_body) {
          body_force_[c] = x.at(x.force, l);
        } else if (e.j < hi) {
          for (int k = 0; k < 3; ++k) {
            p.force[e.j][k] -= x.force[k][l];
            p.torque[e.j][k] += x.lever[k][l];
          }
          if (work)
            work[e.j] += x.work_j[l];
          if constexpr (Net)
            net[e.j] += x.net_j[l];
        } else {
          cross_[cross_slot_[c]] = {x.at(x.force, l), x.at(x.lever, l), x.work_j[l], x.net_j[l]};
        }
      }
      loaded = 0;
    }
  }

  /// Phase 2 for the particles of block b: the pairs from earlier blocks, in pair order; then,
  /// its force being complete, the particle's second kick.
  void finish_block(std::size_t b, double half) {
    auto& p = particles_;
    const std::size_t lo = block_start_[b], hi = block_start_[b + 1];
    model_type* const model = model_.get();
    const bool with_net = uses_net_work();
    for (std::size_t k = lo; k < hi; ++k) {
      double work = 0.0, net = 0.0; // J, of the pairs from earlier blocks (SPEC §10)
      for (std::uint32_t q = cross_start_[k]; q < cross_start_[k + 1]; ++q) {
        auto& r = cross_[q]; // zero unless touching: cleared here for the next step
        p.force[k] -= r.force;
        p.torque[k] += r.lever;
        work += r.work;
        net += r.net;
        r = {};
      }
      p.torque[k] *= -p.radius[k];
      integrator::kick(p, half, k, k + 1);
      // Every particle, also with no work: a step without loading ends a stroke (SPEC §10).
      if (model && p.alive[k])
        model->on_compression(
            p, k, compression_work_[k] + work, [this, k] { return loaders_of(k).kinetic_energy(); },
            with_net ? std::optional<double>(net_work_[k] + net) : std::nullopt);
    }
  }

  /// Particle k's loaders this step (compression::approach): its touching contacts that
  /// compress it (share > 0), closing at closing_ (written by phase 1). The model asks for them
  /// only when k breaks. A body is a free loader if it has a mass (body_mass_), else in
  /// prescribed motion.
  [[nodiscard]] approach_sums loaders_of(std::size_t k) {
    approach_sums sum;
    for (std::uint32_t q = list_.start[k]; q < list_.start[k + 1]; ++q) {
      const std::uint32_t c = list_.incidence[q] >> 1;
      const double a = closing_[c];
      if (!list_.open[c] || !(a > 0.0))
        continue;
      const auto& e = list_.pairs[c];
      if (e.with_body) {
        if (!(body_shares_[e.j * materials_.size() + particles_.material[k]] > 0.0))
          continue;
        if (body_mass_[e.j] > 0.0)
          sum.add_free(body_mass_[e.j], a);
        else
          sum.add_prescribed(a);
        continue;
      }
      const bool as_j = (list_.incidence[q] & 1U) != 0;
      if (compression_shares(c)[as_j ? 1 : 0] > 0.0)
        sum.add_free(particles_.mass[as_j ? e.i : e.j], a);
    }
    return sum;
  }

  /// Particle pair c's compression shares (i's, j's: SPEC §10), by kind, or the model's for
  /// siblings (the release of the placement overlap is no compression).
  [[nodiscard]] std::array<double, 2> compression_shares(std::uint32_t c) {
    if (!siblings_[c])
      return pair_shares_[kind_[c]]; // 0 without breakage
    const auto& e = list_.pairs[c];
    return {model_->compression_share(particles_, e.i, body_of::particle(e.j)),
            model_->compression_share(particles_, e.j, body_of::particle(e.i))};
  }

  /// Puts pair c's contact into lane l; false for a body it neither touches nor touched.
  [[gnu::always_inline]] bool load(std::uint32_t c, int l, const arrays& p, contact_law::batch& x) {
    const auto& e = p.pairs[c];
    const std::size_t i = e.i;
    if (!e.with_body) {
      const std::size_t j = e.j;
      const double r_i = p.radius[i], r_j = p.radius[j];
      double scale = 1.0;
      if (siblings_[c]) // SPEC §9: sibling repulsion scaled
        scale = model_->sibling_force_scale(particles_, i, j);
      const auto [share_i, share_j] = compression_shares(c);
      x.load_pair(l, pair_constants_[p.kind[c]], p.position[i] - p.position[j], r_i, r_j, p.mass[i],
                  p.mass[j], p.velocity[i] - p.velocity[j],
                  r_i * p.angular_velocity[i] + r_j * p.angular_velocity[j], scale);
      x.share_i[l] = share_i, x.share_j[l] = share_j;
    } else {
      const auto& b = bodies_[e.j];
      const auto t = b.contact_with(p.position[i], p.radius[i], near_triangles(c));
      if (t.overlap <= 0.0 && !p.open[c])
        return false;
      x.load_body(l, body_constants_[e.j * materials_.size() + p.material[i]], t.normal, t.overlap,
                  harmonic(p.radius[i], t.radius), harmonic(p.mass[i], t.mass),
                  p.velocity[i] - b.velocity_at(t.point), p.radius[i] * p.angular_velocity[i]);
      x.share_i[l] = body_shares_[e.j * materials_.size() + p.material[i]], x.share_j[l] = 0.0;
    }
    x.load_history(l, p.history[c]);
    return true;
  }

  /// Pair c's contact this step from lane l: its history stored back; returns whether it
  /// began or ended.
  [[gnu::always_inline]] status finish(std::uint32_t c, int l, const arrays& p,
                                       const contact_law::batch& x) {
    auto& h = p.history[c];
    const bool was = p.open[c] != 0;
    x.store_history(l, h);
    p.open[c] = h.touching() ? 1 : 0;
    if (was && !h.touching())
      return ended;
    if (!was && h.touching() && model_) // a plain DEM only needs the ends
      return began;
    return none;
  }

  // --- the breakage host part (breakage_host.hpp) ---------------------------------------------
  struct closer;
  event make_event(const pair_entry& e, const vec3& n) const;
  event end_event(const pair_entry& e, contact_law::history& h, const vec3& n);
  void report_end(const pair_entry& e, contact_law::history& h, const vec3& n);
  void process_events();
  template <class Report> void end_contacts_of(std::size_t id, const Report& report);
  void apply(const dembreak::breakage_plan<std::size_t>& plan);

  void between_steps() {
    if (options_.bounds) {
      const auto& [lo, hi] = *options_.bounds;
      for (std::size_t k = 0; k < particles_.slots(); ++k)
        if (particles_.alive[k] && !particles_.state[k].pending && // a parent leaves next step
            ((particles_.position[k].array() < lo.array()).any() ||
             (particles_.position[k].array() > hi.array()).any()))
          remove_particle(k);
    }
  }

  std::vector<material> materials_;
  engine_options options_;
  particles particles_;
  std::vector<body> bodies_;
  neighbour_list list_;
  std::unique_ptr<model_type> model_;
  std::vector<contact_law::pair_constants> pair_constants_; // [material_i · nm + material_j]
  std::vector<contact_law::pair_constants> body_constants_; // [body · nm + material]
  std::vector<std::uint32_t> kind_; // per particle pair: material_i · nm + material_j
  // With breakage: per pair, in one sibling group at the rebuild (SPEC §9); the overlap shares
  // δ_i/δ, δ_j/δ of SPEC §10 per pair of materials (as pair_constants_) and δ_i/δ per body and
  // material (as body_constants_).
  std::vector<std::uint8_t> siblings_;
  std::vector<std::array<double, 2>> pair_shares_;
  std::vector<double> body_shares_;
  // The blocks of the last rebuild: block b is particles [block_start_[b], block_start_[b+1]).
  std::vector<std::size_t> block_start_{0};
  std::vector<std::uint32_t> block_of_;    // per particle
  std::vector<double> block_work_;         // make_blocks' prefix sums, kept between rebuilds
  std::vector<std::uint32_t> block_pairs_; // pairs of block b: [block_pairs_[b], block_pairs_[b+1])
  // The pairs across blocks (i in an earlier block than j), grouped by j: phase 1 puts a
  // touching pair's force, lever n × F and j's E_comp and signed work (SPEC §10) into its slot
  // cross_slot_[pair], phase 2 adds the slots of [cross_start_[j], cross_start_[j + 1]) to j in
  // order and clears them.
  struct cross_result {
    vec3 force = vec3::Zero(), lever = vec3::Zero();
    double work = 0.0, net = 0.0;
  };
  std::vector<std::uint32_t> cross_start_, cross_slot_;
  std::vector<cross_result> cross_;
  std::vector<vec3> body_force_;                      // N, per body pair: the force on the particle
  std::vector<std::uint32_t> mesh_start_, mesh_near_; // CSR: per pair, a mesh's near triangles
  std::vector<thread_scratch> scratch_;               // per thread
  balance::tracker balance_;                          // which blocks each thread runs
  std::vector<double> busy_;                          // s, per thread: its time in phases 1 and 2
  std::vector<double> compression_work_; // J, per particle this step (SPEC §10), with breakage
  std::vector<double> net_work_;         // J, its signed work (compression::net_work), likewise
  std::vector<double> closing_;          // m/s, per pair this step, with breakage (loaders_of)
  std::vector<double> body_mass_;        // kg, per body: a free body's mass, 0 in prescribed motion
  std::vector<std::uint32_t> body_pairs_;
  std::vector<double> body_stiffness_; // Pa, per body
  std::vector<std::uint64_t> origins_; // apply's scratch: the fragments' origins
  energy_split dissipated_;
  struct { // J, see supplied_energy
    double kinetic = 0.0, stored = 0.0, walls = 0.0, potential_in = 0.0, potential_out = 0.0;
  } supplied_;
  /// A mass m at x, arriving with kinetic energy `kinetic`, supplies it and its potential energy.
  void supply(double m, const vec3& x, double kinetic) {
    supplied_.kinetic += kinetic;
    supplied_.potential_in -= m * options_.gravity.dot(x);
  }
  void supply(std::size_t id) {
    const auto& p = particles_;
    supply(p.mass[id], p.position[id],
           0.5 * p.mass[id] * p.velocity[id].squaredNorm() +
               0.5 * p.angular_velocity[id].squaredNorm() / p.inverse_inertia[id]);
  }
  /// Particle `id` leaves: its potential energy is no longer in potential_energy().
  void take_back(std::size_t id) {
    supplied_.potential_out -= particles_.mass[id] * options_.gravity.dot(particles_.position[id]);
  }
  double time_ = 0.0, dt_ = 0.0;
  bool set_up_ = false; // F(0) computed (step)
  double added_mass_ = 0.0, removed_mass_ = 0.0;
  std::size_t steps_ = 0, broken_ = 0;
  std::uint64_t next_uid_ = 1;
  bool structure_changed_ = true;
};

} // namespace minidem

// The engine's members that talk to the breakage model.
#include "breakage_host.hpp"
