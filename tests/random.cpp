// Tests of random.hpp: counter-based streams keyed by (seed, uid, counter).
#include <dembreak/random.hpp>

#include <doctest/doctest.h>

#include <array>
#include <vector>

#include "reference/random_values.hpp"

using dembreak::random::stream;

namespace {
std::vector<std::uint64_t> draw(stream s, int n) {
  std::vector<std::uint64_t> v(static_cast<std::size_t>(n));
  for (auto& x : v)
    x = s.bits();
  return v;
}
} // namespace

TEST_CASE("the same key gives the same numbers, another key other numbers") {
  CHECK(draw(stream(7, 42, 3), 11) == draw(stream(7, 42, 3), 11));
  CHECK(draw(stream(7, 42, 3), 11) != draw(stream(8, 42, 3), 11));
  CHECK(draw(stream(7, 42, 3), 11) != draw(stream(7, 43, 3), 11));
  CHECK(draw(stream(7, 42, 3), 11) != draw(stream(7, 42, 4), 11));
}

TEST_CASE("uniform doubles lie strictly inside (0, 1)") {
  stream s(1, 2, 3);
  for (int k = 0; k < 100000; ++k) {
    const double u = s.uniform();
    REQUIRE(u > 0.0);
    REQUIRE(u < 1.0);
  }
}

TEST_CASE("uniform is uniform: chi-square over 100 bins at alpha = 0.01") {
  constexpr int bins = 100;
  constexpr int n = 100000;
  std::array<int, bins> count{};
  stream s(2026, 1, 0);
  for (int k = 0; k < n; ++k)
    ++count[static_cast<std::size_t>(s.uniform() * bins)];
  double chi2 = 0.0;
  for (int c : count)
    chi2 += (c - n / bins) * (c - n / bins) / double(n / bins);
  CHECK(chi2 < dembreak::reference::chi2[0].critical);
}

TEST_CASE("streams of neighbouring uids are independent: 10x10 chi-square at alpha = 0.01") {
  // The first draw of uid k against the first draw of uid k + 1, as particles k and k + 1 would.
  constexpr int bins = 10;
  constexpr int n = 100000;
  std::array<int, bins * bins> count{};
  for (int k = 0; k < n; ++k) {
    const double a = stream(99, std::uint64_t(k), 0).uniform();
    const double b = stream(99, std::uint64_t(k) + 1, 0).uniform();
    ++count[static_cast<std::size_t>(a * bins) * bins + static_cast<std::size_t>(b * bins)];
  }
  const double expected = double(n) / (bins * bins);
  double chi2 = 0.0;
  for (int c : count)
    chi2 += (c - expected) * (c - expected) / expected;
  CHECK(chi2 < dembreak::reference::chi2[0].critical);
}
