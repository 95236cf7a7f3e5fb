find_package(benchmark REQUIRED)

# dembreak_add_benchmark(<name>): builds bench/<name>.cpp into bench_<name>.
# Each file provides its own main (end it with BENCHMARK_MAIN();). Not run by ctest.
function(dembreak_add_benchmark name)
  add_executable(bench_${name} ${name}.cpp)
  target_link_libraries(bench_${name} PRIVATE
    dembreak::dembreak dembreak_warnings benchmark::benchmark)
endfunction()

foreach(name IN ITEMS core families breakage)
  dembreak_add_benchmark(${name})
endforeach()

# bench_breakage counts heap allocations per event with a replaced operator new.
target_sources(bench_breakage PRIVATE allocation_counter.cpp)
# It reuses the tests' std::vector host and reference materials.
target_include_directories(bench_breakage PRIVATE "${PROJECT_SOURCE_DIR}/tests")

# bench_soak: breakage_model's resident memory over 10⁶ breakage events, a plain program
# (bench/README.md, "Memory soak"); bench/soak_minidem.py samples a minidem run's.
find_package(CLI11 CONFIG REQUIRED)
add_executable(bench_soak soak.cpp)
target_include_directories(bench_soak PRIVATE "${PROJECT_SOURCE_DIR}/tests")
target_link_libraries(bench_soak PRIVATE dembreak::dembreak dembreak_warnings CLI11::CLI11)
