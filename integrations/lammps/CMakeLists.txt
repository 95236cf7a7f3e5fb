# The dembreak LAMMPS plugin (pair granular/dembreak, fix dembreak, fix dembreak/wall), built
# against a LAMMPS source tree and build (scripts/setup-lammps makes both).
#
#   cmake -S integrations/lammps -B build-lammps [-DLAMMPS_SOURCE_DIR=.../src -DLAMMPS_BUILD_DIR=...]
#
# Also reachable from the top level: cmake -DDEMBREAK_BUILD_LAMMPS=ON (after scripts/setup-lammps).
cmake_minimum_required(VERSION 3.20...3.31)
project(dembreak_lammps LANGUAGES CXX)

# Defaults: the cache of scripts/setup-lammps.
if(DEFINED ENV{DEMBREAK_LAMMPS_CACHE})
  set(_lammps_cache "$ENV{DEMBREAK_LAMMPS_CACHE}")
else()
  set(_lammps_cache "$ENV{HOME}/.cache/dembreak-lammps")
endif()
file(GLOB _lammps_src LIST_DIRECTORIES true "${_lammps_cache}/lammps-*/src")
list(SORT _lammps_src)
list(POP_BACK _lammps_src _lammps_src_default)
set(LAMMPS_SOURCE_DIR "${_lammps_src_default}" CACHE PATH "LAMMPS src/ folder (headers)")
set(LAMMPS_BUILD_DIR "${_lammps_cache}/build" CACHE PATH
  "LAMMPS CMake build folder (liblammps.so, lmp)")
if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/pair.h" OR NOT EXISTS "${LAMMPS_BUILD_DIR}/lmp")
  message(FATAL_ERROR "Set LAMMPS_SOURCE_DIR (with pair.h) and LAMMPS_BUILD_DIR (with lmp); "
    "scripts/setup-lammps builds both")
endif()

