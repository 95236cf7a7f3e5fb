// The smallest honest host of dembreak: a std::vector of particles, no DEM. First N equal
// particles are hit K times against steel by analytic impacts of a fixed specific energy
// (E_ef = E·m_p, the dissertation's drop test, Fig. IV.5); then the survivors, two by two, are
// squeezed between two steel plates (Hertz contacts plate–a, a–b, b–plate) until one of each
// pair breaks by compression (SPEC §10) and unloads the other. Fragments leave the test. Prints {"impact": k, "broken": cumulative broken, "total": N} per
// impact and {"squeezed": pairs, "broken": broken, "steps": steps} at the end.
//
//   embed --material F --size D --specific-energy E --particles N --impacts K --seed S
#include <dembreak/breakage_model.hpp>
#include <dembreak/io/json.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <vector>

// 1. The host's particles. Ids are indices and stay valid: a removed particle is only flagged.
struct particle {
  Eigen::Vector3d position{0, 0, 0}, velocity{0, 0, 0}, angular_velocity{0, 0, 0};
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
  static Eigen::Vector3d position(const store& s, id_type i) { return s[i].position; }
  static Eigen::Vector3d velocity(const store& s, id_type i) { return s[i].velocity; }
  static Eigen::Vector3d angular_velocity(const store& s, id_type i) {
    return s[i].angular_velocity;
  }
  static std::size_t material(const store&, id_type) { return 0; } // one material here
  static particle_state& state(store& s, id_type i) { return s[i].state; }
};

int main(int argc, char** argv) {
  CLI::App app("embed: impacts of equal particles against steel, then squeezes in pairs");
  std::string material_file;
  double size = 0, specific_energy = 0;
  std::size_t particles = 0, impacts = 0;
  std::uint64_t seed = 0;
  app.add_option("--material", material_file, "material file (JSON)")->required();
  app.add_option("--size", size, "particle diameter (m)")->required()->check(CLI::PositiveNumber);
  app.add_option("--specific-energy", specific_energy, "energy per impact (J/kg)")
      ->required()
      ->check(CLI::PositiveNumber);
  app.add_option("--particles", particles, "N")->required()->check(CLI::Range(1, 10000000));
  app.add_option("--impacts", impacts, "K")->required()->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "seed")->required()->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    const auto m = dembreak::io::read_material(material_file);
    if (!m.density || !m.elastic)
      throw dembreak::parse_error(material_file + ": 'density' and 'elastic' are needed here");
    // 3. The model: one material, defaults otherwise (fines bank, 100 families per t10).
    dembreak::breakage_model<store> model({m}, {.seed = seed});
    store s(particles);
    for (std::size_t i = 0; i < particles; ++i) {
      s[i].diameter = size;
      s[i].mass = *m.density * std::numbers::pi / 6.0 * size * size * size;
      model.on_particle_created(s, i, i + 1); // assigns Ef; uid i + 1 (0 means none)
    }
    const auto steel = body::geometry(model.options().energy_split.k_steel);
    // 4. After each round the model's plan: parents out (fragments leave the test here).
    std::size_t broken = 0;
    const auto apply = [&](const dembreak::breakage_plan<std::size_t>& plan) {
      for (const auto id : plan.removals)
        s[id].alive = false;
      broken += plan.removals.size();
    };
    for (std::size_t k = 1; k <= impacts; ++k) {
      for (std::size_t i = 0; i < particles; ++i) // each survivor hits steel: E·m_p dissipated
        if (s[i].alive) {
          const dembreak::contact_event<std::size_t> hit{
              .first = body::particle(i), .second = steel, .e_norm = specific_energy * s[i].mass};
          model.on_contact_begin(s, hit);
          model.on_contact_end(s, hit); // breakage test or damage
        }
      apply(model.break_pending(s)); // no contact is open now
      std::printf("{\"impact\": %zu, \"broken\": %zu, \"total\": %zu}\n", k, broken, particles);
    }
    // 5. Squeezes: pairs (a, b) of survivors between plates, the a–b overlap growing by dδ a
    // step; Hertz (SPEC §13): one force F through the column, the plate overlaps follow from it.
    const double k_p = m.elastic->stiffness(), r = 0.5 * size, dd = 1e-4 * size;
    const double e_pp = 0.5 * k_p, e_pw = 1.0 / (1.0 / k_p + 1.0 / steel.stiffness);
    const auto force = [&](double d_pp) {
      return 4.0 / 3.0 * e_pp * std::sqrt(0.5 * r) * std::pow(d_pp, 1.5);
    };
    const auto plate_overlap = [&](double f) {
      return std::pow(0.75 * f / (e_pw * std::sqrt(r)), 2.0 / 3.0);
    };
    std::vector<std::size_t> partner(particles, particles), firsts; // particles: none
    for (std::size_t i = 0, a = particles; i < particles; ++i) {
      if (!s[i].alive)
        continue;
      if (a == particles) {
        a = i;
        continue;
      }
      partner[a] = i, partner[i] = a, firsts.push_back(a);
      for (const auto& [x, y] : {std::pair(body::particle(a), steel),
                                 {body::particle(a), body::particle(i)},
                                 {body::particle(i), steel}})
        model.on_contact_begin(s, {.first = x, .second = y});
      a = particles;
    }
    // The host's closer: ends the open contacts of the particles it is given (the model runs the
    // cascade); the partner of a broken particle is unloaded: its plate contact ends too.
    struct squeeze_closer {
      std::vector<std::size_t>& partner;
      body steel;
      bool close(std::span<const std::size_t> ids, dembreak::contact_sink<std::size_t> sink) {
        for (const auto id : ids) {
          sink({.first = body::particle(id), .second = steel});
          if (const auto p = partner[id]; p != partner.size()) {
            sink({.first = body::particle(id), .second = body::particle(p)});
            sink({.first = body::particle(p), .second = steel});
            partner[p] = partner[id] = partner.size();
          }
        }
        return !ids.empty();
      }
    } closer{partner, steel};
    const double share = model.compression_share(s, 0, body::particle(1)); // δ_i/δ (SPEC §10)
    const std::size_t before = broken;
    const auto loaded = [&] {
      return std::any_of(firsts.begin(), firsts.end(),
                         [&](auto a) { return partner[a] != particles; });
    };
    std::size_t steps = 0;
    for (double d_pp = dd; loaded() && steps < 100000; d_pp += dd, ++steps) {
      const double f = force(d_pp), plate = plate_overlap(f) - plate_overlap(force(d_pp - dd));
      for (const auto a : firsts)
        if (partner[a] != particles) // plate share 1, pair share δ_i/δ
          for (const auto id : {a, partner[a]})
            model.on_compression(s, id,
                                 dembreak::compression::work(f, plate) +
                                     dembreak::compression::work(f, share * dd));
      apply(model.break_pending(s, closer));
    }
    std::printf("{\"squeezed\": %zu, \"broken\": %zu, \"steps\": %zu}\n", firsts.size(),
                broken - before, steps);
    const auto t = model.ledger().totals();
    std::fprintf(stderr, "mass: parents %.6g kg = fragments %.6g + fines %.6g + lost %.3g\n",
                 t.parent, t.fragments, t.banked, t.lost);
  } catch (const std::exception& e) {
    std::cerr << "embed: " << e.what() << "\n";
    return 2;
  }
}
