// Tests of families.hpp against SPEC §7 and §12 IV.3.1 (values: tests/reference/, Table III.1).
#include <dembreak/families.hpp>
#include <dembreak/io/families_json.hpp>

#include <boost/math/distributions/chi_squared.hpp>
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "reference/families_values.hpp"

using namespace dembreak;

namespace {
const appearance::incomplete_beta beta_model;
const families::params batch{.rule = families::rule::batch}; // SPEC §7 (the default is capped)

families::family_set draw(double t10, std::size_t count, const families::params& p = batch,
                          std::uint64_t seed = 1) {
  random::stream rng(seed, 0, 0);
  return families::generate(t10, beta_model.passing(t10), p, count, rng);
}

// Combined cumulative passing (%) at each D_i of the fragments of the first n families, the
// missing mass counted as fines: 100·(1 − Σ_f Σ_{j ≤ i} c_fj D_j³ / n).
std::vector<double> combined_passing(const families::family_set& s, std::size_t n) {
  const auto& size = s.size_classes().size;
  std::vector<double> retained(size.size(), 0.0);
  for (std::size_t f = 0; f < n; ++f)
    for (std::size_t i = 0; i < size.size(); ++i)
      retained[i] += s.counts(f)[i] * std::pow(size[i], 3) / double(n);
  std::vector<double> passing(size.size());
  double above = 0.0;
  for (std::size_t i = 0; i < size.size(); ++i)
    passing[i] = 100.0 * (1.0 - (above += retained[i]));
  return passing;
}

// `draws` selections at t10 = 1, 1 + step, ... from two tables and equal streams are the same.
void same_selections(const families::family_table& table, const families::family_table& back,
                     int draws, double step) {
  random::stream a(9, 9, 9), b(9, 9, 9);
  for (int k = 0; k < draws; ++k) {
    const double t10 = 1.0 + step * k;
    const auto x = table.select(t10, a);
    const auto y = back.select(t10, b);
    REQUIRE(x.set->t10() == y.set->t10());
    REQUIRE(x.family == y.family);
    REQUIRE(std::ranges::equal(x.set->counts(x.family), y.set->counts(y.family)));
  }
}
} // namespace

TEST_CASE("class sizes D_i = r^i and retained w_i from the passing curve") {
  const auto s = draw(10.0, 10);
  const auto& c = s.size_classes();
  REQUIRE(c.size.size() == 10);
  const auto& ref = reference::class_passing[1];
  REQUIRE(ref.t10 == 10.0);
  double above = 100.0;
  for (std::size_t i = 0; i < 10; ++i) {
    CHECK(c.size[i] == doctest::Approx(std::pow(2.0, -0.25 * double(i + 1))).epsilon(1e-15));
    CHECK(100.0 * c.retained[i] == doctest::Approx(above - ref.passing[i]).epsilon(1e-10));
    above = ref.passing[i];
  }
  CHECK(100.0 * c.fines == doctest::Approx(ref.passing[9]).epsilon(1e-10));
  CHECK(std::accumulate(c.fine_tail.begin(), c.fine_tail.end(), 0.0) ==
        doctest::Approx(1.0).epsilon(1e-12));
}

TEST_CASE("mass loss 1 − Σ c_i D_i³ reproduces Table III.1's last row (published values)") {
  // Table III.1 (r = 0.8, t10 = 2 %): counts of families F1..F10, one row per size class.
  const std::uint32_t table[10][10] = {
      {1, 1, 1, 1, 1, 1, 1, 1, 1, 1}, {1, 1, 1, 1, 0, 1, 1, 1, 1, 1},
      {1, 1, 1, 1, 2, 1, 0, 0, 1, 1}, {0, 0, 1, 0, 1, 0, 1, 2, 0, 0},
      {0, 1, 1, 1, 3, 1, 2, 0, 1, 2}, {0, 2, 0, 2, 0, 0, 1, 2, 0, 0},
      {2, 0, 0, 2, 2, 1, 0, 1, 0, 3}, {0, 1, 0, 2, 0, 0, 2, 0, 0, 0},
      {3, 2, 1, 2, 1, 5, 3, 3, 2, 2}, {2, 4, 3, 3, 3, 2, 1, 0, 3, 3}};
  const double published[10] = {6.3, 0.6, -1.8, -1.6, 2.1, 3.3, 5.1, 3.6, 4.8, -1.5};
  std::vector<std::uint32_t> counts;
  for (int f = 0; f < 10; ++f)
    for (int i = 0; i < 10; ++i)
      counts.push_back(table[i][f]);
  const families::params p{.ratio = 0.8, .classes = 10, .rule = families::rule::batch};
  const families::family_set s(2.0, families::classes(beta_model.passing(2.0), p), counts);
  // Published to one decimal (±0.05), computed from sizes printed to four (a further ±0.01).
  for (std::size_t f = 0; f < 10; ++f)
    CHECK(std::abs(100.0 * s.mass_loss(f) - published[f]) <= 0.06);
}