get_filename_component(DEMBREAK_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
if(NOT TARGET dembreak::dembreak)
  # Standalone: the library, its dependencies and its warning flags from the repository root,
  # with its own tests, benchmarks, examples and tools off.
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
  endif()
  set(DEMBREAK_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(DEMBREAK_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
  set(DEMBREAK_BUILD_EXAMPLES OFF CACHE BOOL "" FORCE)
  set(DEMBREAK_BUILD_TOOLS OFF CACHE BOOL "" FORCE)
  add_subdirectory("${DEMBREAK_ROOT}" dembreak EXCLUDE_FROM_ALL)
endif()
find_package(nlohmann_json 3 REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)

add_library(dembreakplugin MODULE
  src/plugin.cpp
  src/pair_granular_dembreak.cpp
  src/fix_dembreak.cpp
  src/fix_dembreak_wall.cpp
  src/fix_dembreak_feed.cpp
  src/fix_dembreak_discharge.cpp)
# Only lammpsplugin_init is exported; hidden symbols also let the compiler inline the contact law.
set_target_properties(dembreakplugin PROPERTIES PREFIX "" SUFFIX ".so"
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_features(dembreakplugin PRIVATE cxx_std_20)
# LAMMPS headers as system headers: the warnings are ours to fix, not theirs.
target_include_directories(dembreakplugin SYSTEM PRIVATE "${LAMMPS_SOURCE_DIR}")
# The contact law is the host kit's (dembreak::host, SPEC §13), as minidem's. As for minidem
# (examples/CMakeLists.txt): the batched contact law is an OpenMP simd loop that vectorizes only
# without errno and trapping math, and gives the same bits in every version only without FMA
# contraction.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(dembreakplugin PRIVATE -fopenmp-simd -fno-math-errno -fno-trapping-math
    -ffp-contract=off)
endif()
# GCC 12 reports a false -Wrestrict inside std::string's operator+ once dembreak/io/options.hpp
# is inlined at -O3 (GCC bug 105329), as for minidem.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(dembreakplugin PRIVATE -Wno-restrict)
endif()
# Must match how LAMMPS was built (scripts/setup-lammps: exceptions on, smallbig).
target_compile_definitions(dembreakplugin PRIVATE LAMMPS_SMALLBIG LAMMPS_EXCEPTIONS
  OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
target_link_libraries(dembreakplugin PRIVATE dembreak::host dembreak_warnings
  nlohmann_json::nlohmann_json MPI::MPI_CXX "${LAMMPS_BUILD_DIR}/liblammps.so")

# The library's analytic drop test (examples/embed), the reference of the pellet-drop test.
find_package(CLI11 CONFIG REQUIRED)
add_executable(dembreak_embed "${DEMBREAK_ROOT}/examples/embed/embed.cpp")
set_target_properties(dembreak_embed PROPERTIES CXX_STANDARD 20 CXX_EXTENSIONS OFF)
target_link_libraries(dembreak_embed PRIVATE dembreak::dembreak nlohmann_json::nlohmann_json
  CLI11::CLI11)

# --- tests (label lammps) ---------------------------------------------------------------------
enable_testing()
set(LMP "${LAMMPS_BUILD_DIR}/lmp")
set(TESTS "${CMAKE_CURRENT_SOURCE_DIR}/tests")
set(RUN "${TESTS}/run.py")
set(COMMON --lmp "${LMP}" --plugin $<TARGET_FILE:dembreakplugin> --root "${DEMBREAK_ROOT}")
foreach(np 1 2)
  add_test(NAME lammps.collision_energy.np${np} COMMAND "${RUN}" collision --np ${np} ${COMMON})
  add_test(NAME lammps.contact_count.np${np} COMMAND "${RUN}" contacts --np ${np} ${COMMON})
  add_test(NAME lammps.contact_count_breakage.np${np} COMMAND "${RUN}" cascade --np ${np} ${COMMON})
  add_test(NAME lammps.initial_overlap.np${np} COMMAND "${RUN}" overlap --np ${np} ${COMMON})
  list(APPEND LAMMPS_TESTS lammps.collision_energy.np${np} lammps.contact_count.np${np}
    lammps.contact_count_breakage.np${np} lammps.initial_overlap.np${np})
endforeach()
# The reference engine for the pellet drops: this build's, or the top-level build's
# (scripts/test builds build/ before build-lammps).
if(TARGET minidem)
  set(MINIDEM $<TARGET_FILE:minidem>)
else()
  set(MINIDEM "${DEMBREAK_ROOT}/build/examples/minidem" CACHE FILEPATH
    "minidem executable for the pellet-drop comparison")
endif()
add_test(NAME lammps.pellet_drops.np2
  COMMAND "${RUN}" pellets --np 2 --embed $<TARGET_FILE:dembreak_embed> --minidem "${MINIDEM}"
  ${COMMON})
list(APPEND LAMMPS_TESTS lammps.pellet_drops.np2)
add_test(NAME lammps.restart.np2 COMMAND "${RUN}" restart --np 2 ${COMMON})
list(APPEND LAMMPS_TESTS lammps.restart.np2)
# A restart with a breakage queued and compression strokes open: the event log of one run; the
# file of 2 ranks read on 1 too (the ranks' model states merged).
add_test(NAME lammps.restart_awkward.np1 COMMAND "${RUN}" awkward --np 1 ${COMMON})
add_test(NAME lammps.restart_awkward.np2 COMMAND "${RUN}" awkward --np 2 ${COMMON})
add_test(NAME lammps.restart_awkward.np2to1 COMMAND "${RUN}" awkward --np 2 --read-np 1 ${COMMON})
list(APPEND LAMMPS_TESTS lammps.restart_awkward.np1 lammps.restart_awkward.np2
  lammps.restart_awkward.np2to1)
add_test(NAME lammps.impactor_ranks COMMAND "${RUN}" impactor --np-list 1 2 ${COMMON})
list(APPEND LAMMPS_TESTS lammps.impactor_ranks)
# The proposed settings of SPEC §7 and §10 (family rule weighted, trigger end_of_loading).
add_test(NAME lammps.impactor_ranks_proposed COMMAND "${RUN}" impactor --np-list 1 2
  --options "family_rule weighted compression_trigger end_of_loading" --compression ${COMMON})
list(APPEND LAMMPS_TESTS lammps.impactor_ranks_proposed)
add_test(NAME lammps.impactor_ranks_to_finest COMMAND "${RUN}" impactor --np-list 1 2
  --options "mass_balance to_finest keep_surplus yes" ${COMMON})
list(APPEND LAMMPS_TESTS lammps.impactor_ranks_to_finest)
add_test(NAME lammps.breakage_ranks COMMAND "${RUN}" breakage --np-list 1 2 ${COMMON})
list(APPEND LAMMPS_TESTS lammps.breakage_ranks)
# The same physics in LAMMPS (1 and 2 ranks) and minidem: the event logs of a steel ball crushing
# three pellets (breakage, compression, siblings).
add_test(NAME lammps.same_physics_as_minidem
  COMMAND "${RUN}" engines --np-list 1 2 --minidem "${MINIDEM}" ${COMMON})
list(APPEND LAMMPS_TESTS lammps.same_physics_as_minidem)
# Moving walls of fix dembreak/wall against hand-computed velocities (tests/walls.py, scipy: the
# interpreter is Debian's).
if(NOT DEMBREAK_PYTHON3)
  find_program(DEMBREAK_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
endif()
set(WALLS "${DEMBREAK_PYTHON3}" "${TESTS}/walls.py")
add_test(NAME lammps.wall_rotating_plate COMMAND ${WALLS} plate ${COMMON})
add_test(NAME lammps.wall_swinging_plate COMMAND ${WALLS} swing --np-list 1 2 ${COMMON})
add_test(NAME lammps.wall_rotating_drum COMMAND ${WALLS} drum ${COMMON})
add_test(NAME lammps.wall_power COMMAND ${WALLS} power ${COMMON})
add_test(NAME lammps.wall_bad_input COMMAND ${WALLS} errors ${COMMON})
add_test(NAME lammps.wall_restart COMMAND ${WALLS} restart --np-list 1 2 ${COMMON})
list(APPEND LAMMPS_TESTS lammps.wall_rotating_plate lammps.wall_swinging_plate
  lammps.wall_rotating_drum lammps.wall_power lammps.wall_bad_input lammps.wall_restart)
# Feed and discharge (tests/flow.py): a chute on 1 and 2 ranks, the ledger closed, the same product.
add_test(NAME lammps.flow_chute COMMAND "${DEMBREAK_PYTHON3}" "${TESTS}/flow.py" chute --np-list 1 2
  ${COMMON})
# integrations/lammps/run-jaw, 0.3 s of the jaw crusher on 2 ranks: the ledger and its files.
add_test(NAME lammps.jaw_short.np2 COMMAND "${DEMBREAK_PYTHON3}" "${TESTS}/flow.py" jaw --np 2
  ${COMMON})
# The chute split by write_restart / read_restart vs one run: the feed and the ledger go on.
add_test(NAME lammps.flow_restart COMMAND "${DEMBREAK_PYTHON3}" "${TESTS}/flow.py" restart
  --np-list 1 2 ${COMMON})
list(APPEND LAMMPS_TESTS lammps.flow_chute lammps.flow_restart lammps.jaw_short.np2)
# The jaw on 1 rank, 1 rank with atom sorting off and 2 ranks: the same breakages and final
# positions (order-independent sums and the canonical order of the contact events).
add_test(NAME lammps.jaw_orders COMMAND "${DEMBREAK_PYTHON3}" "${TESTS}/flow.py" orders ${COMMON})
list(APPEND LAMMPS_TESTS lammps.jaw_orders)
# integrations/lammps/compare-jaw on made-up runs: its errors, a jammed run, Welch's t.
add_test(NAME lammps.compare_jaw COMMAND "${DEMBREAK_PYTHON3}" "${TESTS}/compare_jaw.py")
list(APPEND LAMMPS_TESTS lammps.compare_jaw)
set_tests_properties(${LAMMPS_TESTS} PROPERTIES LABELS lammps TIMEOUT 300)
