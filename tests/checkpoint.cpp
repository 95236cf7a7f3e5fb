// io/checkpoint.hpp and breakage_model::save_state / load_state: a model restored with a breakage
// queued continues bit-identically; a file of other materials or options, truncated or corrupted
// is refused with a message saying so, and the model is unchanged.
#include <dembreak/breakage_model.hpp>
#include <dembreak/io/checkpoint.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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
/// (Particles from + 1 … to of them.)
void hit_all(model_type& model, vector_store& s, std::size_t from = 0, std::size_t to = 40) {
  for (std::size_t k = from; k < to; ++k) {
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

TEST_CASE("merge_state: two models' states add up to one model's of both (ranks of one run)") {
  // A model of particles 1..40 against two of 30 and 10 (both with breakages), merged.
  model_type one({copper_ore()}, options), a({copper_ore()}, options), b({copper_ore()}, options);
  vector_store s1, sa, sb;
  hit_all(one, s1);
  hit_all(a, sa, 0, 30);
  hit_all(b, sb, 30, 40);
  one.apply_pending(s1);
  a.apply_pending(sa);
  b.apply_pending(sb);
  a.set_time(0.5);
  b.set_time(0.75);
  REQUIRE(a.log().breakages.size() > 0);
  REQUIRE(b.log().breakages.size() > 0);
  std::istringstream in(state_of(b));
  a.merge_state(in, "b.ckpt");

  const auto t1 = one.ledger().totals(), ta = a.ledger().totals();
  CHECK(a.ledger().events() == one.ledger().events());
  for (const auto& [x, y] : {std::pair{t1.parent, ta.parent},
                             {t1.fragments, ta.fragments},
                             {t1.banked, ta.banked},
                             {t1.lost, ta.lost}})
    CHECK(y == doctest::Approx(x).epsilon(1e-14));
  const auto m1 = one.fines().mass(0), ma = a.fines().mass(0);
  for (std::size_t k = 0; k < m1.size(); ++k)
    CHECK(ma[k] == doctest::Approx(m1[k]).epsilon(1e-14));
  const auto records = [](const model_type& m) {
    std::vector<std::pair<std::uint64_t, double>> r;
    for (const auto& x : m.log().breakages)
      r.emplace_back(x.uid, x.e_ef);
    std::sort(r.begin(), r.end());
    return r;
  };
  CHECK(records(a) == records(one)); // the same breakages, E_ef bit for bit
  CHECK(a.log().damages.size() == one.log().damages.size());
  CHECK(a.pending() == 0);

  // Another model's state is refused, and leaves this one unchanged.
  model_type other({copper_ore()}, {.seed = 12, .family_table = {.families = 10}});
  const auto before = state_of(a);
  std::istringstream wrong(state_of(other));
  CHECK(error_of([&] {
          a.merge_state(wrong, "other.ckpt");
        }).find("other.ckpt: section 'fingerprint': written by a model of other materials") == 0);
  CHECK(state_of(a) == before);
}

TEST_CASE("set_queue: queued particles moved to other ids break as where they were queued") {
  model_type a({copper_ore()}, options), b({copper_ore()}, options);
  vector_store sa;
  hit_all(a, sa);
  REQUIRE(a.pending() > 1);
  // b's store holds the same particles in reverse order, its queue the entries with those ids.
  std::istringstream in(state_of(a));
  b.load_state(in, "a.ckpt");
  vector_store sb;
  const std::size_t n = sa.particles.size();
  for (std::size_t k = 0; k < n; ++k)
    sb.particles.push_back(sa.particles[n - 1 - k]);
  std::vector<model_type::pending_break> moved(a.queue().begin(), a.queue().end());
  for (auto& p : moved)
    p.id = n - 1 - p.id;
  auto wrong = moved;
  wrong.front().id = n - 1 - wrong.front().id; // the old id: another particle, not queued
  CHECK(error_of([&] {
          b.set_queue(sb, wrong);
        }).find("breakage_model::set_queue: the entry of uid") == 0);
  b.set_queue(sb, moved);
  const auto& pa = a.break_pending(sa);
  const auto& pb = b.break_pending(sb);
  REQUIRE(pa.fragments.size() == pb.fragments.size());
  for (std::size_t k = 0; k < pa.fragments.size(); ++k) {
    CHECK(pb.fragments[k].parent == n - 1 - pa.fragments[k].parent);
    CHECK(pb.fragments[k].position == pa.fragments[k].position);
    CHECK(pb.fragments[k].diameter == pa.fragments[k].diameter);
    CHECK(pb.fragments[k].state.uid == pa.fragments[k].state.uid);
  }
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