TEST_CASE("r = 0.8, n_c = 10, t10 = 2 %: mean counts agree with μ_i within binomial bounds") {
  // Bound: |mean − μ_i| ≤ z·√(N_i p_i (1 − p_i)/F), z = 3.29 (two-sided 0.001 per class, so
  // 0.01 over the 10 classes by Bonferroni), F = 2000 families.
  constexpr std::size_t families_count = 2000;
  const auto s =
      draw(2.0, families_count, {.ratio = 0.8, .classes = 10, .rule = families::rule::batch}, 7);
  for (std::size_t i = 0; i < 10; ++i) {
    const auto& ref = reference::table_iii1[i];
    const double p = ref.mu / ref.trials;
    double mean = 0.0;
    for (std::size_t f = 0; f < families_count; ++f)
      mean += s.counts(f)[i];
    mean /= double(families_count);
    CAPTURE(i);
    CHECK(std::abs(mean - ref.mu) <= 3.29 * std::sqrt(ref.trials * p * (1 - p) / families_count));
  }
}

TEST_CASE("IV.3.1: 1000 families reproduce the passing curve within 2 points; mass loss = fines") {
  for (const auto& ref : reference::class_passing) {
    CAPTURE(ref.t10);
    const auto s = draw(ref.t10, 1000, batch, 2019);
    const auto psd = combined_passing(s, 1000);
    double worst = 0.0;
    for (std::size_t i = 0; i < psd.size(); ++i)
      worst = std::max(worst, std::abs(psd[i] - ref.passing[i]));
    CHECK(worst <= 2.0);
    double loss = 0.0;
    for (std::size_t f = 0; f < s.size(); ++f)
      loss += s.mass_loss(f) / double(s.size());
    CHECK(std::abs(100.0 * loss - ref.passing[9]) <= 1.0);
  }
}

TEST_CASE("every accepted batch of ten is within ±5 % of its theoretical mass") {
  const auto s = draw(20.0, 500);
  const auto& c = s.size_classes();
  const double theory = 10.0 * std::accumulate(c.retained.begin(), c.retained.end(), 0.0);
  for (std::size_t b = 0; b < 50; ++b) {
    double mass = 0.0;
    for (std::size_t f = 10 * b; f < 10 * b + 10; ++f)
      mass += 1.0 - s.mass_loss(f);
    CHECK(std::abs(mass - theory) <= 0.05 * theory + 1e-12);
  }
}

TEST_CASE("the same seed gives the same families; an impossible tolerance is a clear error") {
  CHECK(draw(10.0, 100, batch, 5).all_counts() == draw(10.0, 100, batch, 5).all_counts());
  CHECK(draw(10.0, 100, batch, 5).all_counts() != draw(10.0, 100, batch, 6).all_counts());
  CHECK_THROWS_WITH_AS(
      draw(10.0, 10, {.batch_tolerance = 1e-9, .max_batches = 50, .rule = families::rule::batch}),
      doctest::Contains("50 batches rejected"), convergence_error);
}

TEST_CASE("binomial inversion matches Boost's CDF") {
  for (std::uint32_t n : {10u, 37u, 900u, 5000u})
    for (double p : {0.01, 0.3, 0.5})
      for (double u : {1e-6, 0.2, 0.5, 0.9, 1 - 1e-9}) {
        const auto k = families::binomial(n, p, u);
        const boost::math::binomial_distribution<double> dist(n, p);
        CAPTURE(n);
        CAPTURE(p);
        CAPTURE(u);
        CHECK(boost::math::cdf(dist, k) >= u * (1 - 1e-12));
        if (k > 0)
          CHECK(boost::math::cdf(dist, k - 1) < u * (1 + 1e-12));
      }
}

TEST_CASE("minimum relative size keeps only the classes at or above it") {
  const auto s = draw(20.0, 10, {.min_relative_size = 0.25});
  CHECK(s.size_classes().size.size() == 8); // 2^(-8/4) = 0.25 is kept, 2^(-9/4) is not
  CHECK(100.0 * s.size_classes().fines == doctest::Approx(reference::class_passing[2].passing[7]));
}

