// libFuzzer harness: a LAMMPS data file as minidem reads it (minidem::lammps_data::read).
#include "../../examples/minidem/lammps_data.hpp"

#include "common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = fuzz::file("bed.data", fuzz::text(data, size));
  fuzz::expect_clean([&] { (void)minidem::lammps_data::read(path, 1u << 16); });
  return 0;
}
