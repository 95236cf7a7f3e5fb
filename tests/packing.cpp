// Tests of packing.hpp: SPEC §9 placement properties.
#include <dembreak/packing.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <iterator>
#include <vector>

using namespace dembreak;

namespace {

struct placed {
  std::vector<double> radii;
  std::vector<Eigen::Vector3d> centres;
};

/// 1–30 fragments of random radii in [smallest, largest]·r_p, placed by `packer`.
placed place(const packing::overlap& packer, std::uint64_t key, const Eigen::Vector3d& c_p,
             double r_p, const Eigen::Vector3d& normal, double smallest = 0.1,
             double largest = 0.9) {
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
