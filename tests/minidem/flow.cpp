// Feed and discharge of minidem (feed.hpp, discharge.hpp, issue 19): the feed's sizes follow the
// requested distribution (chi-square against tests/reference/feed_reference.py), it delivers its
// mass rate within one particle, never places a particle overlapping another or a wall, waits when
// its box is full, and is the same on 1 and 2 threads; a chute discharges all that was fed; with
// breakage the ledger feed = product + hold-up + banked + lost closes to 1e-12.
#include "../../examples/minidem/discharge.hpp"
#include "../../examples/minidem/feed.hpp"
#include "../../examples/minidem/scenario.hpp"
#include "../reference/feed_values.hpp"
#include "common.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

using namespace minidem;

namespace {

feed_options jaw_feed(bool log_uniform) {
  feed_options o;
  o.classes = {{0.025, 0.0315, 0.3}, {0.0315, 0.04, 0.4}, {0.04, 0.05, 0.3}};
  o.log_uniform = log_uniform;
  o.seed = 7;
  return o;
}

/// Chi-square statistic of n draws in the reference cells.
template <std::size_t N>
double chi_square(feed_sizes& sizes, const reference::feed_cell (&cells)[N], std::size_t n) {
  std::vector<double> counts(N, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double d = sizes.draw();
    for (std::size_t c = 0; c < N; ++c)
      if (d >= cells[c].lower && d < cells[c].upper)
        counts[c] += 1.0;
  }
  double x2 = 0.0, total = 0.0;
  for (std::size_t c = 0; c < N; ++c) {
    const double expected = double(n) * cells[c].probability;
    x2 += (counts[c] - expected) * (counts[c] - expected) / expected;
    total += counts[c];
  }
  CHECK(total == double(n)); // every draw inside the classes
  return x2;
}

/// A feed into a 0.2 m cube above a floor, with gravity, spheres of the test material.
struct feed_rig {
  engine e;
  feed f;
  std::ostringstream log;
  feed_rig(const feed_options& o, int threads = 1)
      : e({test::test_material()}, options_with_gravity(threads)), f(o, test::density) {
    e.add_body(test::plane_body(vec3::Zero(), vec3(0, 0, 1), 0.5, 0.5));
  }
  static engine_options options_with_gravity(int threads) {
    auto o = test::options(0.5, 0.5, 0.05, threads);
    o.gravity = vec3(0, 0, -9.81);
    o.time_step = 2e-5;
    o.block_size = 16;
    return o;
  }
};

feed_options box_feed(double rate, vec3 hi) {
  feed_options o;
  o.sizes = {0.01, 0.014, 0.012, 0.008};
  o.rate = rate;
  o.lo = vec3(0, 0, 0);
  o.hi = hi;
  o.seed = 3;
  return o;
}

/// Whether the particles overlap each other or a body.
bool any_overlap(const engine& e) {
  const auto& p = e.store();
  for (std::size_t i = 0; i < p.slots(); ++i) {
    if (!p.alive[i])
      continue;
    for (const auto& b : e.bodies())
      if (b.contact_with(p.position[i], p.radius[i]).overlap > 0.0)
        return true;
    for (std::size_t j = i + 1; j < p.slots(); ++j)
      if (p.alive[j] && (p.position[i] - p.position[j]).norm() < p.radius[i] + p.radius[j])
        return true;
  }
  return false;
}

} // namespace

TEST_CASE("the feed's sizes follow the requested mass fractions (chi-square, alpha 0.01)") {
  for (const bool log_uniform : {true, false}) {
    CAPTURE(log_uniform);
    feed_sizes sizes(jaw_feed(log_uniform));
    const double x2 = log_uniform ? chi_square(sizes, reference::feed_cells_log, 20000)
                                  : chi_square(sizes, reference::feed_cells_uniform, 20000);
    CHECK(x2 < reference::feed_chi2_critical);
  }
  SUBCASE("an explicit list is taken in turn") {
    feed_options o;
    o.sizes = {0.03, 0.02};
    feed_sizes sizes(o);
    CHECK(sizes.draw() == 0.03);
    CHECK(sizes.draw() == 0.02);
    CHECK(sizes.draw() == 0.03);
  }
  SUBCASE("bad classes name the value") {
    feed_options o;
    o.classes = {{0.04, 0.03, 1.0}};
    CHECK_THROWS_WITH_AS(feed_sizes{o}, doctest::Contains("0 < lower < upper"),
                         dembreak::invalid_parameter);
  }
}

TEST_CASE("the feed delivers its mass rate within one particle and places no overlaps") {
  const double rate = 0.2; // kg/s
  feed_rig r(box_feed(rate, vec3(0.2, 0.2, 0.2)));
  const double largest = test::density * 4.0 / 3.0 * std::numbers::pi * std::pow(0.007, 3);
  bool within = true, overlaps = false;
  for (int k = 0; k < 5000; ++k) {
    r.e.step();
    if (r.f.insert(r.e, r.log) > 0)
      overlaps = overlaps || any_overlap(r.e);
    const double due = rate * r.e.time();
    within = within && r.f.mass() <= due && r.f.mass() > due - largest;
  }
  CHECK(within);
  CHECK_FALSE(overlaps);
  CHECK(r.f.count() > 5);
  CHECK(r.e.added_mass() == doctest::Approx(r.f.mass()).epsilon(1e-14));
  CHECK(r.log.str().empty());
}