TEST_CASE("family table: grid 1..⌊A⌋ %, nearest and stochastic selection, JSON round trip") {
  const families::family_table table(beta_model, 67.7, {}, {.families = 20}, 3);
  REQUIRE(table.sets().size() == 67);
  CHECK(table.sets().front().t10() == 1.0);
  CHECK(table.sets().back().t10() == 67.0);
  random::stream rng(1, 1, 1);
  CHECK(table.select(20.4, rng).set->t10() == 20.0);
  CHECK(table.select(20.6, rng).set->t10() == 21.0);
  CHECK(table.select(0.2, rng).set->t10() == 1.0);
  CHECK(table.select(99.0, rng).set->t10() == 67.0);

  const families::family_table stochastic(
      beta_model, 67.7, {}, {.families = 20, .select = families::selection::stochastic_rounding},
      3);
  int upper = 0;
  constexpr int draws = 20000;
  random::stream rng2(2, 2, 2);
  for (int k = 0; k < draws; ++k)
    upper += stochastic.select(20.3, rng2).set->t10() == 21.0;
  // P(upper) = 0.3: binomial bound at z = 3.29.
  CHECK(std::abs(upper / double(draws) - 0.3) <= 3.29 * std::sqrt(0.3 * 0.7 / draws));

  const auto back = io::family_table_from_json(io::to_json(table), "round-trip");
  REQUIRE(back.sets().size() == table.sets().size());
  same_selections(table, back, 1000, 0.066);
}

TEST_CASE("a malformed table file names the key") {
  auto j = io::to_json(families::family_table(beta_model, 5.0, batch, {.families = 2}, 3));
  j["sets"][1]["counts"][0][0] = -1;
  CHECK_THROWS_WITH_AS((void)io::family_table_from_json(j, "table.json"),
                       doctest::Contains("table.json: key 'sets[1].counts'"), parse_error);
  j.erase("ratio");
  CHECK_THROWS_WITH_AS((void)io::family_table_from_json(j, "table.json"),
                       doctest::Contains("'ratio'"), parse_error);
}

// --- rule::weighted: single families, maximum-entropy weights (families.hpp) -----------------

namespace {
const families::params weighted{.rule = families::rule::weighted};
const families::params weighted_dwt{.min_relative_size = 0.25, .rule = families::rule::weighted};

// The window of within_family_window, restated from its documentation.
bool in_window(const families::family_set& s, std::size_t f, double tolerance) {
  const auto& c = s.size_classes();
  const double theory = std::accumulate(c.retained.begin(), c.retained.end(), 0.0);
  const double finest = std::pow(c.size.back(), 3);
  const double half = std::max(tolerance * theory, finest);
  double top = 0.0;
  for (std::size_t i = 0; i < c.size.size() && top == 0.0; ++i)
    if (s.counts(f)[i] > 0)
      top = std::pow(c.size[i], 3);
  const double m = 1.0 - s.mass_loss(f);
  const double upper = top > 0.5 * (theory - half) ? std::max(1.0, theory + half) : theory + half;
  return m >= theory - half - 1e-12 && m <= upper + 1e-12;
}
} // namespace

TEST_CASE("weighted: the weighted class means equal mu_i (reference, mpmath) to the solver's "
          "tolerance; every family in its mass window") {
  for (const auto& ref : reference::class_mu)
    for (const auto* p : {&weighted, &weighted_dwt}) {
      CAPTURE(ref.t10);
      CAPTURE(p->min_relative_size);
      const auto s = draw(ref.t10, 100, *p, 11);
      REQUIRE(s.weighted());
      CHECK(s.size() >= 100);
      const std::size_t n = s.size_classes().size.size();
      REQUIRE(n == (p->min_relative_size > 0 ? 8u : 10u));
      double total = 0.0;
      for (std::size_t f = 0; f < s.size(); ++f)
        total += s.weight(f);
      CHECK(total == doctest::Approx(1.0).epsilon(1e-14));
      for (std::size_t i = 0; i < n; ++i) {
        double mean = 0.0;
        for (std::size_t f = 0; f < s.size(); ++f)
          mean += s.weight(f) * s.counts(f)[i];
        CAPTURE(i);
        // 1e-10 (weight_tolerance) plus the library's passing curve against mpmath's (~1e-12).
        CHECK(std::abs(mean - ref.mu[i]) <= 2e-10 * ref.mu[i]);
      }
      bool all_in = true;
      for (std::size_t f = 0; f < s.size(); ++f)
        all_in = all_in && in_window(s, f, p->batch_tolerance);
      CHECK(all_in);
      CHECK(families::effective_count(s.weights()) >= 25.0); // min_effective_fraction · 100
    }
}

