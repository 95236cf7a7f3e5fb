// The threads of a minidem step (engine.hpp, engine::advance): one OpenMP region per step, its
// barriers, and what each thread's share of the force loop leaves for the serial part (contact
// begins and ends, its largest move, its busy time for balance.hpp, its errors).
#pragma once

#include <omp.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <vector>

#include "law.hpp"

namespace minidem::schedule {

using clock = std::chrono::steady_clock;
enum part : int { serial = 0, phase_1 = 1, phase_2 = 2 }; // of a step, for its errors

/// f(thread, threads) on `threads` threads.
template <class F> void in_parallel(int threads, const F& f) {
#pragma omp parallel num_threads(threads)
  f(std::size_t(omp_get_thread_num()), std::size_t(omp_get_num_threads()));
}

/// A barrier of the step's threads; none on one thread, so that a host may call step() from
/// inside a parallel region of its own.
inline void barrier(std::size_t threads) {
  if (threads > 1) {
#pragma omp barrier
  }
}

/// What one thread's share of the force loop leaves for the serial part of the step.
struct alignas(64) thread_scratch { // a cache line of its own: written in the hot loop
  struct change {
    std::uint32_t pair;
    std::uint8_t status;
    vec3 normal;
  };
  std::vector<change> changes;       // contact begins and ends, in pair order
  std::vector<std::uint32_t> active; // engine::force_block's pairs to evaluate
  contact_law::batch lanes{};        // engine::force_block's contacts being evaluated
  std::uint32_t lane_pairs[contact_law::batch::lanes];
  double displacement2 = 0.0;  // m², largest squared move since the rebuild
  clock::duration busy{};      // in phases 1 and 2 (balance.hpp)
  std::exception_ptr error[3]; // of the step's parts: serial, phase_1, phase_2
  void clear() {
    changes.clear();
    displacement2 = 0.0;
    for (auto& e : error)
      e = nullptr;
  }
  // No exception may leave an OpenMP region.
  template <class F> void guard(int part, F&& f) {
    try {
      f();
    } catch (...) {
      error[part] = std::current_exception();
    }
  }
};

} // namespace minidem::schedule
