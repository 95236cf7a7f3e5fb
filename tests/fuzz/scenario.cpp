// libFuzzer harness: a minidem scenario file (minidem::scenario::read), beside a copper-ore
// material file and a LAMMPS data file; a small plain-DEM scenario it accepts is built and run
// for a few steps (the neighbour search, the time step, the energy check).
#include "../../examples/minidem/scenario.hpp"

#include "common.hpp"

#include <fstream>
#include <iterator>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool ready = [] {
    std::ifstream in(FUZZ_MATERIAL);
    fuzz::file("copper_ore.json", {std::istreambuf_iterator<char>(in), {}});
    fuzz::file("bed.data", "bed\n\n2 atoms\n1 atom types\n0 0.1 xlo xhi\n0 0.1 ylo yhi\n"
                           "0 0.1 zlo zhi\n\nAtoms # sphere\n\n1 1 0.01 2700 0.02 0.02 0.02\n"
                           "2 1 0.01 2700 0.05 0.05 0.02\n");
    return true;
  }();
  (void)ready;
  const std::string input = fuzz::text(data, size);
  if (fuzz::leaves_scratch(input))
    return 0;
  const auto path = fuzz::file("scenario.json", input);
  fuzz::expect_clean([&] {
    const auto s = minidem::scenario::read(path);
    if (s.breakage || s.particles.size() > 32 || s.bodies.size() > 8)
      return;
    auto e = minidem::scenario::build(s);
    for (int k = 0; k < 20; ++k)
      e.step();
    e.check_energy();
  });
  return 0;
}
