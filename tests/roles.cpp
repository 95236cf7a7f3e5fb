// Tests of the role concepts (role.hpp, config.hpp and each role's header), the alternative
// models (Vogel–Peukert fracture energy, Gaudin–Schuhmann appearance), the family rule and
// selection policies, and a user config read from a material file and run through the model.
#include <dembreak/appearance/gaudin_schuhmann.hpp>
#include <dembreak/breakage_model.hpp>
#include <dembreak/damage/miner.hpp>
#include <dembreak/fracture_energy/vogel_peukert.hpp>
#include <dembreak/io/json.hpp>
#include <dembreak/packing/uniform.hpp>
#include <dembreak/t10/shi_kojovic.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include "reference/roles_values.hpp"
#include "reference_materials.hpp"
#include "vector_store.hpp"

using namespace dembreak;

namespace {

bool close(double a, double b, double rel = 1e-13) {
  return std::abs(a - b) <= rel * std::abs(b);
}

// --- models missing one expression of their role's concept -----------------------------------

struct no_validate {
  double x = 0.0;
};
struct valid_params {
  void validate() const {}
};

/// A fracture-energy distribution lacking expression `Missing` (0 cdf, 1 quantile, 2 sample).
template <int Missing> struct partial_distribution {
  double cdf(double) const requires(Missing != 0) { return 0.5; }
  double quantile(double) const requires(Missing != 1) { return 1.0; }
  double sample(double) const requires(Missing != 2) { return 1.0; }
};
/// A fracture-energy model whose distribution lacks `Missing`; 3: no at(d); 4: params without
/// validate(); 5: not constructible from its params.
template <int Missing> struct partial_fracture_energy {
  using params = std::conditional_t<Missing == 4, no_validate, valid_params>;
  explicit partial_fracture_energy(const params&) requires(Missing != 5) {}
  partial_distribution<Missing> at(double) const requires(Missing != 3) { return {}; }
};

template <int Missing> struct partial_damage {
  using params = valid_params;
  explicit partial_damage(const params&) {}
  double solve(double) const requires(Missing != 0) { return 0.0; }
};

template <int Missing> struct partial_t10 {
  using params = valid_params;
  explicit partial_t10(const params&) {}
  double t10(double, const fracture_energy::at_size&) const requires(Missing != 0) { return 1.0; }
  double max_t10() const requires(Missing != 1) { return 50.0; }
};

struct not_a_curve {};
template <int Missing> struct partial_appearance {
  using params = valid_params;
  explicit partial_appearance(const params&) {}
  auto passing(double) const requires(Missing != 0) {
    if constexpr (Missing == 1)
      return not_a_curve{};
    else
      return appearance::power_law_curve{1.0, 1.0};
  }
};

template <int Missing> struct partial_split {
  explicit partial_split(const energy_split::params&) {}
  bool ignored(double, double) const requires(Missing != 0) { return false; }
  double factor(double, const energy_split::other_body&) const requires(Missing != 1) {
    return 1.0;
  }
  double e_ef(double, double, double) const requires(Missing != 2) { return 1.0; }
};

template <int Missing> struct partial_packer {
  explicit partial_packer(const packing::params&) {}
  void place(const Eigen::Vector3d&, double, const Eigen::Vector3d&, std::span<const double>,
             random::stream&, std::span<Eigen::Vector3d>) const requires(Missing != 0) {}
};

template <int Missing> struct partial_balance {
  partial_balance() requires(Missing != 1) = default;
  explicit partial_balance(int) {}
  mass_balance::entry settle(const mass_balance::breakage&, std::vector<double>&,
                             mass_balance::bank&) const requires(Missing != 0) {
    return {};
  }
};

template <int Missing> struct partial_rule {
  families::rule id() const requires(Missing != 0) { return families::rule::batch; }
  template <class P>
  families::family_set generate(double t10, const P& passing, const families::params& p,
                                std::size_t n, random::stream& rng) const requires(Missing != 1) {
    return families::batch_rule{}.generate(t10, passing, p, n, rng);
  }
};

template <int Missing> struct partial_selection {
  families::selection id() const requires(Missing != 0) { return families::selection::nearest; }
  double index(double, double, random::stream&) const requires(Missing != 1) { return 0.0; }
};

} // namespace

