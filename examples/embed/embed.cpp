// The smallest honest host of dembreak: a std::vector of particles, no DEM. N equal particles are
// hit repeatedly against steel by analytic impacts of a fixed specific energy (E_ef = E·m_p per
// impact, the dissertation's drop test, Fig. IV.5); fragments leave the test. Prints per impact
// {"impact": k, "broken": cumulative broken, "total": N}.
//
//   embed --material F --size D --specific-energy E --particles N --impacts K --seed S
#include <dembreak/breakage_model.hpp>
#include <dembreak/io/json.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <numbers>
#include <vector>

// 1. The host's particles. Ids are indices and stay valid: a removed particle is only flagged.
struct particle {
  Eigen::Vector3d position{0, 0, 0}, velocity{0, 0, 0}, angular_velocity{0, 0, 0};
  double diameter = 0, mass = 0;
  bool alive = true, fragment = false;
  dembreak::particle_state state{}; // the library's per-particle state
};
using store = std::vector<particle>;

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
  static void remove(store& s, id_type i) { s[i].alive = false; }
  static id_type insert(store& s, const fragment& f) {
    s.push_back(
        {f.position, f.velocity, f.angular_velocity, f.diameter, f.mass, true, true, f.state});
    return s.size() - 1;
  }
};

int main(int argc, char** argv) {
  CLI::App app("embed: repeated impacts of equal particles against steel");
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
    if (!m.density)
      throw dembreak::parse_error(material_file + ": 'density' is needed here");
    // 3. The model: one material, defaults otherwise (fines bank, 100 families per t10).
    dembreak::breakage_model<store> model({m}, {.seed = seed});

    store s(particles);
    for (std::size_t i = 0; i < particles; ++i) {
      s[i].diameter = size;
      s[i].mass = *m.density * std::numbers::pi / 6.0 * size * size * size;
      model.on_particle_created(s, i, i + 1); // assigns Ef; uid i + 1 (0 means none)
    }
    std::size_t broken = 0;
    for (std::size_t k = 1; k <= impacts; ++k) {
      // 4. Each survivor hits steel: the contact's whole dissipated energy is E·m_p, normal.
      for (std::size_t i = 0; i < particles; ++i) {
        if (!s[i].alive)
          continue;
        dembreak::contact_event<std::size_t> hit{
            .first = dembreak::contact_body<std::size_t>::particle(i),
            .second =
                dembreak::contact_body<std::size_t>::geometry(model.options().energy_split.k_steel),
            .e_norm = specific_energy * s[i].mass};
        model.on_contact_begin(s, hit);
        model.on_contact_end(s, hit); // breakage test or damage
      }
      // 5. After the "force loop": broken particles become fragments (which leave the test).
      broken += model.apply_pending(s);
      std::printf("{\"impact\": %zu, \"broken\": %zu, \"total\": %zu}\n", k, broken, particles);
    }
    const auto t = model.ledger().totals();
    std::fprintf(stderr, "mass: parents %.6g kg = fragments %.6g + fines %.6g + lost %.3g\n",
                 t.parent, t.fragments, t.banked, t.lost);
  } catch (const std::exception& e) {
    std::cerr << "embed: " << e.what() << "\n";
    return 2;
  }
}
