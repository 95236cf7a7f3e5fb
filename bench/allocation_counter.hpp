// Counts heap allocations: allocation_counter.cpp replaces the global operator new.
#pragma once

#include <cstddef>

namespace dembreak::bench {
/// Allocations through operator new since the program started.
[[nodiscard]] std::size_t allocation_count() noexcept;
} // namespace dembreak::bench
