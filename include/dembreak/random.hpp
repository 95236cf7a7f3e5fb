// Counter-based random streams (DESIGN "Reproducibility").
//
// A stream is keyed by (seed, particle uid, event counter) and is a pure function of that key:
// the numbers a particle draws for one event do not depend on what any other particle drew, on
// thread count, on event order between particles or on domain decomposition. Random123 Philox4x64
// (Salmon et al. 2011, "Parallel random numbers: as easy as 1, 2, 3") maps the key and a block
// index to four 64-bit words.
#pragma once

#include <Random123/philox.h>
#include <Random123/uniform.hpp>

#include <array>
#include <cstdint>

namespace dembreak::random {

class stream {
public:
  using result_type = std::uint64_t;

  stream(std::uint64_t seed, std::uint64_t uid, std::uint64_t counter) noexcept
      : key_{{seed, uid}}, counter_(counter) {}

  /// Next 64 random bits.
  [[nodiscard]] std::uint64_t bits() noexcept {
    if (next_ == block_.size())
      refill();
    return block_[next_++];
  }

  /// Uniform double strictly inside (0, 1): 2^53 equispaced values, never 0 nor 1.
  [[nodiscard]] double uniform() noexcept { return r123::u01fixedpt<double>(bits()); }

  // UniformRandomBitGenerator, so that <algorithm> (e.g. std::shuffle in tests) can use it.
  static constexpr std::uint64_t min() noexcept { return 0; }
  static constexpr std::uint64_t max() noexcept { return ~std::uint64_t{0}; }
  std::uint64_t operator()() noexcept { return bits(); }

private:
  using philox = r123::Philox4x64;

  void refill() noexcept {
    block_ = philox{}(philox::ctr_type{{counter_, blocks_++, 0, 0}}, key_);
    next_ = 0;
  }

  philox::key_type key_;
  std::uint64_t counter_;
  std::uint64_t blocks_ = 0;
  philox::ctr_type block_{};
  std::size_t next_ = block_.size();
};

/// The uids of fragments 4b … 4b + 3 of a parent: one Philox block, each word made non-zero
/// (0 means "none"). Distinct for distinct (parent, index) but for collisions of 64-bit hashes
/// (probability about n²/2^65 among n particles: 3e-6 for 10^7).
[[nodiscard]] inline std::array<std::uint64_t, 4> uid_block(std::uint64_t parent,
                                                            std::uint64_t block) noexcept {
  using philox = r123::Philox4x64;
  const auto out = philox{}(philox::ctr_type{{parent, block, 0x9E3779B97F4A7C15u, 0}},
                            philox::key_type{{0xD1B54A32D192ED03u, 0}});
  std::array<std::uint64_t, 4> uids{};
  for (std::size_t k = 0; k < 4; ++k)
    uids[k] = out[k] == 0 ? 1 : out[k];
  return uids;
}

/// The uid of fragment `index` of a parent.
[[nodiscard]] inline std::uint64_t derive_uid(std::uint64_t parent, std::uint64_t index) noexcept {
  return uid_block(parent, index / 4)[index % 4];
}

} // namespace dembreak::random
