// minidem::balance (balance.hpp): the split of the force loop's blocks between threads of given
// speeds. Every expected split is worked out by hand in the comment beside it: thread t with n_t
// of the equal blocks at speed r_t finishes at n_t / r_t, and the split's time is the largest.
#include <doctest/doctest.h>

#include <limits>
#include <stdexcept>
#include <vector>

#include "../../examples/minidem/balance.hpp"

using minidem::balance::makespan;
using minidem::balance::split;
using minidem::balance::tracker;
using cuts = std::vector<std::size_t>;

TEST_CASE("split gives each thread blocks in proportion to its speed, the fastest split") {
  CHECK(split(std::vector{1.0, 1.0}, 8) == cuts{0, 4, 8});
  // 4 + 4: 4/0.7 = 5.71; 5 + 3: max(5, 4.29) = 5; 6 + 2: 6.
  CHECK(split(std::vector{1.0, 0.7}, 8) == cuts{0, 5, 8});
  CHECK(split(std::vector{0.7, 1.0}, 8) == cuts{0, 3, 8});
  // 3 + 3 + 2 and its orders all take 3: the ties go to the lower threads.
  CHECK(split(std::vector{1.0, 1.0, 1.0}, 8) == cuts{0, 3, 6, 8});
  // 2 + 1: max(1, 1) = 1; 1 + 2: 2; every thread keeps at least one block.
  CHECK(split(std::vector{2.0, 1.0}, 3) == cuts{0, 2, 3});
  CHECK(split(std::vector{100.0, 1.0}, 3) == cuts{0, 2, 3});
  // Fewer blocks than threads: the lower threads take them.
  CHECK(split(std::vector{1.0, 1.0}, 1) == cuts{0, 1, 1});
  CHECK(split(std::vector{1.0, 1.0, 1.0}, 0) == cuts{0, 0, 0, 0});
  CHECK(split(std::vector{1.0}, 5) == cuts{0, 5});
}

TEST_CASE("makespan is the slowest thread's time") {
  CHECK(makespan(std::vector{1.0, 0.7}, cuts{0, 5, 8}) == doctest::Approx(5.0));
  CHECK(makespan(std::vector{1.0, 0.5}, cuts{0, 4, 8}) == doctest::Approx(8.0));
}

TEST_CASE("split refuses speeds that are not finite and positive, and no threads") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const double bad : {0.0, -1.0, nan, inf})
    CHECK_THROWS_AS(split(std::vector{1.0, bad}, 4), std::invalid_argument);
  CHECK_THROWS_AS(split(std::vector<double>{}, 4), std::invalid_argument);
}

TEST_CASE("a tracker with fixed weights splits by them and ignores measurements") {
  tracker fixed({3.0, 1.0});
  // 6 + 2: max(2, 2) = 2; 5 + 3: 3; 7 + 1: 2.33.
  CHECK(fixed.split_for(2, 8) == cuts{0, 6, 8});
  fixed.measured(std::vector{1.0, 1e-6});
  CHECK(fixed.split_for(2, 8) == cuts{0, 6, 8});
  CHECK(fixed.split_for(2, 4) == cuts{0, 3, 4}); // 3 + 1: max(1, 1)
}

namespace {
/// One step of threads at speeds `rate` (blocks per second) on the tracker's split.
void run_step(tracker& t, const std::vector<double>& rate) {
  const auto& cut = t.cut();
  std::vector<double> seconds(rate.size());
  for (std::size_t k = 0; k < rate.size(); ++k)
    seconds[k] = double(cut[k + 1] - cut[k]) / rate[k];
  t.measured(seconds);
}
} // namespace

TEST_CASE("a measured tracker follows the threads' speeds, smoothed, with hysteresis") {
  // The first step sets every speed to its mean: a first step with one thread at a tenth of
  // the other's speed moves no block.
  tracker v;
  CHECK(v.split_for(2, 8) == cuts{0, 4, 8}); // equal until measured
  run_step(v, {1000.0, 100.0});
  CHECK(v.cut() == cuts{0, 4, 8});
  // 1000 and 900 blocks/s: 10 + 10 takes max(0.01, 0.0111) s, 11 + 9 max(0.011, 0.01): 1 %
  // faster, under the 5 % it takes to move a block.
  tracker t;
  t.split_for(2, 20);
  for (int k = 0; k < 30; ++k)
    run_step(t, {1000.0, 900.0});
  CHECK(t.cut() == cuts{0, 10, 20});
  // 1000 and 700: 12 + 8 takes max(0.012, 0.01143), 16 % faster than 10 + 10's 0.01429 and
  // 7 % faster than 11 + 9's 0.01286. After 30 steps the speeds are within 1 % of these.
  tracker u;
  u.split_for(2, 20);
  for (int k = 0; k < 30; ++k)
    run_step(u, {1000.0, 700.0});
  CHECK(u.cut() == cuts{0, 12, 20});
  // Thread 1 slows to 350 blocks/s. One step moves its speed a tenth of the way (~706 → ~670),
  // where 12 + 8 (max(0.012, 0.01194)) is still best; at 350, 15 + 5 is (max(0.015, 0.01429);
  // 14 + 6: 0.01714; 16 + 4: 0.016).
  run_step(u, {1000.0, 350.0});
  CHECK(u.cut() == cuts{0, 12, 20});
  for (int k = 0; k < 60; ++k)
    run_step(u, {1000.0, 350.0});
  CHECK(u.cut() == cuts{0, 15, 20});
  // Another block count or thread count starts from the speeds measured, or equal.
  CHECK(u.split_for(2, 8) == cuts{0, 6, 8}); // 1000 : ~350: 6 + 2 (max(0.006, 0.0057))
  CHECK(u.split_for(3, 9) == cuts{0, 3, 6, 9});
}
