// No breakage makes mass (SPEC §7–8 [revised 2026-12], docs/families.md): 1e5 random events
// through the family tables and mass-balance policies breakage_model uses, by default rule
// (capped), every selection and every policy; the same through breakage_model; and the capped
// rule's class means against the appearance curve (chi-square at α = 0.001, fixed seeds).
#include <dembreak/appearance.hpp>
#include <dembreak/breakage_model.hpp>
#include <dembreak/families.hpp>
#include <dembreak/mass_balance.hpp>

#include <boost/math/distributions/chi_squared.hpp>
#include <doctest/doctest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "reference/families_values.hpp"
#include "reference_materials.hpp"
#include "vector_store.hpp"

using namespace dembreak;

namespace {

const appearance::incomplete_beta beta_model; // Table IV.4 (the copper ore's curve)
constexpr double A = 67.7;                    // copper ore (Table IV.5)
constexpr double density = 2700.0;

/// The tables of the default family rule, for the 0 and 25 % relative minimum sizes.
const std::vector<families::family_table>& tables() {
  static const std::vector<families::family_table> t = [] {
    std::vector<families::family_table> out;
    for (const double minimum : {0.0, 0.25})
      out.emplace_back(beta_model, A, families::params{.min_relative_size = minimum},
                       families::table_params{}, 11);
    return out;
  }();
  return t;
}

} // namespace

TEST_CASE("the default family rule is capped: no family of any table weighs more than its parent") {
  CHECK(families::params{}.rule == families::rule::capped);
  for (const auto& table : tables())
    for (const auto& set : table.sets()) {
      CAPTURE(set.t10());
      CHECK(set.weighted());
      for (std::size_t f = 0; f < set.size(); ++f)
        REQUIRE(set.mass_loss(f) >= -1e-12);
    }
}

TEST_CASE("property: 1e5 random breakages, every selection and policy — no mass made") {
  // t10 uniform in [1 %, A], half of the events in [1 %, 3 %]; parent sizes 1–50 mm; the
  // absolute minimum size 0 or up to 1.2 parent sizes (down to no class kept), with the table's
  // relative minimum of 0 or 25 %.
  random::stream rng(2026, 12, 0);
  using policy = mass_balance::selectable::policy;
  mass_balance::bank bank(1, families::params{}.ratio, {.top_size = 0.1, .classes = 60});
  std::vector<double> out;
  double worst_excess = -1.0; // max over events of (fragments − parent)/parent
  double worst_ledger = 0.0;
  double worst_size = 0.0;
  std::size_t events = 0, no_class = 0, low = 0;
  for (; events < 100000; ++events) {
    const double t10 =
        rng.uniform() < 0.5 ? 1.0 + 2.0 * rng.uniform() : 1.0 + (A - 1.0) * rng.uniform();
    low += t10 <= 3.0 ? 1 : 0;
    const auto& table = tables()[events % 2];
    const auto select =
        events % 4 < 2 ? families::selection::nearest : families::selection::stochastic_rounding;
    const auto choice = table.select(t10, rng, families::selectable_selection{select});
    const double d = 1e-3 + 49e-3 * rng.uniform();
    const double m = density * std::numbers::pi / 6.0 * d * d * d;
    const double min_size = rng.uniform() < 0.5 ? 0.0 : 1.2 * d * rng.uniform();
    no_class += min_size > choice.set->size_classes().size[0] * d ? 1 : 0;
    const mass_balance::breakage b{.parent_mass = m,
                                   .parent_size = d,
                                   .material = 0,
                                   .classes = &choice.set->size_classes(),
                                   .counts = choice.set->counts(choice.family),
                                   .min_size = min_size};
    for (const auto p : {policy::discard, policy::to_finest, policy::fines_bank}) {
      out.clear();
      const auto e = mass_balance::selectable{.choice = p}.settle(b, out, bank);
      double fragments = 0.0;
      for (const double x : out) {
        REQUIRE(std::isfinite(x));
        REQUIRE(x > 0.0);
        worst_size = std::max(worst_size, x);
        fragments += m * x * x * x;
      }
      REQUIRE(std::isfinite(e.fragments + e.banked + e.lost));
      REQUIRE(e.banked >= 0.0);
      REQUIRE(std::abs(fragments - e.fragments) <= 1e-12 * m); // the entry books what was made
      worst_excess = std::max(worst_excess, (e.fragments - m) / m);
      worst_ledger = std::max(worst_ledger, e.relative_error());
      if (p == policy::to_finest) // tops up only: whatever is lost is less than one fragment
        REQUIRE(e.lost >= -1e-12 * m);
    }
  }
  MESSAGE("worst (fragments − parent)/parent = ", worst_excess, ", worst ledger error ",
          worst_ledger, "; ", low, " events at t10 <= 3 %, ", no_class, " with no class kept");
  CHECK(low > 50000);
  CHECK(no_class > 1000);
  CHECK(worst_excess <= 1e-12);
  CHECK(worst_ledger <= 1e-12);
  CHECK(worst_size <= 1.0);
}

