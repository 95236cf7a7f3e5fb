// libFuzzer harness: a family-table file (dembreak::io::read_family_table), and draws from what
// it accepts.
#include <dembreak/io/families_json.hpp>
#include <dembreak/random.hpp>

#include "common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = fuzz::file("table.json", fuzz::text(data, size));
  fuzz::expect_clean([&] {
    const auto table = dembreak::io::read_family_table(path);
    dembreak::random::stream rng(1, 2, 3);
    for (const double t10 : {1e-9, 1.0, 20.0, 50.5, 100.0, 1e300}) {
      const auto c = table.select(t10, rng);
      if (c.family >= c.set->size())
        std::abort();
      (void)c.set->counts(c.family);
      (void)c.set->mass_loss(c.family);
    }
  });
  return 0;
}
