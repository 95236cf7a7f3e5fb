// The sizes of a feed (feed.hpp): size classes with mass fractions, sizes inside a class uniform in
// log(d) or in d, or an explicit list of diameters taken in turn. A class's share of the number of
// particles is its mass fraction over its mean d³. Every draw comes from one Philox stream of the
// feed's seed (dembreak/random.hpp), so a feed of minidem and one of the LAMMPS plugin with the
// same options draw the same sizes.
#pragma once

#include <dembreak/errors.hpp>
#include <dembreak/random.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace minidem {

/// A size class of a feed: diameters [lower, upper] (m) and its share of the feed's mass.
struct size_class {
  double lower = 0.0, upper = 0.0;
  double mass_fraction = 0.0;
};

/// The diameters of a feed, drawn in turn: Options has `classes` (size_class), `log_uniform`,
/// `sizes` and `seed` (feed_options; the LAMMPS plugin's fix dembreak/feed).
template <class Options> class basic_feed_sizes {
public:
  explicit basic_feed_sizes(const Options& o) : o_(o), rng_(o.seed, stream_uid, 0) {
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
  Options o_;
  dembreak::random::stream rng_;
  std::vector<double> number_cdf_; // per class
  std::size_t next_ = 0;
  std::uint64_t draws_ = 0; // from rng_
};

} // namespace minidem