// Conforming models.
static_assert(fracture_energy::FractureEnergyModel<fracture_energy::lognormal>);
static_assert(fracture_energy::FractureEnergyModel<fracture_energy::vogel_peukert>);
static_assert(fracture_energy::FractureEnergyModel<partial_fracture_energy<-1>>);
static_assert(damage::DamageModel<damage::tavares> && damage::DamageModel<partial_damage<-1>>);
static_assert(t10::T10Model<t10::tavares, fracture_energy::at_size>);
static_assert(t10::T10Model<t10::tavares, fracture_energy::shifted_exponential>);
static_assert(t10::T10Model<partial_t10<-1>, fracture_energy::at_size>);
static_assert(appearance::AppearanceModel<appearance::incomplete_beta>);
static_assert(appearance::AppearanceModel<appearance::gaudin_schuhmann>);
static_assert(appearance::AppearanceModel<partial_appearance<-1>>);
static_assert(energy_split::EnergySplit<energy_split::thesis>);
static_assert(energy_split::EnergySplit<partial_split<-1>>);
static_assert(packing::Packer<packing::overlap> && packing::Packer<partial_packer<-1>>);
static_assert(mass_balance::MassBalance<mass_balance::selectable>);
static_assert(mass_balance::MassBalance<partial_balance<-1>>);
static_assert(families::FamilyRule<families::weighted_rule>);
static_assert(families::FamilyRule<partial_rule<-1>>);
static_assert(families::SelectionPolicy<families::stochastic_rounding>);
static_assert(families::SelectionPolicy<partial_selection<-1>>);

// Deficient models: each missing piece is noticed.
static_assert(!fracture_energy::FractureEnergyModel<partial_fracture_energy<0>>);
static_assert(!fracture_energy::FractureEnergyModel<partial_fracture_energy<1>>);
static_assert(!fracture_energy::FractureEnergyModel<partial_fracture_energy<2>>);
static_assert(!fracture_energy::FractureEnergyModel<partial_fracture_energy<3>>);
static_assert(!fracture_energy::FractureEnergyModel<partial_fracture_energy<4>>);
static_assert(!fracture_energy::FractureEnergyModel<partial_fracture_energy<5>>);
static_assert(!fracture_energy::FractureEnergyModel<damage::tavares>);
static_assert(!damage::DamageModel<partial_damage<0>>);
static_assert(!t10::T10Model<partial_t10<0>, fracture_energy::at_size>);
static_assert(!t10::T10Model<partial_t10<1>, fracture_energy::at_size>);
// A t10 model written for the lognormal distribution does not take Vogel–Peukert's.
static_assert(!t10::T10Model<partial_t10<-1>, fracture_energy::shifted_exponential>);
static_assert(!appearance::AppearanceModel<partial_appearance<0>>);
static_assert(!appearance::AppearanceModel<partial_appearance<1>>);
static_assert(!energy_split::EnergySplit<partial_split<0>>);
static_assert(!energy_split::EnergySplit<partial_split<1>>);
static_assert(!energy_split::EnergySplit<partial_split<2>>);
static_assert(!packing::Packer<partial_packer<0>>);
static_assert(!mass_balance::MassBalance<partial_balance<0>>);
static_assert(!mass_balance::MassBalance<partial_balance<1>>);
static_assert(!families::FamilyRule<partial_rule<0>>);
static_assert(!families::FamilyRule<partial_rule<1>>);
static_assert(!families::SelectionPolicy<partial_selection<0>>);
static_assert(!families::SelectionPolicy<partial_selection<1>>);

// Configs: the default, a derived one with the alternative models, and wrong ones.
struct alternative_config : default_config {
  using fracture_energy_model = fracture_energy::vogel_peukert;
  using appearance_model = appearance::gaudin_schuhmann;
};
struct miner_config : default_config {
  using damage_model = damage::miner;
};
struct uniform_packer_config : default_config {
  using packer_model = packing::uniform;
};
struct shi_kojovic_config : alternative_config {
  using t10_model = t10::shi_kojovic;
};
struct shi_kojovic_on_lognormal : default_config {
  using t10_model = t10::shi_kojovic;
};
struct typed_policies_config : default_config {
  using family_rule_model = families::weighted_rule;
  using family_selection_model = families::stochastic_rounding;
};
struct t10_for_lognormal_only : alternative_config {
  using t10_model = partial_t10<-1>;
};
struct damage_as_appearance : default_config {
  using appearance_model = damage::tavares;
};
static_assert(BreakageConfig<default_config> && BreakageConfig<selectable_config>);
static_assert(BreakageConfig<alternative_config> && BreakageConfig<typed_policies_config>);
static_assert(BreakageConfig<shi_kojovic_config> && BreakageConfig<miner_config>);
static_assert(damage::DamageModel<damage::miner>);
static_assert(BreakageConfig<uniform_packer_config> && packing::Packer<packing::uniform>);
static_assert(!BreakageConfig<shi_kojovic_on_lognormal>); // Shi–Kojovic needs Vogel–Peukert's Ef
static_assert(!BreakageConfig<t10_for_lognormal_only>);
static_assert(!BreakageConfig<damage_as_appearance>);
static_assert(!BreakageConfig<int>);
// The material of a config holds its models' parameters.
static_assert(std::same_as<decltype(basic_material<alternative_config>::fracture_energy),
                           fracture_energy::vogel_peukert_params>);
