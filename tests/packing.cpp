// Tests of packing.hpp and packing/uniform.hpp: SPEC §9 placement properties.
#include <dembreak/packing.hpp>
#include <dembreak/packing/uniform.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <vector>

#include "reference/packing_values.hpp"

using namespace dembreak;

namespace {

struct placed {
  std::vector<double> radii;
  std::vector<Eigen::Vector3d> centres;
};

/// 1–30 fragments of random radii in [smallest, largest]·r_p, placed by `packer`.
template <packing::Packer K>
placed place(const K& packer, std::uint64_t key, const Eigen::Vector3d& c_p, double r_p,
             const Eigen::Vector3d& normal, double smallest = 0.1, double largest = 0.9) {
  random::stream rng(key, 1, 0);
  placed p;
  const int n = 1 + int(rng.uniform() * 30);
  for (int j = 0; j < n; ++j)
    p.radii.push_back(r_p * (smallest + (largest - smallest) * rng.uniform()));
  std::sort(p.radii.rbegin(), p.radii.rend());
  p.centres.resize(p.radii.size());
  packer.place(c_p, r_p, normal, p.radii, rng, p.centres);
  return p;
}

double total_overlap(const placed& p) {
  double sum = 0.0;
  for (std::size_t j = 0; j < p.radii.size(); ++j)
    sum += packing::overlap_with(p.centres[j], p.radii[j], std::span(p.centres).first(j),
                                 std::span(p.radii).first(j));
  return sum;
}

} // namespace

TEST_CASE("centres inside the parent, mass centre at the parent's, largest in the plane ⟂ n") {
  const packing::overlap packer;
  const Eigen::Vector3d c_p(0.3, -1.0, 2.0);
  const double r_p = 0.01;
  for (std::uint64_t key = 0; key < 2000; ++key) {
    random::stream rng(key, 2, 0);
    const Eigen::Vector3d n =
        Eigen::Vector3d(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5).normalized();
    const auto p = place(packer, key, c_p, r_p, n);
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (std::size_t j = 0; j < p.radii.size(); ++j) {
      REQUIRE((p.centres[j] - c_p).norm() <= (r_p - p.radii[j]) * (1 + 1e-12));
      moment += std::pow(p.radii[j], 3) * (p.centres[j] - c_p);
    }
    REQUIRE(moment.norm() <= 1e-12 * std::pow(r_p, 4));
    for (std::size_t j = 0; j < std::min<std::size_t>(3, p.radii.size()); ++j)
      REQUIRE(std::abs((p.centres[j] - c_p).dot(n)) <= 1e-12 * r_p);
  }
}

TEST_CASE("two in the plane when asked, and a lone fragment at the centre") {
  const packing::overlap two({.candidates = 8, .in_plane = 2});
  random::stream rng(1, 1, 1);
  const double radii[] = {0.004, 0.004, 0.002, 0.001};
  Eigen::Vector3d centres[4];
  two.place({0, 0, 0}, 0.005, {0, 0, 1}, radii, rng, centres);
  CHECK(std::abs(centres[0].z()) <= 1e-15);
  CHECK(std::abs(centres[1].z()) <= 1e-15);
  const double lone[] = {0.003};
  two.place({1, 2, 3}, 0.005, {0, 0, 1}, std::span(lone), rng, std::span(centres, 1));
  CHECK((centres[0] - Eigen::Vector3d(1, 2, 3)).norm() <= 1e-15);
}

TEST_CASE("more candidates give less overlap (rejection sampling prefers less overlap)") {
  // Candidates are scored in groups of four: 5 and 8 need a second group, 5 a partial one.
  const int counts[] = {1, 2, 4, 5, 8};
  double totals[std::size(counts)] = {};
  for (std::size_t c = 0; c < std::size(counts); ++c) {
    const packing::overlap packer({.candidates = counts[c]});
    for (std::uint64_t key = 0; key < 300; ++key)
      // Small fragments (as below the largest classes of a family), where free space exists.
      totals[c] += total_overlap(place(packer, key, {0, 0, 0}, 1.0, {0, 0, 1}, 0.05, 0.25));
  }
  for (std::size_t c = 1; c < std::size(counts); ++c) {
    CAPTURE(counts[c]);
    CHECK(totals[c] < totals[c - 1]);
  }
  CHECK(totals[4] < 0.8 * totals[0]);
}

