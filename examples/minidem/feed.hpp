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

namespace minidem {

/// A size class of a feed: diameters [lower, upper] (m) and its share of the feed's mass.
struct size_class {
  double lower = 0.0, upper = 0.0;
  double mass_fraction = 0.0;
};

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
class feed_sizes {
public:
  explicit feed_sizes(const feed_options& o) : o_(o), rng_(o.seed, stream_uid, 0) {
    if (o_.sizes.empty() == o_.classes.empty())
      throw dembreak::invalid_parameter("feed: give either classes or sizes, not both or neither");
    for (const double d : o_.sizes)
      if (!(d > 0.0) || !std::isfinite(d))
        throw dembreak::invalid_parameter("feed: sizes must be > 0 (m), got " + std::to_string(d));
    double total = 0.0;
    for (const auto& c : o_.classes) {
      if (!(c.lower > 0.0 && c.lower < c.upper && std::isfinite(c.upper)))
        throw dembreak::invalid_parameter("feed: a class needs 0 < lower < upper (m), got [" +
                                          std::to_string(c.lower) + ", " + std::to_string(c.upper) +
                                          "]");
      if (!(c.mass_fraction >= 0.0) || !std::isfinite(c.mass_fraction))
        throw dembreak::invalid_parameter("feed: mass_fraction must be >= 0, got " +
                                          std::to_string(c.mass_fraction));
      total += c.mass_fraction;
    }
    if (!o_.classes.empty() && !(total > 0.0))
      throw dembreak::invalid_parameter("feed: the mass fractions sum to 0");
    // A class's share of the number of particles: its mass fraction over its mean d³.
    double sum = 0.0;
    for (const auto& c : o_.classes) {
      sum += c.mass_fraction / mean_cube(c);
      number_cdf_.push_back(sum);
    }
    for (auto& p : number_cdf_)
      p /= sum;
  }

  /// Mean d³ (m³) in class c under the feed's distribution inside a class.
  [[nodiscard]] double mean_cube(const size_class& c) const {
    const double a = c.lower, b = c.upper;
    if (o_.log_uniform)
      return (b * b * b - a * a * a) / (3.0 * std::log(b / a));
    return (b * b * b * b - a * a * a * a) / (4.0 * (b - a));
  }

  /// The next diameter (m).
  [[nodiscard]] double draw() {
    if (!o_.sizes.empty())
      return o_.sizes[next_++ % o_.sizes.size()];
    const double u = next_uniform();
    std::size_t k = 0;
    while (k + 1 < number_cdf_.size() && u > number_cdf_[k])
      ++k;
    const auto& c = o_.classes[k];
    const double v = next_uniform();
    return o_.log_uniform ? c.lower * std::pow(c.upper / c.lower, v)
                          : c.lower + (c.upper - c.lower) * v;
  }

  /// Uniform in (0, 1), from the same stream.
  [[nodiscard]] double uniform() { return next_uniform(); }

  /// What a checkpoint keeps (checkpoint.hpp): the stream's draws so far and the list's place;
  /// after loading, replay() brings the stream to them.
  template <class Io> void state_fields(Io& io) { io(draws_, next_); }
  void replay() {
    rng_ = dembreak::random::stream(o_.seed, stream_uid, 0);
    for (std::uint64_t k = 0; k < draws_; ++k)
      (void)rng_.uniform();
  }

  /// The largest diameter it can draw (m).
  [[nodiscard]] double largest() const {
    double d = 0.0;
    for (const double s : o_.sizes)
      d = std::max(d, s);
    for (const auto& c : o_.classes)
      d = std::max(d, c.upper);
    return d;
  }

private:
  static constexpr std::uint64_t stream_uid = 0xfeed0000feedull; // no particle has it

  double next_uniform() { return ++draws_, rng_.uniform(); }
  feed_options o_;
  dembreak::random::stream rng_;
  std::vector<double> number_cdf_; // per class
  std::size_t next_ = 0;
  std::uint64_t draws_ = 0; // from rng_
};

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