static_assert(std::same_as<decltype(basic_material<alternative_config>::appearance),
                           appearance::gaudin_schuhmann_params>);
static_assert(std::same_as<material, basic_material<default_config>>);
static_assert(std::same_as<material, basic_material<typed_policies_config>>);
static_assert(std::same_as<material, basic_material<selectable_config>>);

TEST_CASE("Vogel–Peukert: W_min, E50, cdf, quantile, E50b and t10 against mpmath") {
  const fracture_energy::vogel_peukert model(
      {.f_mat = reference::vp_f_mat, .x_w_min = reference::vp_x_w_min});
  const t10::tavares t10_model({.A = reference::vp_A, .b_prime = reference::vp_b_prime});
  const t10::shi_kojovic shi_kojovic({.M = reference::vp_A});
  for (const auto& c : reference::vogel_peukert) {
    CAPTURE(c.d);
    const auto dist = model.at(c.d);
    CHECK(close(dist.e_min, c.e_min));
    CHECK(close(dist.e50(), c.e50));
    for (const auto& r : c.rows) {
      CAPTURE(r.e);
      CHECK(close(dist.cdf(r.e), r.cdf));
      CHECK(close(dist.quantile(r.p), r.quantile));
      CHECK(close(t10::e50b(r.e, dist), r.e50b, 1e-12));
      CHECK(close(t10_model.t10(r.e, dist), r.t10, 1e-12));
      CHECK(close(model.breakage_probability(r.e, c.d), r.cdf));
      CHECK(close(shi_kojovic.t10(r.e, dist), r.t10_shi_kojovic, 1e-12));
    }
    CHECK(dist.cdf(0.5 * c.e_min) == 0.0);
    CHECK(shi_kojovic.t10(0.5 * c.e_min, dist) == 0.0);
  }
  CHECK_THROWS_WITH_AS(t10::shi_kojovic({.M = 0.0}), doctest::Contains("t10.M"), invalid_parameter);
}

TEST_CASE("Vogel–Peukert: samples follow F (Kolmogorov–Smirnov at 1 %), bad parameters named") {
  const fracture_energy::vogel_peukert model({.f_mat = 2.0, .x_w_min = 0.05});
  const auto dist = model.at(0.01);
  constexpr std::size_t n = 4000;
  random::stream rng(17, 1, 0);
  std::vector<double> f(n);
  for (auto& x : f)
    x = dist.cdf(dist.sample(rng.uniform()));
  std::sort(f.begin(), f.end());
  double d_n = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    d_n = std::max({d_n, double(i + 1) / n - f[i], f[i] - double(i) / n});
  CHECK(std::sqrt(double(n)) * d_n < reference::ks_sqrt_n_critical_01);

  CHECK_THROWS_WITH_AS(fracture_energy::vogel_peukert({.f_mat = 0.0, .x_w_min = 0.05}),
                       doctest::Contains("fracture_energy.f_mat"), invalid_parameter);
  CHECK_THROWS_WITH_AS(fracture_energy::vogel_peukert({.f_mat = 1.0, .x_w_min = -1.0}),
                       doctest::Contains("fracture_energy.x_w_min"), invalid_parameter);
  CHECK_THROWS_AS((void)model.at(0.0), invalid_parameter);
}

TEST_CASE("Gaudin–Schuhmann: exponent and P(x) against mpmath, t10 = P(1/10)") {
  for (const auto& c : reference::gaudin_schuhmann) {
    CAPTURE(c.top_size);
    CAPTURE(c.t10);
    const appearance::gaudin_schuhmann model({.top_size = c.top_size});
    CHECK(close(model.exponent(c.t10), c.exponent));
    const auto curve = model.passing(c.t10);
    for (std::size_t k = 0; k < 5; ++k)
      CHECK(close(curve(reference::gs_x[k]), c.passing[k]));
    CHECK(curve(1.0) == 100.0);
    CHECK(curve(0.0) == 0.0);
  }
  CHECK_THROWS_WITH_AS(appearance::gaudin_schuhmann({.top_size = 0.1}),
                       doctest::Contains("appearance.top_size"), invalid_parameter);
  CHECK_THROWS_AS((void)appearance::gaudin_schuhmann().passing(0.0), invalid_parameter);
}