TEST_CASE("property: breakage_model with its defaults makes no mass, for each policy") {
  // Impacts of 0.5–3 times the capacity Ef·m_p (t10 ≈ 2–10 %) on 20000 particles of 2–32 mm,
  // relative minimum 25 %, absolute minimum 1 mm.
  using policy = mass_balance::selectable::policy;
  using model_type = breakage_model<test::vector_store, selectable_config>;
  for (const auto p : {policy::discard, policy::to_finest, policy::fines_bank}) {
    CAPTURE(static_cast<int>(p));
    model_type model({test::copper_ore()},
                     {.seed = 7, .families = {.min_relative_size = 0.25}, .min_size = 1e-3},
                     mass_balance::selectable{.choice = p});
    test::vector_store s;
    random::stream rng(3, 0, 0);
    for (std::size_t i = 0; i < 20000; ++i) {
      const auto id = s.add(2e-3 + 30e-3 * rng.uniform(), density, 0);
      model.on_particle_created(s, id, 1000 + i);
    }
    for (std::size_t id = 0; id < 20000; ++id) {
      const auto& q = s.particles[id];
      const double capacity = q.mass * q.state.fracture_energy;
      model.on_contact_end(s, {.first = contact_body<std::size_t>::particle(id),
                               .second = contact_body<std::size_t>::geometry(236e9),
                               .e_norm = (0.5 + 2.5 * rng.uniform()) * capacity,
                               .e_tang = 0.0,
                               .normal = Eigen::Vector3d(0, 0, 1)});
    }
    const std::size_t before = s.particles.size();
    const std::size_t broken = model.apply_pending(s);
    std::vector<double> fragment_mass(before, 0.0);
    for (std::size_t j = before; j < s.particles.size(); ++j) {
      const auto& f = s.particles[j];
      REQUIRE(std::isfinite(f.mass));
      REQUIRE(f.diameter <= s.particles[f.parent].diameter);
      fragment_mass[f.parent] += f.mass;
    }
    double worst = -1.0;
    for (std::size_t i = 0; i < before; ++i)
      if (fragment_mass[i] > 0.0)
        worst = std::max(worst, (fragment_mass[i] - s.particles[i].mass) / s.particles[i].mass);
    double ledger = 0.0;
    for (const auto& b : model.log().breakages)
      ledger = std::max(ledger, b.mass_error);
    CHECK(broken > 10000);
    CHECK(worst <= 1e-12);
    CHECK(ledger <= 1e-12);
    const auto t = model.ledger().totals();
    CHECK(t.lost >= -1e-12 * t.parent);
    CHECK(std::abs(t.parent - t.fragments - t.banked - t.lost) <= 1e-12 * t.parent);
  }
}

TEST_CASE("capped families drawn from a table meet the class means (chi-square, α = 0.001)") {
  // 1e5 draws from the set of each t10 of reference::class_mu (10 classes, no minimum). The
  // statistic N·(c̄ − μ)ᵀ Σ⁻¹ (c̄ − μ), Σ the covariance of the counts under the set's draw
  // probabilities, is χ²(10) if the draws have the theory's means μ_i. At t10 = 1 % the capped
  // rule meets 99.6 % of every μ_i (docs/families.md: 0.26 points of passing at most), so μ is
  // compared after the same shrink there; the shrink found is checked to be at most 0.4 %.
  const auto& table = tables()[0];
  const double critical = boost::math::quantile(boost::math::chi_squared(10.0), 0.999);
  for (const auto& ref : reference::class_mu) {
    if (ref.t10 > A)
      continue;
    CAPTURE(ref.t10);
    const auto& set = table.sets()[static_cast<std::size_t>(std::lround(ref.t10)) - 1];
    REQUIRE(set.t10() == ref.t10);
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(10);
    Eigen::MatrixXd second = Eigen::MatrixXd::Zero(10, 10);
    for (std::size_t f = 0; f < set.size(); ++f) {
      Eigen::VectorXd c(10);
      for (Eigen::Index i = 0; i < 10; ++i)
        c(i) = set.counts(f)[std::size_t(i)];
      mean += set.weight(f) * c;
      second += set.weight(f) * c * c.transpose();
    }
    const Eigen::MatrixXd covariance = second - mean * mean.transpose();
    Eigen::VectorXd mu(10);
    for (Eigen::Index i = 0; i < 10; ++i)
      mu(i) = ref.mu[i];
    const double kept = mean.dot(mu) / mu.dot(mu); // the common shrink of the set's means
    CHECK(kept >= (ref.t10 < 1.5 ? 0.996 - 1e-9 : 1.0 - 1e-9));
    CHECK(kept <= 1.0 + 1e-9);
    const Eigen::VectorXd target = (ref.t10 < 1.5 ? kept : 1.0) * mu;

    random::stream rng(99, std::uint64_t(ref.t10), 0);
    constexpr std::size_t draws = 100000;
    Eigen::VectorXd drawn = Eigen::VectorXd::Zero(10);
    for (std::size_t k = 0; k < draws; ++k) {
      const auto c = set.counts(set.draw(rng.uniform()));
      for (Eigen::Index i = 0; i < 10; ++i)
        drawn(i) += c[std::size_t(i)];
    }
    const Eigen::VectorXd delta = drawn / double(draws) - target;
    const double statistic = double(draws) * delta.dot(covariance.ldlt().solve(delta));
    MESSAGE("t10 = ", ref.t10, " %: chi-square = ", statistic, " (critical ", critical,
            "), means kept ", kept);
    CHECK(statistic < critical);
  }
}