TEST_CASE("invalid packing parameters are rejected by name") {
  CHECK_THROWS_WITH_AS(packing::overlap({.candidates = 0}), doctest::Contains("packing.candidates"),
                       invalid_parameter);
  CHECK_THROWS_WITH_AS(packing::overlap({.in_plane = 4}), doctest::Contains("packing.in_plane"),
                       invalid_parameter);
}

// A packer that cannot be built from packing::params is not a Packer.
struct unparameterised_packer {
  void place(const Eigen::Vector3d&, double, const Eigen::Vector3d&, std::span<const double>,
             random::stream&, std::span<Eigen::Vector3d>) const {}
};
static_assert(packing::Packer<packing::uniform>);
static_assert(!packing::Packer<unparameterised_packer>);

TEST_CASE("uniform: centres inside their balls, mass centre at the parent's, same for a seed") {
  const packing::uniform packer;
  const Eigen::Vector3d c_p(0.3, -1.0, 2.0);
  const double r_p = 0.01;
  std::size_t off_plane = 0; // of the largest three: no plane ⟂ n holds them
  for (std::uint64_t key = 0; key < 2000; ++key) {
    const Eigen::Vector3d n(0, 0, 1);
    const auto p = place(packer, key, c_p, r_p, n);
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (std::size_t j = 0; j < p.radii.size(); ++j) {
      REQUIRE((p.centres[j] - c_p).norm() <= (r_p - p.radii[j]) * (1 + 1e-12));
      moment += std::pow(p.radii[j], 3) * (p.centres[j] - c_p);
    }
    double mass = 0.0;
    for (const double r : p.radii)
      mass += r * r * r;
    REQUIRE(moment.norm() <= 1e-12 * mass * r_p); // mass centre at c_p, 1e-12 of r_p
    const auto again = place(packer, key, c_p, r_p, n);
    REQUIRE(again.centres == p.centres);
    if (p.radii.size() >= 2 && std::abs((p.centres[1] - c_p).dot(n)) > 1e-6 * r_p)
      ++off_plane;
  }
  CHECK(off_plane > 1000);
  const auto a = place(packer, 1, c_p, r_p, {0, 0, 1}, 0.1, 0.2);
  const auto b = place(packer, 1001, c_p, r_p, {0, 0, 1}, 0.1, 0.2);
  CHECK(a.centres != b.centres);
  // A lone fragment lands on the parent's centre.
  const double lone[] = {0.003};
  Eigen::Vector3d centre;
  random::stream rng(1, 1, 1);
  packer.place(c_p, r_p, {0, 0, 1}, std::span(lone), rng, std::span(&centre, 1));
  CHECK((centre - c_p).norm() <= 1e-15);
}

TEST_CASE("uniform: small fragments' radial positions follow (ρ/ρ_max)³ (KS at 1 %)") {
  // One large fragment, r_0³ = R_p³ − n·r³, and n = 2000 small ones of r = 0.01 R_p: the mass
  // centre shift is at most the large one's reach R_p − r_0 ≈ 6.7e-4 R_p (its mass dominates)
  // plus ~1e-5 R_p from the small ones, which moves their CDF by ≲ 3·6.7e-4/0.99 ≈ 2e-3, far
  // below the KS critical value (scipy, tests/reference/packing_reference.py).
  const auto& ks = reference::packing_ks;
  const double r_p = 1.0, r = 0.01;
  std::vector<double> radii(std::size_t(ks.n) + 1, r);
  radii[0] = std::cbrt(1.0 - ks.n * r * r * r);
  std::vector<Eigen::Vector3d> centres(radii.size());
  random::stream rng(42, 7, 0);
  const Eigen::Vector3d c_p(1.0, 2.0, 3.0);
  packing::uniform{}.place(c_p, r_p, {0, 0, 1}, radii, rng, centres);
  std::vector<double> u; // F(ρ) = (ρ/ρ_max)³ of each small fragment
  for (std::size_t j = 1; j < radii.size(); ++j)
    u.push_back(std::pow((centres[j] - c_p).norm() / (r_p - r), 3));
  std::sort(u.begin(), u.end());
  const double n = double(u.size());
  double d = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i)
    d = std::max({d, double(i + 1) / n - u[i], u[i] - double(i) / n});
  CAPTURE(d);
  CHECK(d < ks.critical);
}

TEST_CASE("uniform: invalid packing parameters are rejected by name") {
  CHECK_THROWS_WITH_AS(packing::uniform({.candidates = 0}), doctest::Contains("packing.candidates"),
                       invalid_parameter);
  CHECK_THROWS_WITH_AS(packing::uniform({.in_plane = 1}), doctest::Contains("packing.in_plane"),
                       invalid_parameter);
}