TEST_CASE("weighted: families drawn by set.draw follow the weights (chi-square, alpha = 0.001)") {
  const auto s = draw(20.0, 100, weighted_dwt, 5);
  // Bins: families in order, merged until each expects >= 20 draws; seed fixed.
  constexpr std::size_t draws = 200000;
  std::vector<double> expected, observed;
  std::vector<std::size_t> bin_of(s.size());
  double e = 0.0;
  for (std::size_t f = 0; f < s.size(); ++f) {
    bin_of[f] = expected.size();
    e += s.weight(f) * draws;
    if (e >= 20.0 || f + 1 == s.size()) {
      expected.push_back(e);
      e = 0.0;
    }
  }
  observed.assign(expected.size(), 0.0);
  random::stream rng(42, 0, 0);
  for (std::size_t k = 0; k < draws; ++k)
    observed[bin_of[s.draw(rng.uniform())]] += 1.0;
  double chi2 = 0.0;
  for (std::size_t b = 0; b < expected.size(); ++b)
    chi2 += (observed[b] - expected[b]) * (observed[b] - expected[b]) / expected[b];
  REQUIRE(expected.size() >= 10);
  const boost::math::chi_squared_distribution<double> dist(double(expected.size() - 1));
  CAPTURE(chi2);
  CAPTURE(expected.size());
  CHECK(chi2 <= boost::math::quantile(boost::math::complement(dist, 0.001)));
  // The guide table gives what a binary search of the cumulative weights gives, for every u.
  std::vector<double> cumulative;
  double sum = 0.0;
  for (const double w : s.weights())
    cumulative.push_back(sum += w);
  const auto inverse = [&](double u) {
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u * cumulative.back());
    return std::min(std::size_t(it - cumulative.begin()), s.size() - 1);
  };
  bool same = true;
  for (std::size_t k = 0; k < 100000; ++k) {
    const double u = rng.uniform();
    same = same && s.draw(u) == inverse(u);
  }
  for (std::size_t f = 0; f < s.size(); ++f) // u exactly on, just below and just above each edge
    for (const double u :
         {cumulative[f] / cumulative.back(), std::nextafter(cumulative[f] / cumulative.back(), 0.0),
          std::nextafter(cumulative[f] / cumulative.back(), 1.0)})
      if (u < 1.0)
        same = same && s.draw(u) == inverse(u);
  CHECK(same);
  // A family of weight 0 is never drawn; u = 0 and u → 1 stay in range.
  CHECK(s.draw(0.0) < s.size());
  CHECK(s.draw(std::nextafter(1.0, 0.0)) < s.size());
}

TEST_CASE("max_entropy_weights: analytic cases, infeasible means") {
  // Two families with counts 0 and 2 and mu = 0.5: w = (3/4, 1/4).
  const std::uint32_t two[] = {0, 2};
  const double half[] = {0.5};
  const auto w = families::max_entropy_weights(two, half, 1e-12, 50);
  REQUIRE(w);
  CHECK((*w)[0] == doctest::Approx(0.75).epsilon(1e-12));
  CHECK((*w)[1] == doctest::Approx(0.25).epsilon(1e-12));
  // Three families 0, 1, 2 and mu = 1: the maximum-entropy answer is uniform.
  const std::uint32_t three[] = {0, 1, 2};
  const double one[] = {1.0};
  const auto u = families::max_entropy_weights(three, one, 1e-12, 50);
  REQUIRE(u);
  for (const double x : *u)
    CHECK(x == doctest::Approx(1.0 / 3.0).epsilon(1e-12));
  // mu outside the range of the counts, or on its edge: no weights.
  const double far[] = {3.0};
  CHECK_FALSE(families::max_entropy_weights(three, far, 1e-12, 50));
  const double edge[] = {2.0};
  CHECK_FALSE(families::max_entropy_weights(three, edge, 1e-12, 50));
  // Two classes whose means cannot both be met: c = (1, 0) and (0, 1), mu = (0.6, 0.6).
  const std::uint32_t swap[] = {1, 0, 0, 1};
  const double both[] = {0.6, 0.6};
  CHECK_FALSE(families::max_entropy_weights(swap, both, 1e-12, 50));
}

