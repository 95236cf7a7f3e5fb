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
  # The drop-weight test with the dissertation's 60 particles per energy: its deviation from the
  # theory (below) is far beyond the binomial noise of 60 particles, and 600 would take ~15 min.
  set(kwh_per_t 0.25 0.5 1.0)
  set(joules_per_kg 900 1800 3600) # 1 kWh/t = 3600 J/kg
  set(dwt_runs "")
  foreach(kwh joules IN ZIP_LISTS kwh_per_t joules_per_kg)
    foreach(trigger threshold end_of_loading)
      dembreak_validation_run(dwt_${kwh}_${trigger} dwt
        --set "/particles/0/ball/specific_energy=${joules}"
        --set "/breakage/compression_trigger=\"${trigger}\"")
      list(APPEND dwt_runs dwt_${kwh}_${trigger})
    endforeach()
  endforeach()
  dembreak_validation_run(dwt_1.0_fines_bank dwt --set "/breakage/mass_balance=\"fines_bank\"")
  list(APPEND dwt_runs dwt_1.0_fines_bank)
  # The two changes proposed to the SPEC (README): compression_trigger end_of_loading and
  # family_rule weighted (families.hpp), 600 particles per energy: every sieve, the ledger and,
  # with the fines bank at 1 kWh/t, the t10 within their bounds. run.time 1 ms instead of 2: every
  # particle has broken by 0.62 ms at 0.25 kWh/t (0.36 ms at 1 kWh/t), and the second
  # millisecond only moves fragments.
  set(dwt_proposed --set "/particles/0/counts=[30,20,1]" --set "/bounds/max=[4.5,3.0,0.3]"
    --set "/run/time=0.001" --set "/breakage/compression_trigger=\"end_of_loading\""
    --set "/breakage/family_rule=\"weighted\"")
  foreach(kwh joules IN ZIP_LISTS kwh_per_t joules_per_kg)
    dembreak_validation_run(dwt_${kwh}_proposed dwt
      --set "/particles/0/ball/specific_energy=${joules}" ${dwt_proposed})
    add_test(NAME validation.dwt_${kwh}_proposed
      COMMAND ${DEMBREAK_PYTHON3} ${validate} dwt "${validation_dir}/dwt_${kwh}_proposed")
    set_tests_properties(validation.dwt_${kwh}_proposed PROPERTIES LABELS validation
      FIXTURES_REQUIRED validation_dwt_${kwh}_proposed)
  endforeach()
  dembreak_validation_run(dwt_1.0_fines_bank_proposed dwt ${dwt_proposed}
    --set "/breakage/mass_balance=\"fines_bank\"")
  add_test(NAME validation.dwt_1.0_fines_bank_proposed
    COMMAND ${DEMBREAK_PYTHON3} ${validate} dwt "${validation_dir}/dwt_1.0_fines_bank_proposed")
  set_tests_properties(validation.dwt_1.0_fines_bank_proposed PROPERTIES LABELS validation
    FIXTURES_REQUIRED validation_dwt_1.0_fines_bank_proposed)

  dembreak_validation_run(bed_compression bed_compression)
  add_test(NAME validation.bed_compression
    COMMAND ${DEMBREAK_PYTHON3} ${validate} bed_compression "${validation_dir}/bed_compression")
  set_tests_properties(validation.bed_compression PROPERTIES LABELS validation
    FIXTURES_REQUIRED validation_bed_compression)
  add_test(NAME validation.fracture_energy
    COMMAND ${DEMBREAK_PYTHON3} ${validate} fracture_energy "${validation_dir}/fracture_energy")
  add_test(NAME validation.pellet_drops
    COMMAND ${DEMBREAK_PYTHON3} ${validate} pellet_drops "${validation_dir}/pellet_drops_8m"
      "${validation_dir}/pellet_drops_4m2")
  set_tests_properties(validation.fracture_energy PROPERTIES LABELS validation
    FIXTURES_REQUIRED validation_fracture_energy)
  set_tests_properties(validation.pellet_drops PROPERTIES LABELS validation
    FIXTURES_REQUIRED "validation_pellet_drops_8m;validation_pellet_drops_4m2")
  # The drop-weight test does not meet its bounds (README, "Reproducing the dissertation"):
  # validate.py exits with 3 when checks fail, and this test expects exactly that, so a crash
  # still fails it and a fix shows up as a failure to update.
  list(TRANSFORM dwt_runs PREPEND "${validation_dir}/" OUTPUT_VARIABLE dwt_dirs)
  list(TRANSFORM dwt_runs PREPEND "validation_" OUTPUT_VARIABLE dwt_fixtures)
  add_test(NAME validation.dwt_known_deviation
    COMMAND sh -c "python=$0 validate=$1; shift; \"$python\" \"$validate\" dwt \"$@\"; test $? -eq 3"
      ${DEMBREAK_PYTHON3} ${validate} ${dwt_dirs})
  set_tests_properties(validation.dwt_known_deviation PROPERTIES LABELS validation
    FIXTURES_REQUIRED "${dwt_fixtures}")
endif()
