// Shared by the libFuzzer harnesses of tests/fuzz: a scratch directory per process, the input
// as text, and the exceptions a reader may throw for bad input (anything else escapes and
// libFuzzer reports it as a crash).
#pragma once

#include <dembreak/errors.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace fuzz {

/// A directory of this process under the temporary directory, made once.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    auto d =
        std::filesystem::temp_directory_path() / ("dembreak-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Writes `contents` to `name` in the scratch directory; returns its path.
inline std::filesystem::path file(const std::string& name, const std::string& contents) {
  const auto p = scratch() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc) << contents;
  return p;
}

/// Whether an input names a path outside the scratch directory (absolute, or up): a harness
/// skips those, so that a fuzzed input reads or writes only its own files.
inline bool leaves_scratch(const std::string& s) {
  return s.find('/') != std::string::npos || s.find("..") != std::string::npos;
}

/// Runs `read`; bad input may throw dembreak's errors (invalid_parameter, parse_error, ...) and
/// std::invalid_argument / std::runtime_error (minidem's checks), nothing else.
template <class F> void expect_clean(F&& read) {
  try {
    read();
  } catch (const dembreak::error&) {
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
}

} // namespace fuzz