TEST_CASE("weighted: a set that cannot converge is a convergence_error naming max_families") {
  families::params p = weighted_dwt;
  p.weight_iterations = 1; // Newton cannot reach 1e-14 in one step
  p.weight_tolerance = 1e-14;
  p.max_families = 200;
  CHECK_THROWS_WITH_AS(draw(20.0, 100, p), doctest::Contains("max_families = 200"),
                       convergence_error);
}

TEST_CASE("weighted: bad parameters name the parameter, its value and the range") {
  CHECK_THROWS_WITH_AS(
      draw(5.0, 10, {.rule = families::rule::weighted, .weight_tolerance = 0}),
      doctest::Contains("families.weight_tolerance = 0 is invalid: must be in (0, 1)"),
      invalid_parameter);
  CHECK_THROWS_WITH_AS(draw(5.0, 10, {.rule = families::rule::weighted, .weight_iterations = 0}),
                       doctest::Contains("families.weight_iterations = 0 is invalid: must be >= 1"),
                       invalid_parameter);
  CHECK_THROWS_WITH_AS(draw(5.0, 10, {.rule = families::rule::weighted, .max_families = 0}),
                       doctest::Contains("families.max_families = 0 is invalid"),
                       invalid_parameter);
  CHECK_THROWS_WITH_AS(
      draw(5.0, 10, {.rule = families::rule::weighted, .min_effective_fraction = 1.5}),
      doctest::Contains("families.min_effective_fraction = 1.5 is invalid: must be in [0, 1]"),
      invalid_parameter);
  CHECK_THROWS_WITH_AS(draw(5.0, 10, {.rule = static_cast<families::rule>(7)}),
                       doctest::Contains("families.rule = 7 is invalid"), invalid_parameter);
  CHECK_THROWS_WITH_AS(
      (void)families::rule_named("tilted"),
      doctest::Contains("families.rule = 'tilted' (valid: batch, weighted, capped)"),
      invalid_parameter);
  CHECK(families::rule_named("weighted") == families::rule::weighted);
  CHECK(std::string(families::rule_name(families::rule::batch)) == "batch");
  CHECK_THROWS_WITH_AS(
      families::family_set(5.0, families::classes({0.8}, {0.5}, 0.5, {1.0}), {1, 2}, {1.0, -1.0}),
      doctest::Contains("family_set weight = -1 is invalid"), invalid_parameter);
  CHECK_THROWS_WITH_AS(
      families::family_set(5.0, families::classes({0.8}, {0.5}, 0.5, {1.0}), {1, 2}, {1.0}),
      doctest::Contains("family_set weights = 1 is invalid: must be one per family (2)"),
      invalid_parameter);
}

TEST_CASE("weighted table: JSON round trip gives the same selections; weights are required") {
  const families::family_table table(beta_model, 67.7, weighted_dwt, {.families = 50}, 8);
  REQUIRE(table.sets().size() == 67);
  const auto j = io::to_json(table);
  CHECK(j["rule"] == "weighted");
  CHECK(j["version"] == 2);
  const auto back = io::family_table_from_json(nlohmann::json::parse(j.dump()), "round-trip");
  CHECK(back.parameters().rule == families::rule::weighted);
  same_selections(table, back, 5000, 0.0133);
  for (std::size_t k = 0; k < table.sets().size(); ++k)
    REQUIRE(table.sets()[k].weights() == back.sets()[k].weights());
  auto missing = j;
  missing["sets"][3].erase("weights");
  CHECK_THROWS_WITH_AS((void)io::family_table_from_json(missing, "table.json"),
                       doctest::Contains("table.json: key 'sets[3].weights'"), parse_error);
  auto unknown = j;
  unknown["rule"] = "tilted";
  CHECK_THROWS_WITH_AS((void)io::family_table_from_json(unknown, "table.json"),
                       doctest::Contains("'rule'"), parse_error);
  // A version-1 file (no rule, no weights) still reads, as rule batch.
  auto v1 = io::to_json(families::family_table(beta_model, 5.0, batch, {.families = 2}, 3));
  v1["version"] = 1;
  v1.erase("rule");
  CHECK(io::family_table_from_json(v1, "v1.json").parameters().rule == families::rule::batch);
}

TEST_CASE("batch rule unchanged: uniform draws, no weights") {
  const auto s = draw(10.0, 100, batch, 5);
  CHECK_FALSE(s.weighted());
  CHECK(s.weight(3) == doctest::Approx(0.01));
  CHECK(s.draw(0.999) == 99);
  CHECK(s.draw(0.0) == 0);
}
