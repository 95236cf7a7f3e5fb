find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(embed embed/embed.cpp)
target_link_libraries(embed PRIVATE
  dembreak::dembreak dembreak_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)

if(DEMBREAK_BUILD_TESTS)
  # The embedding example runs: 200 pellets dropped from 8 m, ten impacts.
  add_test(NAME examples.embed
    COMMAND embed --material "${CMAKE_CURRENT_SOURCE_DIR}/materials/iron_ore_pellet.json"
      --size 0.0106 --specific-energy 66.543192 --particles 200 --impacts 10 --seed 1)
  set_tests_properties(examples.embed PROPERTIES LABELS examples
    PASS_REGULAR_EXPRESSION "\"impact\": 10, \"broken\": [0-9]+, \"total\": 200")
endif()

# --- minidem: the reference DEM engine (examples/minidem, issue 5) ---------------------------
find_package(OpenMP REQUIRED)
add_library(minidem_engine INTERFACE)
target_include_directories(minidem_engine INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(minidem_engine INTERFACE
  dembreak::dembreak nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
# GCC 12 reports a false -Wrestrict inside std::string's operator+ once dembreak/io/json.hpp is
# inlined at -O3 (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(minidem_engine INTERFACE -Wno-restrict)
endif()

add_executable(minidem minidem/minidem.cpp)
target_link_libraries(minidem PRIVATE minidem_engine dembreak_warnings CLI11::CLI11)
if(DEMBREAK_BUILD_TESTS)
  # The example scenario runs: nine copper-ore spheres dropped at 25 m/s on a steel plate.
  add_test(NAME examples.minidem_drop
    COMMAND minidem run "${CMAKE_CURRENT_SOURCE_DIR}/scenarios/drop.json"
      --out "${CMAKE_CURRENT_BINARY_DIR}/minidem_drop" --threads 2 --seed 1)
  set_tests_properties(examples.minidem_drop PROPERTIES LABELS "examples;minidem"
    PASS_REGULAR_EXPRESSION "\"broken\":[1-9][0-9]*,.*\"particles_end\":[0-9]+")
endif()
