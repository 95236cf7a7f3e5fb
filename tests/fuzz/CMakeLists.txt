# libFuzzer harnesses of the readers (issue 22): the material, scenario, family-table and
# LAMMPS-data readers and dembreak-calc's command line. Clang only: -DDEMBREAK_FUZZ=ON with
# -DCMAKE_CXX_COMPILER=clang++ (scripts/test builds them in build-fuzz). Each harness is the ctest
# fuzz.<name> (label "fuzz"): DEMBREAK_FUZZ_SECONDS of fuzzing under ASan+UBSan from its seed
# corpus corpus/<name>, failing on any crash, leak, sanitizer report, input slower than 10 s or
# heavier than 2 GB. A failing input is written to artifacts/<name>-* in the build directory.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DEMBREAK_FUZZ needs clang's libFuzzer: -DCMAKE_CXX_COMPILER=clang++")
endif()
set(DEMBREAK_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz.<name> test fuzzes")

find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

# -O1: much quicker to build than -O2, and fast enough to fuzz.
set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
  -fno-omit-frame-pointer -g -O1)
# dembreak_warnings' flags, but for clang 14's warning of `a & b ? x : y` in
# dembreak/host/hertz_mindlin.hpp (meant as written; later -Wall would turn it back on), and its
# `omp simd` loops that the sanitizers keep from vectorizing.
set(_fuzz_warnings -Wall -Wextra -Wpedantic -Werror -Wno-bitwise-conditional-parentheses
  -Wno-pass-failed)
foreach(name IN ITEMS material scenario family_table lammps_data calc_args)
  add_executable(fuzz_${name} ${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE ${_fuzz_flags} ${_fuzz_warnings})
  target_link_options(fuzz_${name} PRIVATE ${_fuzz_flags})
  target_compile_definitions(fuzz_${name} PRIVATE
    FUZZ_MATERIAL="${PROJECT_SOURCE_DIR}/examples/materials/copper_ore.json")
  target_link_libraries(fuzz_${name} PRIVATE
    dembreak::dembreak nlohmann_json::nlohmann_json)
  set(_work "${CMAKE_CURRENT_BINARY_DIR}/corpus/${name}") # new inputs; the seeds stay as they are
  file(MAKE_DIRECTORY "${_work}" "${CMAKE_CURRENT_BINARY_DIR}/artifacts")
  add_test(NAME fuzz.${name}
    COMMAND fuzz_${name} -max_total_time=${DEMBREAK_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
      -print_final_stats=1 "-artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name}-"
      "${_work}" "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()
target_link_libraries(fuzz_scenario PRIVATE minidem_engine)
target_link_libraries(fuzz_lammps_data PRIVATE minidem_engine)
target_link_libraries(fuzz_calc_args PRIVATE CLI11::CLI11)
add_custom_target(fuzz_harnesses DEPENDS
  fuzz_material fuzz_scenario fuzz_family_table fuzz_lammps_data fuzz_calc_args)
