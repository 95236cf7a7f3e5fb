// The smallest honest host of dembreak (protocol: concepts.hpp), no DEM. N equal particles hit
// steel K times, each hit dissipating E·m_p (the drop test of Fig. IV.5): {"impact": k, "broken":
// cumulative, "total": N}. Then columns plate–(2j)–(2j + 1)–plate of survivors are squeezed until
// one particle breaks by compression (SPEC §10): {"squeezed": columns, "broken": n, "loaded": 0}.
//   embed --material F --size D --specific-energy E --particles N --impacts K --seed S
#include <dembreak/breakage_model.hpp>
#include <dembreak/io/json.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <span>
#include <vector>

using namespace dembreak;

// The host's particles. Ids are indices and stay valid: a removed particle is only flagged.
struct particle {
  Eigen::Vector3d position{0, 0, 0}, velocity{0, 0, 0}, omega{0, 0, 0};
  double diameter = 0, mass = 0;
  bool alive = true;
  particle_state state{}; // the library's per-particle state
};
using store = std::vector<particle>;
using body = contact_body<std::size_t>;

// The adapter: one traits specialisation (concepts.hpp).
template <> struct dembreak::particle_store_traits<store> {
  using id_type = std::size_t;
  static double diameter(const store& s, id_type i) { return s[i].diameter; }
  static double mass(const store& s, id_type i) { return s[i].mass; }
  static Eigen::Vector3d position(const store& s, id_type i) { return s[i].position; }
  static Eigen::Vector3d velocity(const store& s, id_type i) { return s[i].velocity; }
  static Eigen::Vector3d angular_velocity(const store& s, id_type i) { return s[i].omega; }
  static std::size_t material(const store&, id_type) { return 0; } // one material here
  static particle_state& state(store& s, id_type i) { return s[i].state; }
};

// The closer: ends the open contacts of the particles the model names (the model runs the
// cascade). Column j holds particles 2j and 2j + 1 (i's partner is i ^ 1); when one breaks, the
// column is unloaded and its three contacts end.
struct column_closer {
  body steel;
  std::vector<bool> loaded; // per column
  bool close(std::span<const std::size_t> ids, contact_sink<std::size_t> end) {
    for (const auto i : ids)
      if (loaded[i / 2]) {
        end({.first = body::particle(i), .second = steel});
        end({.first = body::particle(i), .second = body::particle(i ^ 1)}); // its partner
        end({.first = body::particle(i ^ 1), .second = steel});
        loaded[i / 2] = false;
      }
    return !ids.empty();
  }
};

int main(int argc, char** argv) try {
  CLI::App app("embed: impacts of equal particles against steel, then squeezes in pairs");
  std::string file;
  double size = 0, energy = 0;
  std::size_t n = 0, impacts = 0, seed = 0;
  app.add_option("--material", file, "material file (JSON)")->required();
  app.add_option("--size", size, "diameter (m)")->required()->check(CLI::PositiveNumber);
  app.add_option("--specific-energy", energy, "J/kg")->required()->check(CLI::PositiveNumber);
  app.add_option("--particles", n, "N")->required()->check(CLI::Range(1, 10000000));
  app.add_option("--impacts", impacts, "K")->required()->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "seed")->required()->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  const auto m = io::read_material(file);
  if (!m.density || !m.elastic)
    throw parse_error(file + ": 'density' and 'elastic' are needed here");
  breakage_model<store> model({m}, {.seed = seed}); // the defaults otherwise
  store s(n, {.diameter = size, .mass = *m.density * std::numbers::pi / 6 * std::pow(size, 3)});
  for (std::size_t i = 0; i < n; ++i)
    model.on_particle_created(s, i, i + 1); // assigns Ef; uid i + 1 (0 means none)
  const auto steel = body::geometry(model.options().energy_split.k_steel);
  column_closer closer{.steel = steel, .loaded = std::vector<bool>(n / 2)};
  std::size_t broken = 0;
  const auto apply = [&](const breakage_plan<std::size_t>& plan) { // parents out, fragments in
    for (const auto id : plan.removals)
      s[id].alive = false, ++broken;
    for (const auto& f : plan.fragments) // kept, but out of the test (alive = false)
      s.push_back({f.position, f.velocity, f.angular_velocity, f.diameter, f.mass, false, f.state});
  };
  for (std::size_t k = 1; k <= impacts; ++k) {
    for (std::size_t i = 0; i < n; ++i)
      if (s[i].alive) {
        const contact_event<std::size_t> hit{
            .first = body::particle(i), .second = steel, .e_norm = energy * s[i].mass};
        model.on_contact_begin(s, hit);
        model.on_contact_end(s, hit); // energy split, breakage test or damage (SPEC §3–4)
      }
    apply(model.break_pending(s)); // no contact is open here
    std::printf("{\"impact\": %zu, \"broken\": %zu, \"total\": %zu}\n", k, broken, n);
  }
  broken = 0; // columns plate–(2j)–(2j + 1)–plate of survivors
  for (std::size_t a = 0; a + 1 < n; a += 2)
    if (s[a].alive && s[a + 1].alive) {
      closer.loaded[a / 2] = true;
      model.on_contact_begin(s, {.first = body::particle(a), .second = steel});
      model.on_contact_begin(s, {.first = body::particle(a), .second = body::particle(a + 1)});
      model.on_contact_begin(s, {.first = body::particle(a + 1), .second = steel});
    }
  const auto loaded = [&] { return std::ranges::count(closer.loaded, true); };
  const auto squeezed = loaded();
  // Each contact a linear spring k_n (N/m; any law will do): as the plates close by 3 dδ a step,
  // each overlap grows by dδ under the same force.
  const double k_n = m.elastic->stiffness() * size, dd = 1e-4 * size;
  for (double d = dd; loaded() > 0 && d < size; d += dd) {
    for (std::size_t i = 0; i < n / 2 * 2; ++i)
      if (closer.loaded[i / 2]) { // work: Σ over i's contacts of F_n·share·Δδ (SPEC §10)
        const double share = model.compression_share(s, i, steel) +
                             model.compression_share(s, i, body::particle(i ^ 1));
        model.on_compression(s, i, compression::work(k_n * d, share * dd));
      }
    apply(model.break_pending(s, closer));
  }
  std::printf("{\"squeezed\": %td, \"broken\": %zu, \"loaded\": %td}\n", squeezed, broken,
              loaded());
} catch (const std::exception& e) {
  std::fprintf(stderr, "embed: %s\n", e.what());
  return 2;
}
