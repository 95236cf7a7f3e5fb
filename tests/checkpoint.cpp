// io/checkpoint.hpp and breakage_model::save_state / load_state: a model restored with a breakage
// queued continues bit-identically; a file of other materials or options, truncated or corrupted
// is refused with a message saying so, and the model is unchanged.
#include <dembreak/breakage_model.hpp>
#include <dembreak/io/checkpoint.hpp>

#include <doctest/doctest.h>

#include <cstring>
#include <sstream>
#include <string>

#include "reference_materials.hpp"
#include "vector_store.hpp"

using namespace dembreak;
using test::copper_ore;
using test::vector_store;
using model_type = breakage_model<vector_store>;

namespace {

const model_options options{.seed = 11, .family_table = {.families = 10}};

std::string state_of(const model_type& m) {
  std::ostringstream out;
  m.save_state(out);
  return out.str();
}

/// 40 particles, each hit once against steel at x = E/(Ef·m) from 0.3 to 1.5: some damaged, some
/// queued for breakage.
void hit_all(model_type& model, vector_store& s) {
  for (std::size_t k = 0; k < 40; ++k) {
    const auto id = s.add(0.01, 2700.0);
    model.on_particle_created(s, id, k + 1);
    const auto& p = s.particles[id];
    const double x = 0.3 + 1.2 * double(k) / 39.0;
    model.on_contact_end(s, {.first = contact_body<std::size_t>::particle(id),
                             .second = contact_body<std::size_t>::geometry(236e9),
                             .e_norm = x * p.mass * p.state.fracture_energy,
                             .normal = {0, 0, 1}});
  }
}

template <class F> std::string error_of(const F& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

} // namespace

TEST_CASE("a model restored with breakages queued breaks them bit-identically") {
  model_type a({copper_ore()}, options);
  vector_store sa;
  hit_all(a, sa);
  a.set_time(0.25);
  REQUIRE(a.pending() > 0);
  REQUIRE(!a.log().damages.empty());
  const auto saved = state_of(a);

  model_type b({copper_ore()}, options);
  vector_store sb = sa; // the host restores its store (the per-particle state) itself
  std::istringstream in(saved);
  b.load_state(in, "a.ckpt");
  CHECK(b.pending() == a.pending());
  CHECK(state_of(b) == saved);

  CHECK(a.apply_pending(sa) == b.apply_pending(sb));
  REQUIRE(sa.particles.size() == sb.particles.size());
  for (std::size_t k = 0; k < sa.particles.size(); ++k) {
    const auto &p = sa.particles[k], &q = sb.particles[k];
    CHECK(p.position == q.position);
    CHECK(p.velocity == q.velocity);
    CHECK(p.diameter == q.diameter);
    CHECK(std::memcmp(&p.state.fracture_energy, &q.state.fracture_energy, sizeof(double)) == 0);
    CHECK(p.state.uid == q.state.uid);
    CHECK(p.state.events == q.state.events);
  }
  CHECK(state_of(a) == state_of(b)); // ledger, bank, log (with the breakages) and time
  CHECK(!b.log().breakages.empty());
  CHECK(b.log().breakages.size() == a.log().breakages.size());
  CHECK(b.ledger().events() > 0);
}

TEST_CASE("a model refuses another model's, a truncated or a corrupted state, unchanged") {
  model_type a({copper_ore()}, options);
  vector_store sa;
  hit_all(a, sa);
  const auto saved = state_of(a);

  model_type b({copper_ore()}, {.seed = 12, .family_table = {.families = 10}});
  vector_store sb;
  hit_all(b, sb);
  const auto before = state_of(b);
  const auto load = [&](const std::string& bytes) {
    return error_of([&] {
      std::istringstream in(bytes);
      b.load_state(in, "a.ckpt");
    });
  };
  CHECK(load(saved).find("a.ckpt: section 'fingerprint': written by a model of other materials "
                         "or options") == 0);
  CHECK(load(saved.substr(0, saved.size() - 3)).find("a.ckpt: not a valid checkpoint: truncated") ==
        0);
  auto flipped = saved;
  flipped[saved.size() / 2] = char(flipped[saved.size() / 2] ^ 1);
  CHECK(load(flipped) ==
        "a.ckpt: not a valid checkpoint: checksum mismatch (the file is corrupted)");
  CHECK(state_of(b) == before);
}

namespace {

/// The bytes of a checkpoint of kind "test" with one section `name` written by `w`.
std::string one_section(const std::string& name, const io::checkpoint::writer& w) {
  io::checkpoint::file f;
  f.add(name, w);
  std::ostringstream out;
  io::checkpoint::write_file(out, "test", f);
  return out.str();
}

} // namespace

TEST_CASE("io::checkpoint: sections round-trip bit-exactly; reading past one's end is refused") {
  io::checkpoint::writer w;
  w.f64(0x1.fffffffffffffp-1022);
  w.f64(-0.0);
  w.text("fines");
  w.values(std::vector<std::uint32_t>{1, 2, 3});
  const std::string bytes = one_section("part", w);
  std::istringstream in(bytes);
  const auto g = io::checkpoint::read_file(in, "t.ckpt", "test");
  auto r = g.section("part");
  CHECK(r.f64() == 0x1.fffffffffffffp-1022);
  CHECK(std::signbit(r.f64()));
  CHECK(r.text() == "fines");
  CHECK(r.values<std::uint32_t>() == std::vector<std::uint32_t>{1, 2, 3});
  r.finish();
  CHECK(error_of([&] { (void)r.u64(); }) ==
        "t.ckpt: section 'part': truncated (8 bytes wanted, 0 left)");
  CHECK(error_of([&] { (void)g.section("none"); }) == "t.ckpt: checkpoint has no section 'none'");
  std::istringstream again(bytes);
  CHECK(error_of([&] { (void)io::checkpoint::read_file(again, "t.ckpt", "other"); }) ==
        "t.ckpt: not a valid checkpoint: written by 'test', expected 'other'");
}

TEST_CASE("io::checkpoint: a particle's state round-trips field by field") {
  const particle_state a{.fracture_energy = 12.5,
                         .compression_energy = 0.25,
                         .credit = 0.125,
                         .stroke_energy = 0.0625,
                         .stroke_peak = 0.5,
                         .uid = 7,
                         .events = 3,
                         .sibling_group = 5,
                         .contacts = 2,
                         .sibling_contacts = 1,
                         .pending = true};
  io::checkpoint::writer w;
  io::checkpoint::put(w, a);
  std::istringstream in(one_section("state", w));
  const auto g = io::checkpoint::read_file(in, "s.ckpt", "test");
  auto r = g.section("state");
  const auto b = io::checkpoint::get_particle_state(r);
  r.finish();
  CHECK(b.fracture_energy == a.fracture_energy);
  CHECK(b.compression_energy == a.compression_energy);
  CHECK(b.credit == a.credit);
  CHECK(b.stroke_energy == a.stroke_energy);
  CHECK(b.stroke_peak == a.stroke_peak);
  CHECK(b.uid == a.uid);
  CHECK(b.events == a.events);
  CHECK(b.sibling_group == a.sibling_group);
  CHECK(b.contacts == a.contacts);
  CHECK(b.sibling_contacts == a.sibling_contacts);
  CHECK(b.pending == a.pending);
}
