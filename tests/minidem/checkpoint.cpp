// Checkpoints of minidem (examples/minidem/checkpoint.hpp): an engine restored from one continues
// bit-identically to the uninterrupted run, split at awkward steps (a breakage queued and
// compression strokes open), on 1 and 2 threads; truncated, corrupted, foreign and wrong-material
// checkpoints are refused with a message saying so, and change nothing. tests/minidem/resume.sh
// runs the same through the command line (files byte-identical, a run killed with SIGKILL).
#include "../../examples/minidem/checkpoint.hpp"
#include "../../examples/minidem/scenario.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace minidem;

const std::filesystem::path slow = MINIDEM_SOURCE_DIR "/examples/scenarios/slow_compression.json";
// 64 particles under the platen: 8 break, from step 5641 (t = 3.0 ms) on, of 7147.
const std::vector<std::string> small = {"/particles/0/counts=[8,8,1]", "/run/time=0.0038"};

scenario::scenario small_scenario(int threads, std::vector<std::string> extra = {}) {
  auto sets = small;
  sets.insert(sets.end(), extra.begin(), extra.end());
  auto s = scenario::read(slow, sets);
  s.engine.threads = threads;
  return s;
}

/// A breakage queued (it happens at the next step) while other particles are mid-stroke.
bool awkward(const engine& e) {
  const auto& p = e.store();
  if (e.model()->pending() == 0)
    return false;
  for (std::size_t k = 0; k < p.slots(); ++k)
    if (p.alive[k] && !p.state[k].pending && p.state[k].compression_energy > 0.0)
      return true;
  return false;
}

std::string bytes_of(const engine& e, const run_state& run = {}) {
  std::ostringstream out;
  ck::write_file(out, checkpoint_kind(), checkpoint_access::save(e, run));
  return out.str();
}

ck::file file_of(const std::string& bytes, const std::string& name = "test checkpoint") {
  std::istringstream in(bytes);
  return ck::read_file(in, name, checkpoint_kind());
}

/// The sections in which two checkpoints differ, by name (empty: none), for the messages.
std::string differences(const std::string& a, const std::string& b) {
  const auto fa = file_of(a), fb = file_of(b);
  std::string out;
  for (const auto& [name, bytes] : fa.sections())
    if (!fb.has(name) || fb.bytes(name) != bytes)
      out += " " + name;
  return out;
}

void run_to_end(engine& e, const scenario::scenario& s) {
  while (e.time() < *s.duration)
    e.step();
}

} // namespace

TEST_CASE("a run split at awkward steps continues bit-identically, on 1 and 2 threads") {
  const auto s = small_scenario(1);
  auto a = scenario::build(s);
  std::vector<std::pair<std::size_t, std::string>> saved; // step, checkpoint
  std::vector<std::size_t> awkward_steps;
  std::string first, later; // at step 1, right after the forces F(0), and at step 1001
  while (a.time() < *s.duration) {
    a.step();
    if (a.steps() == 1)
      first = bytes_of(a);
    if (a.steps() == 1001)
      later = bytes_of(a);
    if (awkward(a)) {
      awkward_steps.push_back(a.steps());
      if (awkward_steps.size() <= 3)
        saved.emplace_back(a.steps(), bytes_of(a));
    }
  }
  std::ostringstream list;
  for (const auto k : awkward_steps)
    list << ' ' << k;
  MESSAGE("awkward steps:" << list.str());
  // The condition the split is tested at really occurs, also at the step tests/minidem/resume.sh
  // checkpoints at (its awkward split).
  REQUIRE(awkward_steps.size() >= 3);
  CHECK(std::find(awkward_steps.begin(), awkward_steps.end(), 5640) != awkward_steps.end());
  REQUIRE(a.broken() > 0);
  const auto end = bytes_of(a);
  for (const auto& [step, bytes] : saved)
    for (const int threads : {1, 2}) {
      CAPTURE(step);
      CAPTURE(threads);
      const auto t = small_scenario(threads);
      auto b = scenario::build(t);
      checkpoint_access::restore(file_of(bytes), b);
      CHECK(b.steps() == step);
      run_to_end(b, t);
      CHECK(b.steps() == a.steps());
      CHECK(b.broken() == a.broken());
      // Every saved bit: particles, contacts, bodies, the model and its log.
      CHECK(differences(bytes_of(b), end) == "");
    }
  const auto t = small_scenario(2);
  auto b = scenario::build(t);
  checkpoint_access::restore(file_of(first), b);
  b.run(1000);
  CHECK(differences(bytes_of(b), later) == "");
}

TEST_CASE("truncated, corrupted, foreign and wrong-material checkpoints are refused") {
  const auto s = small_scenario(1);
  auto a = scenario::build(s);
  for (int k = 0; k < 200; ++k)
    a.step();
  const auto bytes = bytes_of(a);

  SUBCASE("truncated") {
    for (const std::size_t keep :
         {std::size_t(0), std::size_t(5), std::size_t(20), bytes.size() / 2, bytes.size() - 1}) {
      CAPTURE(keep);
      CHECK_THROWS_WITH((void)file_of(bytes.substr(0, keep), "cut.ckpt"),
                        doctest::Contains("cut.ckpt: not a valid checkpoint: truncated"));
    }
  }
  SUBCASE("a bit flipped in the payload") {
    for (const std::size_t at : {bytes.size() / 3, bytes.size() - 1}) {
      auto bad = bytes;
      bad[at] = char(bad[at] ^ 0x10);
      CHECK_THROWS_WITH(
          (void)file_of(bad, "flip.ckpt"),
          "flip.ckpt: not a valid checkpoint: checksum mismatch (the file is corrupted)");
    }
  }
  SUBCASE("another format version, magic or writer") {
    auto bad = bytes;
    bad[8] = char(bad[8] + 1); // the version's low byte (little-endian machines)
    CHECK_THROWS_WITH((void)file_of(bad, "v.ckpt"),
                      "v.ckpt: not a valid checkpoint: format version 3, this program reads "
                      "version 2");
    bad = bytes;
    bad[0] = 'X';
    CHECK_THROWS_WITH((void)file_of(bad, "m.ckpt"), doctest::Contains("no checkpoint magic"));
    std::istringstream in(bytes);
    const auto expected = "written by '" + checkpoint_kind() + "', expected 'minidem 9.9.9'";
    CHECK_THROWS_WITH((void)ck::read_file(in, "k.ckpt", "minidem 9.9.9"),
                      doctest::Contains(expected.c_str()));
  }
  SUBCASE("another material or model: refused, the engine's model unchanged") {
    for (const std::string set : {"/breakage/seed=2", "/breakage/mass_balance=\"to_finest\""}) {
      CAPTURE(set);
      const auto t = small_scenario(1, {set});
      auto b = scenario::build(t);
      for (int k = 0; k < 10; ++k)
        b.step();
      std::ostringstream before;
      b.model()->save_state(before);
      CHECK_THROWS_WITH(checkpoint_access::restore(file_of(bytes, "o.ckpt"), b),
                        doctest::Contains("o.ckpt: section 'model': section 'fingerprint': "
                                          "written by a model of other materials or options"));
      std::ostringstream after;
      b.model()->save_state(after);
      CHECK(before.str() == after.str());
    }
  }
}
