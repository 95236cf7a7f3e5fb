// Tests of mass_balance.hpp: SPEC §8, the ledger balances exactly for every policy.
#include <dembreak/io/families_json.hpp>
#include <dembreak/mass_balance.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <numeric>

using namespace dembreak;

namespace {

const appearance::incomplete_beta beta_model;

// A table with a relative minimum of 25 % (the DWT's) and one without.
const families::family_table& table(bool dwt) {
  static const families::family_table plain(beta_model, 67.7, {}, {.families = 50}, 11);
  static const families::family_table quarter(beta_model, 67.7, {.min_relative_size = 0.25},
                                              {.families = 50}, 11);
  return dwt ? quarter : plain;
}

struct outcome {
  mass_balance::entry entry;
  double fragment_mass; // recomputed from the fragments' sizes, independently of the policy
  std::vector<double> sizes;
};

template <class Policy>
outcome settle(const Policy& policy, const mass_balance::breakage& b, mass_balance::bank& bank) {
  outcome o;
  o.entry = policy.settle(b, o.sizes, bank);
  mass_balance::exact_sum sum;
  for (double s : o.sizes)
    sum.add(b.parent_mass * s * s * s);
  o.fragment_mass = sum.value();
  return o;
}

// 10^5 random breakages: random parent size and mass, t10, family, absolute minimum.
template <class Policy> void check_ledger(const Policy& policy) {
  mass_balance::bank bank(2, table(false).parameters().ratio, {});
  mass_balance::ledger ledger;
  mass_balance::exact_sum parents, fragments, bank_before;
  random::stream rng(77, 0, 0);
  double worst = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const bool dwt = rng.uniform() < 0.5;
    const double d = 1e-3 + 0.05 * rng.uniform();
    const double mass = 2700.0 * std::numbers::pi / 6.0 * d * d * d * (0.5 + rng.uniform());
    const auto choice = table(dwt).select(1.0 + 66.0 * rng.uniform(), rng);
    const mass_balance::breakage b{.parent_mass = mass,
                                   .parent_size = d,
                                   .material = std::size_t(dwt),
                                   .classes = &choice.set->size_classes(),
                                   .counts = choice.set->counts(choice.family),
                                   .min_size = rng.uniform() < 0.3 ? 0.3 * d * rng.uniform() : 0.0};
    const auto o = settle(policy, b, bank);
    REQUIRE(std::isfinite(o.entry.lost));
    // The fragments the policy produced weigh what its entry says.
    REQUIRE(std::abs(o.fragment_mass - o.entry.fragments) <= 1e-13 * mass);
    worst =
        std::max(worst, std::abs(mass - o.fragment_mass - o.entry.banked - o.entry.lost) / mass);
    for (double s : o.sizes)
      REQUIRE(s * d >= b.min_size);
    ledger.record(o.entry);
    parents.add(mass);
    fragments.add(o.fragment_mass);
  }
  CHECK(worst <= 1e-12);
  const auto t = ledger.totals();
  CHECK(ledger.events() == 100000);
  CHECK(std::abs(t.parent - parents.value()) <= 1e-12 * t.parent);
  CHECK(std::abs(t.fragments - fragments.value()) <= 1e-12 * t.parent);
  CHECK(std::abs(t.parent - t.fragments - t.banked - t.lost) <= 1e-12 * t.parent);
  // The bank holds what the ledger says was banked.
  mass_balance::exact_sum in_bank;
  for (std::size_t m = 0; m < 2; ++m)
    for (double x : bank.mass(m))
      in_bank.add(x);
  CHECK(std::abs(in_bank.value() - t.banked) <= 1e-12 * t.parent);
}

} // namespace

TEST_CASE("discard: the ledger balances over 1e5 random breakages") {
  check_ledger(mass_balance::discard{});
}
TEST_CASE("to_finest: the ledger balances over 1e5 random breakages") {
  check_ledger(mass_balance::to_finest{});
}
TEST_CASE("fines_bank: the ledger balances over 1e5 random breakages") {
  check_ledger(mass_balance::fines_bank{});
}

TEST_CASE("policies on one family with a known deficit") {
  // Two fragments of D = 1/2 and one of D = 1/4 from a 1 kg parent: 0.25 + 1/64 kg, 0.734375
  // kg missing. Classes 1/2 and 1/4 (ratio 1/2).
  const families::classes c({0.5, 0.25}, {0.5, 0.2}, 0.3, std::vector<double>(40, 1.0 / 40));
  const std::uint32_t counts[] = {2, 1};
  const mass_balance::breakage b{1.0, 0.01, 0, &c, counts, 0.0};
  mass_balance::bank bank(1, 0.5, {.top_size = 0.01, .classes = 60});

  const auto d = settle(mass_balance::discard{}, b, bank);
  CHECK(d.entry.fragments == 0.265625);
  CHECK(d.entry.lost == 0.734375);

  // to_finest: 0.734375 / (1/64) = 47 fragments of 1/4, no remainder.
  const auto f = settle(mass_balance::to_finest{}, b, bank);
  CHECK(f.sizes.size() == 3 + 47);
  CHECK(f.entry.lost == doctest::Approx(0.0).scale(1.0).epsilon(1e-15));

  const auto k = settle(mass_balance::fines_bank{}, b, bank);
  CHECK(k.entry.banked == doctest::Approx(0.734375).epsilon(1e-15));
  CHECK(std::abs(k.entry.lost) <= 1e-15);
  // Everything went below class 1/4 of a 10 mm parent: bank classes of 1/4·10 mm and finer.
  const auto mass = bank.mass(0);
  CHECK(mass[0] + mass[1] == 0.0);
  CHECK(std::accumulate(mass.begin(), mass.end(), 0.0) == doctest::Approx(0.734375));
}

