// libFuzzer harness: dembreak-calc's command line (tools/dembreak_calc.cpp, its main renamed).
// The input is the argument list, one argument per line; "@M" stands for the copper-ore
// material file and "@T" for a small family table; the values of --out and --in name files in the
// scratch directory. Inputs naming other paths, or asking for more than 10⁴ of anything (samples,
// families, draws: slow, not wrong), are skipped.
#include <dembreak/families.hpp>
#include <dembreak/io/families_json.hpp>
#include <dembreak/io/json.hpp>

#include "common.hpp"

#include <cmath>
#include <iostream>
#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#define main dembreak_calc_main
#include "../../tools/dembreak_calc.cpp"
#undef main

namespace {

/// A stream buffer that takes everything and keeps nothing.
struct sink : std::streambuf {
  int overflow(int c) override { return c; }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static sink nothing;
  static const std::string table = [] {
    const auto m = dembreak::io::read_material(FUZZ_MATERIAL);
    const dembreak::families::family_table t(dembreak::appearance::incomplete_beta(m.appearance),
                                             30.0, {}, {.t10_step = 5.0, .families = 4}, 1);
    const auto path = fuzz::scratch() / "table.json";
    dembreak::io::write_family_table(t, path);
    std::cout.rdbuf(&nothing);
    std::cerr.rdbuf(&nothing);
    return path.string();
  }();
  std::vector<std::string> args{"dembreak-calc"};
  std::istringstream lines(fuzz::text(data, size));
  for (std::string a; std::getline(lines, a);) {
    if (fuzz::leaves_scratch(a) || args.size() > 40)
      return 0;
    char* end = nullptr;
    const double v = std::strtod(a.c_str(), &end);
    if (end != a.c_str() && std::abs(v) > 1e4 && args.back() != "--seed")
      return 0;
    if (args.back() == "--out" || args.back() == "--in") // a name in the scratch directory
      a = (fuzz::scratch() / a).string();
    else if (a.rfind("--out=", 0) == 0 || a.rfind("--in=", 0) == 0)
      a = a.substr(0, a.find('=') + 1) + (fuzz::scratch() / a.substr(a.find('=') + 1)).string();
    args.push_back(a == "@M" ? std::string(FUZZ_MATERIAL) : a == "@T" ? table : a);
  }
  std::vector<char*> argv;
  for (auto& a : args)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.clear();
  const int status = dembreak_calc_main(int(args.size()), argv.data());
  if (status != 0 && status != 2)
    std::abort(); // the contract: 0, or 2 with a message
  return 0;
}
