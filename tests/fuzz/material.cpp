// libFuzzer harness: a material file (dembreak::io::material_from_string).
#include <dembreak/io/json.hpp>

#include "common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::expect_clean(
      [&] { (void)dembreak::io::material_from_string(fuzz::text(data, size), "m"); });
  return 0;
}