TEST_CASE("selectable runs the policy it names") {
  // The same family as above: 0.734375 kg missing from 1 kg.
  const families::classes c({0.5, 0.25}, {0.5, 0.2}, 0.3, std::vector<double>(40, 1.0 / 40));
  const std::uint32_t counts[] = {2, 1};
  const mass_balance::breakage b{1.0, 0.01, 0, &c, counts, 0.0};
  mass_balance::bank bank(1, 0.5, {.top_size = 0.01, .classes = 60});
  using mass_balance::policy_named;
  const auto d = settle(mass_balance::selectable{policy_named("discard")}, b, bank);
  CHECK(d.entry.lost == 0.734375);
  CHECK(d.sizes.size() == 3);
  const auto f = settle(mass_balance::selectable{policy_named("to_finest")}, b, bank);
  CHECK(f.sizes.size() == 3 + 47);
  const auto k = settle(mass_balance::selectable{policy_named("fines_bank")}, b, bank);
  CHECK(k.entry.banked == doctest::Approx(0.734375).epsilon(1e-15));
  CHECK(mass_balance::selectable{}.choice == mass_balance::selectable::policy::fines_bank);
  CHECK_THROWS_WITH_AS(policy_named("finest"), doctest::Contains("'finest'"), invalid_parameter);
}

TEST_CASE("a surplus is trimmed by the finest fragments, or kept as negative loss") {
  const families::classes c({0.9}, {0.7}, 0.3, std::vector<double>(40, 1.0 / 40));
  const std::uint32_t counts[] = {2}; // 2·0.729 = 1.458 kg from 1 kg
  const mass_balance::breakage b{1.0, 0.01, 0, &c, counts, 0.0};
  mass_balance::bank bank(1, 0.9, {});
  std::vector<double> out;
  // The SPEC's choice (keep_surplus): the surplus of 0.458 kg is negative loss, never banked.
  auto e = mass_balance::fines_bank{true}.settle(b, out, bank);
  CHECK(e.banked == 0.0);
  CHECK(e.lost == doctest::Approx(-0.458));
  out.clear();
  CHECK(mass_balance::to_finest{true}.settle(b, out, bank).lost == doctest::Approx(-0.458));
  CHECK(out.size() == 2);
  // The default: one fragment of 0.729 kg goes; fines_bank banks the 0.271 kg then missing,
  // to_finest counts it as lost (0.271 < half of 0.729 rounds to no extra fragment).
  out.clear();
  e = mass_balance::fines_bank{}.settle(b, out, bank);
  CHECK(out.size() == 1);
  CHECK(e.banked == doctest::Approx(0.271).epsilon(1e-14));
  CHECK(std::abs(e.lost) <= 1e-15);
  out.clear();
  CHECK(mass_balance::to_finest{}.settle(b, out, bank).lost == doctest::Approx(0.271));
  CHECK(out.size() == 1);
}

TEST_CASE("to_finest keeps a parent with no class above the minimum whole") {
  const families::classes c({0.5, 0.25}, {0.5, 0.2}, 0.3, std::vector<double>(40, 1.0 / 40));
  const std::uint32_t counts[] = {2, 1};
  // 10 mm parent, minimum 6 mm: no class (5 mm, 2.5 mm) is allowed.
  const mass_balance::breakage b{1.0, 0.01, 0, &c, counts, 0.006};
  mass_balance::bank bank(1, 0.5, {});
  std::vector<double> out;
  const auto e = mass_balance::to_finest{}.settle(b, out, bank);
  CHECK(out == std::vector<double>{1.0});
  CHECK(e.fragments == 1.0);
  CHECK(e.lost == 0.0);
}

TEST_CASE("an absolute minimum drops the classes below it; fines_bank keeps them by size") {
  const families::classes c({0.5, 0.25}, {0.5, 0.2}, 0.3, std::vector<double>(40, 1.0 / 40));
  const std::uint32_t counts[] = {1, 8};                           // 0.125 + 8/64 = 0.25 kg
  const mass_balance::breakage b{1.0, 0.01, 0, &c, counts, 0.003}; // 2.5 mm < 3 mm: dropped
  mass_balance::bank bank(1, 0.5, {.top_size = 0.01, .classes = 60});
  std::vector<double> out;
  const auto e = mass_balance::fines_bank{}.settle(b, out, bank);
  CHECK(out == std::vector<double>{0.5});
  CHECK(e.fragments == 0.125);
  // The eight dropped fragments (0.125 kg) sit in the class of 2.5 mm: [2.5, 5) mm is class 1.
  CHECK(bank.mass(0)[1] == doctest::Approx(0.125));
  CHECK(e.banked == doctest::Approx(0.875));
}

TEST_CASE("compensated sums stay exact where naive sums drift") {
  mass_balance::exact_sum s;
  double naive = 0.0;
  for (int k = 0; k < 1000000; ++k) {
    s.add(0.1);
    naive += 0.1;
  }
  CHECK(std::abs(s.value() - 100000.0) <= 1e-10);
  CHECK(std::abs(naive - 100000.0) > 1e-7); // the reason for compensation
}

TEST_CASE("the fines bank round-trips through JSON") {
  mass_balance::bank bank(2, 0.5, {.top_size = 0.02, .classes = 10});
  bank.deposit(1, bank.offset(0.01), 2.0, 0.25);
  const auto back = io::bank_from_json(io::to_json(bank), "bank.json");
  CHECK(back.materials() == 2);
  CHECK(std::ranges::equal(back.mass(1), bank.mass(1)));
  CHECK(back.upper_edge(3) == bank.upper_edge(3));
}