TEST_CASE("family rule and selection policies: the typed ones draw what the selectable ones do") {
  const appearance::incomplete_beta beta;
  const families::params p{};
  for (const auto r : {families::rule::batch, families::rule::weighted}) {
    CAPTURE(families::rule_name(r));
    families::params pr = p;
    pr.rule = r;
    const families::family_table by_enum(beta, 20.0, pr, {.families = 20}, 5);
    const families::family_table by_policy =
        r == families::rule::batch
            ? families::family_table(beta, 20.0, p, {.families = 20}, 5, families::batch_rule{})
            : families::family_table(beta, 20.0, p, {.families = 20}, 5, families::weighted_rule{});
    CHECK(by_policy.parameters().rule == r);
    REQUIRE(by_enum.sets().size() == by_policy.sets().size());
    for (std::size_t k = 0; k < by_enum.sets().size(); ++k) {
      CHECK(by_enum.sets()[k].all_counts() == by_policy.sets()[k].all_counts());
      CHECK(by_enum.sets()[k].weights() == by_policy.sets()[k].weights());
    }
  }
  const families::family_table table(
      beta, 20.0, p, {.families = 10, .select = families::selection::stochastic_rounding}, 5);
  random::stream a(3, 1, 0), b(3, 1, 0);
  for (int i = 0; i < 200; ++i) {
    const double t10 = 1.0 + 0.1 * i;
    const auto x = table.select(t10, a);
    const auto y = table.select(t10, b, families::stochastic_rounding{});
    CHECK(x.set == y.set);
    CHECK(x.family == y.family);
  }

  CHECK(families::selectable_rule::named("weighted").id() == families::rule::weighted);
  CHECK_THROWS_WITH_AS((void)families::selectable_rule::named("tilted"),
                       doctest::Contains("valid: batch, weighted"), invalid_parameter);
  CHECK(families::selectable_selection::named("stochastic").id() ==
        families::selection::stochastic_rounding);
  CHECK(families::selectable_selection::named("nearest").id() == families::selection::nearest);
  CHECK_THROWS_WITH_AS((void)families::selectable_selection::named("linear"),
                       doctest::Contains("valid: nearest, stochastic"), invalid_parameter);
}

TEST_CASE("a typed family rule and selection in the config build the table that options would") {
  using typed_model = breakage_model<test::vector_store, typed_policies_config>;
  using options_model = breakage_model<test::vector_store>;
  const typed_model typed({test::copper_ore()}, {.seed = 2, .family_table = {.families = 10}});
  model_options o{.seed = 2, .family_table = {.families = 10}};
  o.families.rule = families::rule::weighted;
  o.family_table.select = families::selection::stochastic_rounding;
  const options_model by_options({test::copper_ore()}, o);
  CHECK(typed.table(0).parameters().rule == families::rule::weighted);
  CHECK(typed.table(0).grid().select == families::selection::stochastic_rounding);
  REQUIRE(typed.table(0).sets().size() == by_options.table(0).sets().size());
  for (std::size_t k = 0; k < typed.table(0).sets().size(); ++k)
    CHECK(typed.table(0).sets()[k].all_counts() == by_options.table(0).sets()[k].all_counts());
}