TEST_CASE("a full feed box makes the feed wait, says so and still places no overlaps") {
  // A box with room for a few particles only, fed much faster than they fall out of it.
  feed_rig r(box_feed(20.0, vec3(0.03, 0.03, 0.03)));
  bool overlaps = false;
  for (int k = 0; k < 200; ++k) {
    r.e.step();
    r.f.insert(r.e, r.log);
    overlaps = overlaps || any_overlap(r.e);
  }
  CHECK_FALSE(overlaps);
  CHECK(r.f.waiting_steps() > 0);
  CHECK(r.f.mass() < 20.0 * r.e.time());
  CHECK(r.log.str().find("no room in the feed box") != std::string::npos);
}

TEST_CASE("the feed is the same on 1 and 2 threads") {
  auto o = box_feed(0.5, vec3(0.2, 0.2, 0.1));
  o.sizes.clear();
  o.classes = {{0.006, 0.01, 0.5}, {0.01, 0.014, 0.5}};
  feed_rig one(o, 1), two(o, 2);
  for (int k = 0; k < 4000; ++k) {
    one.e.step(), two.e.step();
    one.f.insert(one.e, one.log), two.f.insert(two.e, two.log);
  }
  REQUIRE(one.e.store().slots() == two.e.store().slots());
  CHECK(one.e.store().count() > 30);
  bool same = true;
  for (std::size_t k = 0; k < one.e.store().slots(); ++k)
    same = same && one.e.store().position[k] == two.e.store().position[k] &&
           one.e.store().radius[k] == two.e.store().radius[k];
  CHECK(same);
}

TEST_CASE("a chute discharges all that was fed when nothing breaks") {
  // A floor inclined 30° down towards +x and a discharge beyond the plane x = 0.2 m.
  const double a = std::numbers::pi / 6.0;
  engine e({test::test_material()}, feed_rig::options_with_gravity(1));
  e.add_body(test::plane_body(vec3::Zero(), vec3(std::sin(a), 0, std::cos(a)), 0.5, 0.3));
  auto fo = box_feed(0.5, vec3(0.1, 0.1, 0.15));
  fo.lo = vec3(0, 0, 0.06);
  fo.stop = 0.3;
  feed f(fo, test::density);
  discharge_options d;
  d.below_plane = true;
  d.point = vec3(0.2, 0, 0);
  d.normal = vec3(-1, 0, 0);
  discharge out(d);
  std::ostringstream log, csv;
  discharge::write_header(csv);
  while (e.time() < 1.5) {
    e.step();
    out.remove(e, csv);
    f.insert(e, log);
  }
  CHECK(f.count() > 10);
  CHECK(e.store().count() == 0);
  CHECK(out.count() == f.count());
  CHECK(out.mass() == doctest::Approx(f.mass()).epsilon(1e-14));
  nlohmann::json s;
  add_flow_summary(s, e, out, {});
  CHECK(s["mass"]["product"].get<double>() == out.mass());
  CHECK(s["mass"]["lost"].get<double>() == doctest::Approx(0.0).scale(1e-12 * f.mass()));
  CHECK(s["mass"]["ledger_residual"].get<double>() <= 1e-12);
  // One row per product particle (and the header).
  const auto text = csv.str();
  CHECK(std::size_t(std::count(text.begin(), text.end(), '\n')) == out.count() + 1);
}

TEST_CASE("with breakage the ledger feed = product + hold-up + banked + lost closes") {
  // The jaw crusher scenario for 0.8 s: particles break between the plates and leave below.
  auto s = scenario::read(MINIDEM_SOURCE_DIR "/examples/scenarios/jaw_crusher.json",
                          {"/run/time=0.8", "/discharge/measure_from=0.4"});
  auto e = scenario::build(s);
  REQUIRE(s.feed);
  REQUIRE(s.discharge);
  feed f(*s.feed, *s.materials[0].density);
  discharge out(*s.discharge);
  flow_window w;
  std::ostringstream log, csv;
  while (e.time() < *s.duration) {
    e.step();
    out.remove(e, csv);
    mark_window(w, e, out);
    f.insert(e, log);
  }
  nlohmann::json summary;
  add_flow_summary(summary, e, out, w);
  const auto& m = summary["mass"];
  CHECK(e.broken() > 0);
  CHECK(out.count() > 0);
  CHECK(m["banked"].get<double>() > 0.0);
  CHECK(m["feed"].get<double>() == doctest::Approx(f.mass()).epsilon(1e-14));
  CHECK(m["ledger_residual"].get<double>() <= 1e-12);
  CHECK(summary["power"].get<double>() > 0.0);
  CHECK(summary["window"]["start"].get<double>() >= 0.4);
  // P80 of the product is one of its sizes or between two.
  CHECK(summary["product_p80"].get<double>() > 0.0);
  CHECK(summary["product_p80"].get<double>() < 0.05);
}

TEST_CASE("P80 interpolates the cumulative mass between sizes") {
  // 1 kg at 1 mm, 1 kg at 2 mm, 2 kg at 4 mm: 50 % passes 2 mm, 100 % 4 mm → 80 % at 3.2 mm.
  CHECK(passing_size({{0.004, 2.0}, {0.001, 1.0}, {0.002, 1.0}}, 0.8) ==
        doctest::Approx(0.0032).epsilon(1e-12));
  CHECK(passing_size({{0.001, 1.0}}, 0.8) == 0.001);
}
