// Which blocks of the force loop each thread runs (engine.hpp): contiguous ranges sized to the
// threads' speeds, so that a slower core (a busy SMT sibling, a neighbour on the host, an
// efficiency core) gets fewer blocks. The blocks alone fix the order of every sum, so the split
// changes no result, only the time.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

namespace minidem::balance {

/// The split of `blocks` equal blocks between threads of the given speeds (blocks per second,
/// > 0) that finishes first: boundaries cut[0] = 0 ≤ cut[1] ≤ … ≤ cut[T] = blocks, thread t
/// running [cut[t], cut[t+1]); each thread at least one block while blocks ≥ T (so that its
/// speed can be measured). Ties go to the lower thread.
inline std::vector<std::size_t> split(std::span<const double> rate, std::size_t blocks) {
  const std::size_t threads = rate.size();
  if (threads == 0)
    throw std::invalid_argument("minidem::balance::split: no threads");
  for (const double r : rate)
    if (!(r > 0.0) || !std::isfinite(r))
      throw std::invalid_argument("minidem::balance::split: speeds must be finite and > 0");
  // Greedy: each next block to the thread that would finish it first (optimal for equal blocks).
  std::vector<std::size_t> count(threads, blocks >= threads ? 1 : 0);
  for (std::size_t given = blocks >= threads ? threads : 0; given < blocks; ++given) {
    std::size_t best = 0;
    for (std::size_t t = 1; t < threads; ++t)
      if (double(count[t] + 1) / rate[t] < double(count[best] + 1) / rate[best])
        best = t;
    ++count[best];
  }
  std::vector<std::size_t> cut(threads + 1, 0);
  for (std::size_t t = 0; t < threads; ++t)
    cut[t + 1] = cut[t] + count[t];
  return cut;
}

/// The time of the slowest thread (s) under split `cut` at speeds `rate` (blocks per second).
inline double makespan(std::span<const double> rate, std::span<const std::size_t> cut) {
  double slowest = 0.0;
  for (std::size_t t = 0; t < rate.size(); ++t)
    slowest = std::max(slowest, double(cut[t + 1] - cut[t]) / rate[t]);
  return slowest;
}

/// The threads' speeds, measured each step (or fixed), and the split they give. Equal until
/// measured, then all at the first step's mean (one slow step moves nothing) and smoothed from
/// there; a measured split changes only when the new one would be more than `gain` faster at the
/// speeds measured (moving a block moves its particles' data to another core's cache). A speed
/// is the blocks a thread ran over its time on them: it assumes blocks of equal work, as the
/// engine's automatic blocks are cut; with unequal blocks it follows what the blocks cost on
/// each core, which also evens out the threads' times. The split is as fine as the blocks: 8
/// blocks on 2 threads go 5 + 3 only once one thread is below about 0.76 of the other's speed
/// (below 0.8, 5 + 3 is the faster split, but by less than `gain` above 0.76).
class tracker {
public:
  static constexpr double smoothing = 0.1; // weight of the newest step in a measured speed
  static constexpr double gain = 0.05;

  /// `fixed`: the threads' relative speeds (> 0), one per thread of every split_for, never
  /// measured; empty: measured.
  explicit tracker(std::vector<double> fixed = {})
      : rate_(std::move(fixed)), fixed_(!rate_.empty()) {}

  /// The split of `blocks` blocks among `threads` threads, as split() gives it. Not concurrent
  /// with itself or measured().
  const std::vector<std::size_t>& split_for(std::size_t threads, std::size_t blocks) {
    if (rate_.size() != threads && !fixed_)
      rate_.assign(threads, 0.0); // not yet measured
    if (cut_.size() != threads + 1 || cut_.back() != blocks)
      cut_ = split(known() ? rate_ : std::vector<double>(threads, 1.0), blocks);
    return cut_;
  }
  [[nodiscard]] const std::vector<std::size_t>& cut() const noexcept { return cut_; }

  /// After a step on the split split_for gave last: seconds[t], the time thread t spent on its
  /// blocks (ignored where ≤ 0, or for a thread without blocks).
  void measured(std::span<const double> seconds) {
    if (fixed_ || seconds.size() != rate_.size())
      return;
    const bool first = !known();
    double sum = 0.0;
    std::size_t timed = 0;
    for (std::size_t t = 0; t < rate_.size(); ++t)
      if (const std::size_t n = cut_[t + 1] - cut_[t]; n > 0 && seconds[t] > 0.0) {
        const double now = double(n) / seconds[t];
        if (first)
          sum += now, ++timed;
        else
          rate_[t] += smoothing * (now - rate_[t]);
      }
    if (first) {
      if (timed > 0)
        rate_.assign(rate_.size(), sum / double(timed));
      return;
    }
    auto next = split(rate_, cut_.back());
    if (makespan(rate_, next) < (1.0 - gain) * makespan(rate_, cut_))
      cut_ = std::move(next);
  }

private:
  [[nodiscard]] bool known() const {
    return std::all_of(rate_.begin(), rate_.end(), [](double r) { return r > 0.0; });
  }

  std::vector<double> rate_; // blocks per second (or the fixed weights), per thread
  bool fixed_;
  std::vector<std::size_t> cut_{0}; // the split in use
};

} // namespace minidem::balance