TEST_CASE("a user config: Vogel–Peukert and Gaudin–Schuhmann from a material file, run") {
  const auto file = std::filesystem::temp_directory_path() / "dembreak_roles_material.json";
  {
    std::ofstream out(file);
    out << R"({"name": "vp ore",
               "fracture_energy": {"f_mat": 2.0, "x_w_min": 0.05},
               "damage": {"gamma": 5.0},
               "t10": {"A": 67.7, "b_prime": 0.029},
               "appearance": {"top_size": 1.0},
               "elastic": {"youngs_modulus": 7e10, "poisson_ratio": 0.25},
               "density": 2700})";
  }
  const auto m = io::read_material<alternative_config>(file);
  CHECK(m.fracture_energy.f_mat == 2.0);
  CHECK(m.appearance.top_size == 1.0);

  // The sections are read by the models' readers, with the file's errors.
  CHECK_THROWS_WITH_AS(
      (void)io::material_from_string<alternative_config>(
          R"({"name": "x", "fracture_energy": {"e_inf": 1}, "damage": {"gamma": 5},
              "t10": {"A": 50, "b_prime": 0.1}})",
          "bad.json"),
      doctest::Contains("bad.json: unknown key 'fracture_energy.e_inf' (allowed: f_mat, x_w_min)"),
      parse_error);
  CHECK_THROWS_WITH_AS(
      (void)io::material_from_string<alternative_config>(
          R"({"name": "x", "fracture_energy": {"f_mat": -1, "x_w_min": 0}, "damage": {"gamma": 5},
              "t10": {"A": 50, "b_prime": 0.1}})",
          "bad.json"),
      doctest::Contains("fracture_energy.f_mat"), invalid_parameter);

  // 2000 particles of 10 mm, one impact each at 15 J/kg against steel (energy factor 1): each
  // breaks with P_B = F(15 J/kg) and gets the t10 of III.6 with E50b = F⁻¹(F/2).
  using model_type = breakage_model<test::vector_store, alternative_config>;
  // SPEC §7's batches: with the Gaudin–Schuhmann curve the weighted rules (the default, capped,
  // too) meet no class means at t10 ≥ 49 % (docs/families.md).
  model_type model(
      {m},
      {.seed = 6, .families = {.rule = families::rule::batch}, .family_table = {.families = 10}});
  const auto& ref = reference::vogel_peukert[1].rows[1]; // d = 0.01 m, e = 15 J/kg
  REQUIRE(reference::vogel_peukert[1].d == 0.01);
  test::vector_store s;
  constexpr std::size_t n = 2000;
  for (std::size_t i = 0; i < n; ++i)
    model.on_particle_created(s, s.add(0.01, 2700.0), i + 1);
  for (std::size_t i = 0; i < n; ++i)
    model.on_contact_end(s, {.first = contact_body<std::size_t>::particle(i),
                             .second = contact_body<std::size_t>::geometry(236e9),
                             .e_norm = ref.e * s.particles[i].mass});
  const std::size_t broken = model.apply_pending(s);
  CHECK(std::abs(double(broken) / n - ref.cdf) <= 3.5 * std::sqrt(ref.cdf * (1 - ref.cdf) / n));
  REQUIRE(model.log().breakages.size() == broken);
  for (const auto& b : model.log().breakages)
    CHECK(close(b.t10, ref.t10, 1e-12));
  CHECK(model.table(0).sets().size() == 67); // t10 grid 1..⌊A⌋
  const auto t = model.ledger().totals();
  CHECK(std::abs(t.parent - t.fragments - t.banked - t.lost) <= 1e-12 * t.parent);
  std::filesystem::remove(file);
}

TEST_CASE("Miner's damage: the capacity left is Ef·m_p less the events' energies; breaks at 0") {
  // Three impacts of 0.4, 0.5 and 0.15 times the initial Ef·m_p: after the first two the capacity
  // left is 0.1 Ef·m_p (Ef·m_p − ΣE), whatever III.5 would give; the third breaks it.
  const auto m = io::material_from_string<miner_config>(
      R"({"name": "ore", "fracture_energy": {"e_inf": 60, "d0": 0.4, "phi": 0.45,
          "sigma_inf": 0.8}, "damage": {}, "t10": {"A": 67.7, "b_prime": 0.029},
          "elastic": {"youngs_modulus": 7e10, "poisson_ratio": 0.25}})",
      "miner.json");
  CHECK_THROWS_WITH_AS((void)io::material_from_string<miner_config>(
                           R"({"name": "x", "fracture_energy": {"e_inf": 60, "d0": 0.4,
                               "phi": 0.45, "sigma_inf": 0.8}, "damage": {"gamma": 5},
                               "t10": {"A": 67.7, "b_prime": 0.029}})",
                           "miner.json"),
                       doctest::Contains("unknown key 'damage.gamma'"), parse_error);
  breakage_model<test::vector_store, miner_config> model({m}, {.seed = 9});
  test::vector_store s;
  const auto id = s.add(0.02, 2700.0);
  model.on_particle_created(s, id, 1);
  const double c0 = s.particles[id].state.fracture_energy * s.particles[id].mass;
  for (const double share : {0.4, 0.5}) {
    model.on_contact_end(s, {.first = contact_body<std::size_t>::particle(id),
                             .second = contact_body<std::size_t>::geometry(236e9),
                             .e_norm = share * c0});
    CHECK(model.pending() == 0u);
  }
  const double left = s.particles[id].state.fracture_energy * s.particles[id].mass;
  CHECK(left == doctest::Approx(0.1 * c0).epsilon(1e-12));
  model.on_contact_end(s, {.first = contact_body<std::size_t>::particle(id),
                           .second = contact_body<std::size_t>::geometry(236e9),
                           .e_norm = 0.15 * c0});
  CHECK(model.pending() == 1u);
}

