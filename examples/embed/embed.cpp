// The smallest honest host of dembreak: a std::vector of particles, no DEM. N equal particles are
// hit K times against steel by analytic impacts of a fixed specific energy (E·m_p, the drop test
// of Fig. IV.5), printing {"impact": k, "broken": cumulative, "total": N}; then the survivors,
// two by two, are squeezed between steel plates until one of each pair breaks by compression
// (SPEC §10) and unloads the other, printing {"squeezed": pairs, "broken": n, "steps": steps}.
//   embed --material F --size D --specific-energy E --particles N --impacts K --seed S
#include <dembreak/breakage_model.hpp>
#include <dembreak/io/json.hpp>

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <span>
#include <vector>

// 1. The host's particles. Ids are indices and stay valid: a removed particle is only flagged.
using vec = Eigen::Vector3d;
struct particle {
  vec position{0, 0, 0}, velocity{0, 0, 0}, angular_velocity{0, 0, 0};
  double diameter = 0, mass = 0;
  bool alive = true;
  dembreak::particle_state state{}; // the library's per-particle state
};
using store = std::vector<particle>;
using body = dembreak::contact_body<std::size_t>;

// 2. The adapter: one traits specialisation (SPEC §11).
template <> struct dembreak::particle_store_traits<store> {
  using id_type = std::size_t;
  static double diameter(const store& s, id_type i) { return s[i].diameter; }
  static double mass(const store& s, id_type i) { return s[i].mass; }
  static vec position(const store& s, id_type i) { return s[i].position; }
  static vec velocity(const store& s, id_type i) { return s[i].velocity; }
  static vec angular_velocity(const store& s, id_type i) { return s[i].angular_velocity; }
  static std::size_t material(const store&, id_type) { return 0; } // one material here
  static particle_state& state(store& s, id_type i) { return s[i].state; }
};

// 3. The host's closer, for the squeezes: ends the open contacts of the particles the model names
// (it runs the cascade); a broken particle's partner is unloaded, its plate contact ends too.
struct squeeze_closer {
  std::vector<std::size_t>& partner; // partner.size(): none
  body steel;
  std::size_t loaded; // pairs
  bool close(std::span<const std::size_t> ids, dembreak::contact_sink<std::size_t> sink) {
    for (const auto id : ids) {
      sink({.first = body::particle(id), .second = steel});
      if (const auto p = partner[id]; p != partner.size()) {
        sink({.first = body::particle(id), .second = body::particle(p)});
        sink({.first = body::particle(p), .second = steel});
        partner[p] = partner[id] = partner.size(), --loaded;
      }
    }
    return !ids.empty();
  }
};

int main(int argc, char** argv) {
  CLI::App app("embed: impacts of equal particles against steel, then squeezes in pairs");
  std::string material_file;
  double size = 0, energy = 0;
  std::size_t n = 0, impacts = 0;
  std::uint64_t seed = 0;
  app.add_option("--material", material_file, "material file (JSON)")->required();
  app.add_option("--size", size, "diameter (m)")->required()->check(CLI::PositiveNumber);
  app.add_option("--specific-energy", energy, "J/kg")->required()->check(CLI::PositiveNumber);
  app.add_option("--particles", n, "N")->required()->check(CLI::Range(1, 10000000));
  app.add_option("--impacts", impacts, "K")->required()->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "seed")->required()->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    const auto m = dembreak::io::read_material(material_file);
    if (!m.density || !m.elastic)
      throw dembreak::parse_error(material_file + ": 'density' and 'elastic' are needed here");
    // 4. The model: one material, defaults otherwise (fines bank, 100 families per t10).
    dembreak::breakage_model<store> model({m}, {.seed = seed});
    const double mass = *m.density * std::numbers::pi / 6.0 * size * size * size;
    store s(n, {.diameter = size, .mass = mass});
    for (std::size_t i = 0; i < n; ++i)
      model.on_particle_created(s, i, i + 1); // assigns Ef; uid i + 1 (0 means none)
    const auto steel = body::geometry(model.options().energy_split.k_steel);
    // 5. After each round the model's plan: parents out (fragments leave the test here).
    std::size_t broken = 0;
    const auto apply = [&](const dembreak::breakage_plan<std::size_t>& plan) {
      for (const auto id : plan.removals)
        s[id].alive = false;
      broken += plan.removals.size();
    };
    for (std::size_t k = 1; k <= impacts; ++k) {
      for (std::size_t i = 0; i < n; ++i) // each survivor hits steel: E·m_p dissipated
        if (s[i].alive) {
          const dembreak::contact_event<std::size_t> hit{
              .first = body::particle(i), .second = steel, .e_norm = energy * s[i].mass};
          model.on_contact_begin(s, hit);
          model.on_contact_end(s, hit); // breakage test or damage
        }
      apply(model.break_pending(s)); // no contact is open now
      std::printf("{\"impact\": %zu, \"broken\": %zu, \"total\": %zu}\n", k, broken, n);
    }
    // 6. Squeezes: survivors paired (a, b) between plates, the a–b overlap growing by dδ a step.
    std::vector<std::size_t> partner(n, n), firsts;
    for (std::size_t i = 0, a = n; i < n; ++i)
      if (s[i].alive && a == n) {
        a = i;
      } else if (s[i].alive) {
        partner[a] = i, partner[i] = a, firsts.push_back(a);
        model.on_contact_begin(s, {.first = body::particle(a), .second = steel});
        model.on_contact_begin(s, {.first = body::particle(a), .second = body::particle(i)});
        model.on_contact_begin(s, {.first = body::particle(i), .second = steel});
        a = n;
      }
    // Hertz (SPEC §13), F = 4/3 E* √R* δ^(3/2), through the column: a–b (E* = k/2, R* = r/2) and
    // each plate (E* = e_w, R* = r) carry one F, so a plate's overlap is c δ_ab.
    const double k = m.elastic->stiffness(), r = 0.5 * size, dd = 1e-4 * size;
    const double e = 0.5 * k, e_w = 1.0 / (1.0 / k + 1.0 / steel.stiffness);
    const double c = std::pow(e * std::sqrt(0.5) / e_w, 2.0 / 3.0);
    const double share = model.compression_share(s, 0, body::particle(1)); // δ_i/δ (SPEC §10)
    squeeze_closer closer{partner, steel, firsts.size()};
    const std::size_t before = broken;
    std::size_t steps = 0;
    for (double d = dd; closer.loaded > 0 && steps < 100000; d += dd, ++steps) {
      const double f = 4.0 / 3.0 * e * std::sqrt(0.5 * r) * std::pow(d, 1.5);
      const double work =
          dembreak::compression::work(f, c * dd) + dembreak::compression::work(f, share * dd);
      for (const auto a : firsts)
        if (partner[a] != n) // plate share 1, pair share δ_i/δ
          for (const auto id : {a, partner[a]})
            model.on_compression(s, id, work);
      apply(model.break_pending(s, closer));
    }
    std::printf("{\"squeezed\": %zu, \"broken\": %zu, \"steps\": %zu}\n", firsts.size(),
                broken - before, steps);
    const auto t = model.ledger().totals();
    std::fprintf(stderr, "mass: parents %.6g kg = fragments %.6g + fines %.6g + lost %.3g\n",
                 t.parent, t.fragments, t.banked, t.lost);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "embed: %s\n", e.what());
    return 2;
  }
}
