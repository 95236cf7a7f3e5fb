find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(embed embed/embed.cpp)
target_link_libraries(embed PRIVATE
  dembreak::dembreak dembreak_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)

if(DEMBREAK_BUILD_TESTS)
  # The embedding example: 200 pellets dropped from 8 m, ten impacts; broken after the tenth in
  # [63, 118], the binomial range at two-sided 1e-4 of the exact fraction (tests/reference/
  # embed_bounds.py); then every squeezed column breaks ("loaded": 0).
  add_test(NAME examples.embed
    COMMAND embed --material "${CMAKE_CURRENT_SOURCE_DIR}/materials/iron_ore_pellet.json"
      --size 0.0106 --specific-energy 66.543192 --particles 200 --impacts 10 --seed 1)
  set(_tenth "\"impact\": 10, \"broken\": (6[3-9]|[7-9][0-9]|10[0-9]|11[0-8]), \"total\": 200}")
  set_tests_properties(examples.embed PROPERTIES LABELS examples
    PASS_REGULAR_EXPRESSION "${_tenth}.*\"loaded\": 0}")
endif()

# --- minidem: the reference DEM engine (examples/minidem, issue 5) ---------------------------
find_package(OpenMP REQUIRED)
add_library(minidem_engine INTERFACE)
target_include_directories(minidem_engine INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(minidem_engine INTERFACE
  dembreak::host nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
# GCC 12 reports a false -Wrestrict inside std::string's operator+ once dembreak/io/json.hpp is
# inlined at -O3 (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(minidem_engine INTERFACE -Wno-restrict)
endif()
# The contact law (contact_law::evaluate) runs on a batch of contacts in one loop that must
# vectorize: without errno (never read) a square root is one instruction, and without trapping
# math (no FP exception is ever unmasked) its selects become blends; neither changes a result.
# Without FMA contraction its AVX-512, AVX2 and x86-64 versions give the same bits.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(minidem_engine INTERFACE -fno-math-errno -fno-trapping-math -ffp-contract=off)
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
  # A plate (STL mesh) swinging about a pivot pushes spheres along a floor: its work is positive.
  add_test(NAME examples.minidem_swing
    COMMAND minidem run "${CMAKE_CURRENT_SOURCE_DIR}/scenarios/swing_plate.json"
      --out "${CMAKE_CURRENT_BINARY_DIR}/minidem_swing" --seed 1)
  set_tests_properties(examples.minidem_swing PROPERTIES LABELS "examples;minidem"
    PASS_REGULAR_EXPRESSION "\"name\":\"jaw\",\"work\":0\\.0[0-9]*[1-9]")
endif()

# The dissertation's verification cases (SPEC §12, label validation): each a minidem run (a test
# that sets up a fixture) and examples/validation/validate.py on its output. The counts are raised
# over the dissertation's for statistical power (IV.1: 1000 per set; IV.2: 2000 pellets per height;
# IV.3.2: 600 particles per energy).
if(DEMBREAK_BUILD_TESTS)
  set(validation_dir "${CMAKE_CURRENT_BINARY_DIR}/validation")
  set(validate "${CMAKE_CURRENT_SOURCE_DIR}/validation/validate.py")
  function(dembreak_validation_run name scenario)
    add_test(NAME validation.run.${name}
      COMMAND minidem run "${CMAKE_CURRENT_SOURCE_DIR}/scenarios/${scenario}.json"
        --out "${validation_dir}/${name}" ${ARGN})
    set_tests_properties(validation.run.${name} PROPERTIES LABELS validation
      FIXTURES_SETUP validation_${name})
  endfunction()
  dembreak_validation_run(fracture_energy fracture_energy)
  dembreak_validation_run(pellet_drops_8m pellet_drops_8m --set "/particles/0/counts=[50,40,1]")
  dembreak_validation_run(pellet_drops_4m2 pellet_drops_4m2 --set "/particles/0/counts=[50,40,1]")
  # The regime matrix (docs/validation.md), with the library's defaults. The drop-weight test,
  # 600 particles per energy; run.time 1 ms: every particle has broken by 0.62 ms at 0.25 kWh/t,
  # and the second millisecond only moves fragments.
  set(kwh_per_t 0.25 0.5 1.0)
  set(joules_per_kg 900 1800 3600) # 1 kWh/t = 3600 J/kg
  set(dwt_600 --set "/particles/0/counts=[30,20,1]" --set "/bounds/max=[4.5,3.0,0.3]"
    --set "/run/time=0.001")
  foreach(kwh joules IN ZIP_LISTS kwh_per_t joules_per_kg)
    dembreak_validation_run(dwt_${kwh} dwt
      --set "/particles/0/ball/specific_energy=${joules}" ${dwt_600})
    add_test(NAME validation.dwt_${kwh}
      COMMAND ${DEMBREAK_PYTHON3} ${validate} dwt "${validation_dir}/dwt_${kwh}")
    set_tests_properties(validation.dwt_${kwh} PROPERTIES LABELS validation
      FIXTURES_REQUIRED validation_dwt_${kwh})
  endforeach()
  # Slow single-particle compression between platens: 400 particles of each size at each speed,
  # each run with its own seed (independent Ef and families: the product check pools the runs);
  # after a 0.1 mm gap the platen travels 0.9 mm (20 mm particles) or 0.55 mm (10 mm), more than
  # the strongest particle needs, and the run lasts that long and 5 % more.
  set(slow_runs "")
  set(slow_seed 0)
  set(slow_time_20_0.01 0.105)
  set(slow_time_20_0.1 0.0105)
  set(slow_time_10_0.01 0.0683)
  set(slow_time_10_0.1 0.00683)
  foreach(speed 0.01 0.1)
    foreach(size 20 10)
      if(size EQUAL 20)
        set(geometry --set "/walls/1/travel=0.0009")
      else()
        set(geometry --set "/particles/0/radius=0.005" --set "/particles/0/spacing=0.015"
          --set "/particles/0/origin=[0.0075,0.0075,0]" --set "/walls/1/point=[0,0,0.0101]"
          --set "/walls/1/travel=0.00055")
      endif()
      set(name slow_${size}mm_${speed})
      math(EXPR slow_seed "${slow_seed} + 1")
      dembreak_validation_run(${name} slow_compression ${geometry} --seed ${slow_seed}
        --set "/walls/1/velocity=[0,0,-${speed}]" --set "/run/time=${slow_time_${size}_${speed}}")
      list(APPEND slow_runs ${name})
    endforeach()
  endforeach()
  list(TRANSFORM slow_runs PREPEND "${validation_dir}/" OUTPUT_VARIABLE slow_dirs)
  list(TRANSFORM slow_runs PREPEND "validation_" OUTPUT_VARIABLE slow_fixtures)
  add_test(NAME validation.slow_compression
    COMMAND ${DEMBREAK_PYTHON3} ${validate} slow_compression ${slow_dirs})
  set_tests_properties(validation.slow_compression PROPERTIES LABELS validation
    FIXTURES_REQUIRED "${slow_fixtures}")

  # The confined bed under the piston at 0.5 m/s (the scenario) and at 0.05 m/s from just above
  # the bed, 22 mm of travel (the first breakage comes after about 15 mm of compaction).
  dembreak_validation_run(bed_compression bed_compression)
  dembreak_validation_run(bed_compression_slow bed_compression --set "/walls/5/point=[0,0,0.0675]"
    --set "/walls/5/velocity=[0,0,-0.05]" --set "/walls/5/travel=0.022" --set "/run/time=0.44")
  foreach(bed bed_compression bed_compression_slow)
    add_test(NAME validation.${bed}
      COMMAND ${DEMBREAK_PYTHON3} ${validate} bed_compression "${validation_dir}/${bed}")
    set_tests_properties(validation.${bed} PROPERTIES LABELS validation
      FIXTURES_REQUIRED validation_${bed})
  endforeach()
  add_test(NAME validation.fracture_energy
    COMMAND ${DEMBREAK_PYTHON3} ${validate} fracture_energy "${validation_dir}/fracture_energy")
  add_test(NAME validation.pellet_drops
    COMMAND ${DEMBREAK_PYTHON3} ${validate} pellet_drops "${validation_dir}/pellet_drops_8m"
      "${validation_dir}/pellet_drops_4m2")
  set_tests_properties(validation.fracture_energy PROPERTIES LABELS validation
    FIXTURES_REQUIRED validation_fracture_energy)
  set_tests_properties(validation.pellet_drops PROPERTIES LABELS validation
    FIXTURES_REQUIRED "validation_pellet_drops_8m;validation_pellet_drops_4m2")
  # The laboratory jaw crusher (docs/jaw_crusher.md), shortened, at its closed-side setting of
  # 15 mm and at 10 mm (the fixed jaw 5 mm closer).
  set(jaw_short --set "/run/time=10")
  dembreak_validation_run(jaw_crusher jaw_crusher ${jaw_short})
  dembreak_validation_run(jaw_crusher_css10 jaw_crusher ${jaw_short}
    --set "/walls/0/point=[0.005,0,0]")
  add_test(NAME validation.jaw_crusher
    COMMAND ${DEMBREAK_PYTHON3} ${validate} jaw_crusher "${validation_dir}/jaw_crusher"
      "${validation_dir}/jaw_crusher_css10")
  set_tests_properties(validation.jaw_crusher PROPERTIES LABELS validation
    FIXTURES_REQUIRED "validation_jaw_crusher;validation_jaw_crusher_css10")
endif()