TEST_CASE("the uniform packer in a config: fragments inside the parent, mass kept, ledger") {
  // A 20 mm copper-ore particle hit at 20 times its Ef·m_p against steel along z breaks; the
  // config's packer (packing::uniform) places its fragments, so the largest two do not both lie
  // in the plane z = z_p that packing::overlap would put them in.
  breakage_model<test::vector_store, uniform_packer_config> model({test::copper_ore()},
                                                                  {.seed = 3});
  test::vector_store s;
  const auto id = s.add(0.02, 2700.0);
  s.particles[id].position = {0.1, -0.2, 0.3};
  model.on_particle_created(s, id, 1);
  const auto& p = s.particles[id];
  const double parent_mass = p.mass;
  model.on_contact_end(s, {.first = contact_body<std::size_t>::particle(id),
                           .second = contact_body<std::size_t>::geometry(236e9),
                           .e_norm = 20.0 * p.state.fracture_energy * p.mass,
                           .normal = {0, 0, 1}});
  REQUIRE(model.apply_pending(s) == 1);
  REQUIRE(s.particles.size() > 3);
  double mass = 0.0;
  double dz = 0.0;
  for (std::size_t j = 1; j < s.particles.size(); ++j) {
    const auto& f = s.particles[j];
    const auto& parent = s.particles[f.parent];
    REQUIRE(f.parent == id);
    const double bound = std::max(0.0, 0.5 * (parent.diameter - f.diameter));
    CHECK((f.position - parent.position).norm() <= bound * (1 + 1e-12) + 1e-15);
    mass += f.mass;
    if (j <= 2)
      dz = std::max(dz, std::abs(f.position.z() - parent.position.z()));
  }
  CHECK(dz > 1e-9);
  const auto t = model.ledger().totals();
  CHECK(close(t.parent, parent_mass, 1e-12));
  CHECK(close(t.fragments, mass, 1e-12));
  CHECK(std::abs(t.parent - t.fragments - t.banked - t.lost) <= 1e-12 * t.parent);
}

TEST_CASE("a user config with the Shi–Kojovic t10: its section read, its t10 in the log") {
  const auto m = io::material_from_string<shi_kojovic_config>(
      R"({"name": "vp ore", "fracture_energy": {"f_mat": 2.0, "x_w_min": 0.05},
          "damage": {"gamma": 5.0}, "t10": {"M": 67.7},
          "elastic": {"youngs_modulus": 7e10, "poisson_ratio": 0.25}})",
      "shi_kojovic.json");
  CHECK(m.t10.M == 67.7);
  CHECK(m.appearance.top_size == 1.0); // the optional section, absent
  CHECK_THROWS_WITH_AS((void)io::material_from_string<shi_kojovic_config>(
                           R"({"name": "x", "fracture_energy": {"f_mat": 2.0, "x_w_min": 0.05},
                               "damage": {"gamma": 5.0}, "t10": {"A": 67.7}})",
                           "shi_kojovic.json"),
                       doctest::Contains("unknown key 't10.A' (allowed: M)"), parse_error);

  breakage_model<test::vector_store, shi_kojovic_config> model(
      {m}, {.seed = 7,
            .families = {.rule = families::rule::batch}, // as above
            .family_table = {.families = 10}});
  const auto& ref = reference::vogel_peukert[1].rows[2]; // d = 0.01 m, e = E50
  test::vector_store s;
  for (std::size_t i = 0; i < 200; ++i) {
    model.on_particle_created(s, s.add(0.01, 2700.0), i + 1);
    model.on_contact_end(s, {.first = contact_body<std::size_t>::particle(i),
                             .second = contact_body<std::size_t>::geometry(236e9),
                             .e_norm = ref.e * s.particles[i].mass});
  }
  const std::size_t broken = model.apply_pending(s);
  CHECK(broken > 60); // P_B = 1/2: 100 expected, 60 is 5.7 binomial sd below
  for (const auto& b : model.log().breakages)
    CHECK(close(b.t10, ref.t10_shi_kojovic, 1e-12));
}
