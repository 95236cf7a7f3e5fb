// A feed of minidem: particles inserted during a run at a mass rate into a box, their sizes drawn
// from a distribution (issue 19). The sizes are either size classes with mass fractions, sizes
// inside a class uniform in log(d) or in d, or an explicit list of diameters taken in turn. A
// particle is due when rate · (t − start) reaches the mass fed plus its own mass, so the mass fed
// by t is within one particle of rate · (t − start). Its position is drawn uniformly in the box
// where it touches no particle and no wall; after `attempts` failed draws the feed waits for the
// next step (the box is full) and says so once in the log. Every draw comes from one Philox
// stream of the feed's seed (dembreak/random.hpp), and the engine's particles are the same on any
// thread count, so the feed is too. Particles enter through engine::add_particle, which
// registers them with the breakage model like the initial ones.
#pragma once

#include <dembreak/errors.hpp>
#include <dembreak/random.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "engine.hpp"
#include "feed_sizes.hpp"

namespace minidem {

struct feed_options {
  std::vector<size_class> classes; // mass fractions, normalised to sum 1
  bool log_uniform = true;         // inside a class: uniform in log(d), else uniform in d
  std::vector<double> sizes;       // instead of classes: diameters (m), taken in turn
  std::uint32_t material = 0;
  double rate = 0.0;                                     // kg/s
  double start = 0.0;                                    // s
  double stop = std::numeric_limits<double>::infinity(); // s, nothing is due after it
  vec3 lo = vec3::Zero(), hi = vec3::Zero();             // m, the box particles enter in
  vec3 velocity = vec3::Zero();                          // m/s, of every new particle
  std::uint64_t seed = 1;
  std::size_t attempts = 100; // positions tried per particle and step
};

/// The diameters of a feed, drawn in turn (see the top of this header).
using feed_sizes = basic_feed_sizes<feed_options>;

/// A feed (see the top of this header).
class feed {
public:
  feed(const feed_options& o, double density) : o_(o), sizes_(o), density_(density) {
    if (!(o_.rate > 0.0) || !std::isfinite(o_.rate))
      throw dembreak::invalid_parameter("feed: rate must be > 0 (kg/s), got " +
                                        std::to_string(o_.rate));
    if (!(o_.lo.array() < o_.hi.array()).all())
      throw dembreak::invalid_parameter("feed: the box needs min < max on every axis");
    if (!(sizes_.largest() < (o_.hi - o_.lo).minCoeff()))
      throw dembreak::invalid_parameter("feed: the box must be wider than the largest size (" +
                                        std::to_string(sizes_.largest()) + " m) on every axis");
    if (o_.attempts < 1)
      throw dembreak::invalid_parameter("feed: attempts must be >= 1");
    if (!(density_ > 0.0))
      throw dembreak::invalid_parameter("feed: the material's density must be > 0 (kg/m³)");
    draw_next();
  }

  /// Inserts the particles due at the engine's time (between steps); returns how many. A full
  /// box is reported to `log` when the feed starts waiting and when it goes on. Each particle
  /// is a row of `csv` if given (write_header).
  std::size_t insert(engine& e, std::ostream& log, std::ostream* csv = nullptr) {
    const double t = std::min(e.time(), o_.stop) - o_.start;
    std::size_t added = 0;
    if (!(t >= 0.0))
      return 0;
    while (o_.rate * t >= mass_ + next_mass_) {
      const auto id = place(e);
      if (!id) {
        if (!waiting_)
          log << "minidem: feed: no room in the feed box for a " << next_diameter_
              << " m particle at t = " << e.time() << " s; waiting (" << mass_ << " kg fed of "
              << o_.rate * t << " kg due)\n";
        waiting_ = true;
        ++waiting_steps_;
        break;
      }
      if (waiting_)
        log << "minidem: feed: going on at t = " << e.time() << " s\n";
      waiting_ = false;
      if (csv)
        *csv << e.time() << ',' << e.store().state[*id].uid << ',' << o_.material << ','
             << next_diameter_ << ',' << e.store().mass[*id] << '\n';
      mass_ += e.store().mass[*id];
      ++count_;
      ++added;
      draw_next();
    }
    return added;
  }

  static void write_header(std::ostream& csv) { csv << "time,uid,material,size,mass\n"; }

  [[nodiscard]] double mass() const noexcept { return mass_; } // kg fed
  [[nodiscard]] std::size_t count() const noexcept { return count_; }
  /// Steps at which a due particle found no room.
  [[nodiscard]] std::size_t waiting_steps() const noexcept { return waiting_steps_; }
  [[nodiscard]] const feed_options& options() const noexcept { return o_; }

  /// What a checkpoint keeps (checkpoint.hpp); call replay() after loading.
  template <class Io> void state_fields(Io& io) {
    sizes_.state_fields(io);
    io(next_diameter_, next_mass_, mass_, count_, waiting_steps_, waiting_);
  }
  void replay() { sizes_.replay(); }

private:
  void draw_next() {
    next_diameter_ = sizes_.draw();
    const double r = 0.5 * next_diameter_;
    next_mass_ = density_ * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }

  /// Tries positions for the next particle; adds it where it touches nothing (its id).
  std::optional<std::size_t> place(engine& e) {
    const double r = 0.5 * next_diameter_;
    const auto& p = e.store();
    // The particles that can touch a particle in the box.
    near_.clear();
    const double reach = r + 0.5 * largest_alive(p);
    for (std::size_t k = 0; k < p.slots(); ++k)
      if (p.alive[k] && ((p.position[k].array() > o_.lo.array() - reach).all() &&
                         (p.position[k].array() < o_.hi.array() + reach).all()))
        near_.push_back(k);
    for (std::size_t a = 0; a < o_.attempts; ++a) {
      vec3 x;
      for (int i = 0; i < 3; ++i)
        x[i] = o_.lo[i] + r + (o_.hi[i] - o_.lo[i] - 2.0 * r) * sizes_.uniform();
      bool free = true;
      for (const auto k : near_) {
        const double s = r + p.radius[k];
        if ((p.position[k] - x).squaredNorm() < s * s) {
          free = false;
          break;
        }
      }
      for (const auto& b : e.bodies())
        free = free && !(b.contact_with(x, r).overlap > 0.0);
      if (!free)
        continue;
      return e.add_particle({.position = x,
                             .velocity = o_.velocity,
                             .radius = r,
                             .density = density_,
                             .material = o_.material});
    }
    return std::nullopt;
  }

  static double largest_alive(const particles& p) {
    double d = 0.0;
    for (std::size_t k = 0; k < p.slots(); ++k)
      if (p.alive[k])
        d = std::max(d, 2.0 * p.radius[k]);
    return d;
  }

  feed_options o_;
  feed_sizes sizes_;
  double density_;
  double next_diameter_ = 0.0, next_mass_ = 0.0;
  double mass_ = 0.0;
  std::size_t count_ = 0, waiting_steps_ = 0;
  bool waiting_ = false;
  std::vector<std::size_t> near_;
};

} // namespace minidem
