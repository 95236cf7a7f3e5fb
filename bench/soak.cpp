// Memory soak of breakage_model (issue 22, item 5): `--events` breakages through the host
// protocol with the resident set sampled every `--sample` events. The store holds `--held`
// parents in reused slots; each event damages one parent (a contact below its capacity), breaks
// it (a contact above it, apply_pending), removes its fragments again (on_particle_removed) and
// creates a new parent in a free slot, so the particle count stays bounded. With the event log
// taken at each sample (or off), what the program holds is bounded: the resident set must be
// flat after warm-up. Run: build/bench/bench_soak (bench/README.md, "Memory soak").
#include <dembreak/breakage_model.hpp>

#include <CLI/CLI.hpp>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "reference_materials.hpp" // tests/: the copper ore of Table IV.5
#include "vector_store.hpp"        // tests/: a std::vector host

namespace soak {

using dembreak::test::particle;

/// The tests' std::vector host (its traits' accessors) with freed slots reused: ids stay stable
/// while a particle lives, and the vector stops growing.
struct slot_store : dembreak::test::vector_store {
  std::vector<std::size_t> free; // slots to reuse, last freed first
  std::size_t live = 0;

  std::size_t take(const particle& p) {
    ++live;
    if (free.empty()) {
      particles.push_back(p);
      return particles.size() - 1;
    }
    const std::size_t k = free.back();
    free.pop_back();
    particles[k] = p;
    return k;
  }
  void release(std::size_t k) {
    --live;
    particles[k].alive = false;
    free.push_back(k);
  }
};

} // namespace soak

template <>
struct dembreak::particle_store_traits<soak::slot_store>
    : dembreak::particle_store_traits<dembreak::test::vector_store> {
  using store = soak::slot_store;
  static void remove(store& s, id_type i) { s.release(i); }
  static id_type insert(store& s, const planned_fragment<id_type>& f) {
    return s.take({f.position, f.velocity, f.angular_velocity, f.diameter, f.mass, f.material,
                   f.state, true, f.parent});
  }
};

namespace {

using namespace dembreak;
using model_type = breakage_model<soak::slot_store>;
using event = contact_event<std::size_t>;

/// Resident set (bytes) from /proc/self/statm (its second field, in pages).
std::size_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t size = 0, resident = 0;
  if (!(statm >> size >> resident))
    throw std::runtime_error("bench_soak: cannot read /proc/self/statm");
  return resident * std::size_t(sysconf(_SC_PAGESIZE));
}

event against_steel(std::size_t id, double e_norm) {
  return {.first = contact_body<std::size_t>::particle(id),
          .second = contact_body<std::size_t>::geometry(236e9),
          .e_norm = e_norm};
}

/// A parent of 20.6 or 10 mm (alternating), at rest at the origin.
soak::particle parent(std::uint64_t uid, double density) {
  soak::particle p;
  p.diameter = uid % 2 ? 20.6e-3 : 10e-3;
  p.mass = density * std::numbers::pi / 6.0 * p.diameter * p.diameter * p.diameter;
  return p;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_soak: breakage_model's resident memory over many breakage events"};
  std::uint64_t events = 1'000'000, sample = 100'000, seed = 1;
  std::size_t held = 1000;
  std::string log_mode = "take";
  app.add_option("--events", events, "breakage events")->check(CLI::Range(1.0, 1e12));
  app.add_option("--sample", sample, "events between samples")->check(CLI::Range(1.0, 1e12));
  app.add_option("--held", held, "parents held in the store")->check(CLI::Range(1.0, 1e8));
  app.add_option("--seed", seed, "the model's seed");
  app.add_option("--log", log_mode,
                 "the event log: take (moved out at each sample), keep (held), off")
      ->check(CLI::IsMember({"take", "keep", "off"}));
  CLI11_PARSE(app, argc, argv);

  const auto material = test::copper_ore();
  model_type model({material}, {.seed = seed, .log_events = log_mode != "off"});
  soak::slot_store store;
  no_open_contacts<std::size_t> closer;
  std::vector<std::size_t> parents; // the slots of the held parents
  std::uint64_t uid = 0;
  const auto create = [&] {
    const std::size_t id = store.take(parent(++uid, *material.density));
    model.on_particle_created(store, id, uid);
    return id;
  };
  for (std::size_t k = 0; k < held; ++k)
    parents.push_back(create());

  // The breaking contacts' energies, in multiples of the capacity (the split passes about 3/4).
  const double multiple[] = {2.0, 4.0, 8.0, 16.0};
  std::uint64_t fragments = 0, damages = 0, breakages = 0, logged = 0;
  std::printf("# events damages fragments held slots log_records rss_bytes\n");
  const auto print = [&](std::uint64_t done) {
    std::printf("%llu %llu %llu %zu %zu %llu %zu\n", (unsigned long long)done,
                (unsigned long long)damages, (unsigned long long)fragments, store.live,
                store.particles.size(), (unsigned long long)logged, resident_bytes());
    std::fflush(stdout);
  };
  print(0);
  std::vector<std::size_t> made; // the slots of one event's fragments
  for (std::uint64_t done = 0; done < events;) {
    const std::size_t slot = std::size_t(done % held);
    const std::size_t id = parents[slot];
    const double mass = store.particles[id].mass;
    const double ef = store.particles[id].state.fracture_energy;
    // A contact at a tenth of the capacity Ef·m_p damages it (the energy split only lowers E_ef).
    model.on_contact_begin(store, against_steel(id, 0.0));
    model.on_contact_end(store, against_steel(id, 0.1 * ef * mass));
    if (!(store.particles[id].state.fracture_energy < ef)) {
      std::fprintf(stderr, "bench_soak: event %llu: no damage\n", (unsigned long long)done);
      return 1;
    }
    ++damages;
    // One at 2 to 16 times the capacity breaks it.
    const double e = multiple[done % 4] * ef * mass;
    model.on_contact_begin(store, against_steel(id, 0.0));
    model.on_contact_end(store, against_steel(id, e));
    if (model.pending() != 1) {
      std::fprintf(stderr, "bench_soak: event %llu: %.3g J did not break a particle of %.3g J\n",
                   (unsigned long long)done, e, ef * mass);
      return 1;
    }
    // The plan applied (as apply_plan does, keeping the fragments' slots), then the fragments
    // leave again and a new parent takes the place of the broken one.
    const auto& plan = model.break_pending(store, closer);
    for (const auto r : plan.removals)
      particle_store_traits<soak::slot_store>::remove(store, r);
    made.clear();
    for (const auto& f : plan.fragments)
      made.push_back(particle_store_traits<soak::slot_store>::insert(store, f));
    for (const auto f : made) {
      model.on_particle_removed(store, f, closer);
      store.release(f);
    }
    fragments += made.size();
    ++breakages;
    ++done;
    parents[slot] = create();
    if (done % sample == 0 || done == events) {
      if (log_mode == "take") {
        const auto log = model.take_log();
        logged += log.breakages.size() + log.damages.size();
      } else if (log_mode == "keep") {
        logged = model.log().breakages.size() + model.log().damages.size();
      }
      print(done);
    }
  }
  const auto& totals = model.ledger().totals();
  std::printf("# breakages %llu ledger_events %llu parent_mass %.17g kg sizeof(particle) %zu "
              "sizeof(breakage_record) %zu sizeof(damage_record) %zu\n",
              (unsigned long long)breakages, (unsigned long long)model.ledger().events(),
              totals.parent, sizeof(soak::particle), sizeof(breakage_record),
              sizeof(damage_record));
  return 0;
}
