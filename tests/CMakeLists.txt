find_package(doctest REQUIRED)

# --- unit tests: tests/<name>.cpp tests include/dembreak/<name>.hpp ---------------------------

add_library(dembreak_doctest_main STATIC doctest_main.cpp)
target_link_libraries(dembreak_doctest_main PUBLIC doctest::doctest PRIVATE dembreak_warnings)
target_compile_features(dembreak_doctest_main PUBLIC cxx_std_20)

# dembreak_add_unit_test(<name>): builds tests/<name>.cpp into test_<name>, registered with
# ctest as unit.<name> (label "unit"). Tests may #include "reference/....hpp".
function(dembreak_add_unit_test name)
  add_executable(test_${name} ${name}.cpp)
  target_include_directories(test_${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(test_${name} PRIVATE
    dembreak::dembreak dembreak_warnings dembreak_doctest_main nlohmann_json::nlohmann_json)
  add_test(NAME unit.${name} COMMAND test_${name})
  set_tests_properties(unit.${name} PROPERTIES LABELS unit)
endfunction()

find_package(nlohmann_json 3 REQUIRED)

foreach(name IN ITEMS material fracture_energy energy_split damage t10 appearance random families
    concepts breakage_model packing
    mass_balance io_options io_readers roles no_mass_made checkpoint)
  dembreak_add_unit_test(${name})
endforeach()
# GCC 12's false -Wrestrict in std::string's operator+ (bug 105329), as for minidem_engine.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(test_io_readers PRIVATE -Wno-restrict)
  target_compile_options(test_roles PRIVATE -Wno-restrict)
endif()

# --- every header of include/dembreak compiles on its own: one generated TU per header --------
# Built by the test unit.headers (the target is not part of `all`).
file(GLOB_RECURSE _dembreak_headers RELATIVE "${PROJECT_SOURCE_DIR}/include"
  CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/include/dembreak/*.hpp")
set(_dembreak_header_tus)
foreach(header IN LISTS _dembreak_headers)
  string(MAKE_C_IDENTIFIER "${header}" _tu)
  set(_tu "${CMAKE_CURRENT_BINARY_DIR}/headers/${_tu}.cpp")
  file(CONFIGURE OUTPUT "${_tu}" CONTENT "#include <${header}>\n")
  list(APPEND _dembreak_header_tus "${_tu}")
endforeach()
add_library(dembreak_headers OBJECT EXCLUDE_FROM_ALL ${_dembreak_header_tus})
target_link_libraries(dembreak_headers PRIVATE
  dembreak::host dembreak_warnings nlohmann_json::nlohmann_json)
# Only whether each header compiles alone: no optimisation needed.
target_compile_options(dembreak_headers PRIVATE -O0)
add_test(NAME unit.headers
  COMMAND "${CMAKE_COMMAND}" --build "${CMAKE_BINARY_DIR}" --target dembreak_headers)
set_tests_properties(unit.headers PROPERTIES LABELS unit)

# --- packaging tests: small consumer projects, label "packaging" ------------------------------

set(_dembreak_prefix "${CMAKE_BINARY_DIR}/packaging-prefix")
set(_dembreak_consumer_args
  "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
  "-DBUILD_TYPE=${CMAKE_BUILD_TYPE}")

add_test(NAME packaging.install
  COMMAND "${CMAKE_COMMAND}" --install "${CMAKE_BINARY_DIR}" --prefix "${_dembreak_prefix}")
set_tests_properties(packaging.install PROPERTIES
  LABELS packaging FIXTURES_SETUP dembreak_installed)

add_test(NAME packaging.find_package
  COMMAND "${CMAKE_COMMAND}" ${_dembreak_consumer_args}
    "-DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/packaging/find_package"
    "-DCONSUMER_BINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/packaging/find_package"
    "-DPREFIX_PATH=${_dembreak_prefix}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/packaging/run_consumer.cmake")
set_tests_properties(packaging.find_package PROPERTIES
  LABELS packaging FIXTURES_REQUIRED dembreak_installed)

add_test(NAME packaging.add_subdirectory
  COMMAND "${CMAKE_COMMAND}" ${_dembreak_consumer_args}
    "-DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/packaging/add_subdirectory"
    "-DCONSUMER_BINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/packaging/add_subdirectory"
    "-DDEMBREAK_SOURCE_DIR=${PROJECT_SOURCE_DIR}" -DEXPECT_INSTALLED=OFF
    -P "${CMAKE_CURRENT_SOURCE_DIR}/packaging/run_consumer.cmake")
set_tests_properties(packaging.add_subdirectory PROPERTIES LABELS packaging)

# FetchContent from this checkout; DEMBREAK_INSTALL off (the subproject default, and set
# explicitly here) installs nothing, on installs dembreak with the consumer.
foreach(_dembreak_install IN ITEMS OFF ON)
  set(_dembreak_dir fetch_content)
  if(_dembreak_install)
    set(_dembreak_dir fetch_content_install)
  endif()
  set(_dembreak_name packaging.${_dembreak_dir})
  add_test(NAME ${_dembreak_name}
    COMMAND "${CMAKE_COMMAND}" ${_dembreak_consumer_args}
      "-DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/packaging/fetch_content"
      "-DCONSUMER_BINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/packaging/${_dembreak_dir}"
      "-DDEMBREAK_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "-DDEMBREAK_INSTALL=${_dembreak_install}" "-DEXPECT_INSTALLED=${_dembreak_install}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/packaging/run_consumer.cmake")
  set_tests_properties(${_dembreak_name} PROPERTIES LABELS packaging)
endforeach()

# --- tools tests: dembreak-calc run as a process, label "tools" --------------------------------

# The top-level CMakeLists.txt adds tools/ after tests/, so `if(TARGET dembreak-calc)` is still
# false here; the option that adds tools/ says whether the target will exist.
if(DEMBREAK_BUILD_TOOLS OR TARGET dembreak-calc)
  add_executable(test_tools tools.cpp)
  add_dependencies(test_tools dembreak-calc)
  target_include_directories(test_tools PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(test_tools PRIVATE
    DEMBREAK_CALC="$<TARGET_FILE:dembreak-calc>"
    DEMBREAK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(test_tools PRIVATE
    dembreak_warnings dembreak_doctest_main nlohmann_json::nlohmann_json)
  add_test(NAME tools.dembreak_calc COMMAND test_tools)
  set_tests_properties(tools.dembreak_calc PROPERTIES LABELS tools)
endif()

# --- the benchmark scripts' tables (bench/minidem_vs_lammps.py and bench/scale.py --from-log),
# label "tools" ---------------------------------------------------------------------------------
if(DEMBREAK_PYTHON3)
  add_test(NAME tools.bench_tables
    COMMAND "${DEMBREAK_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/bench_tables.py")
  add_test(NAME tools.scale_tables
    COMMAND "${DEMBREAK_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/scale_tables.py")
  set_tests_properties(tools.bench_tables tools.scale_tables PROPERTIES LABELS tools)
endif()

# --- minidem physics tests: tests/minidem/<name>.cpp, label "minidem" (Release ctest only) ----
# minidem_engine (examples/CMakeLists.txt, added after tests/) gives the engine's include path,
# OpenMP and compiler options.
if(DEMBREAK_BUILD_EXAMPLES)
  foreach(name IN ITEMS balance contact_law engine scenario mesh checkpoint flow)
    add_executable(test_minidem_${name} minidem/${name}.cpp)
    target_compile_definitions(test_minidem_${name} PRIVATE
      MINIDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_libraries(test_minidem_${name} PRIVATE minidem_engine dembreak_warnings
      dembreak_doctest_main)
    add_test(NAME minidem.${name} COMMAND test_minidem_${name})
    set_tests_properties(minidem.${name} PROPERTIES LABELS minidem)
  endforeach()
  # minidem's command line, run as a process: errors exit 2 (tests/minidem/cli.sh).
  add_test(NAME minidem.cli
    COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/minidem/cli.sh" $<TARGET_FILE:minidem>
      "${PROJECT_SOURCE_DIR}")
  set_tests_properties(minidem.cli PROPERTIES LABELS minidem)
  # minidem resume: split runs and a SIGKILLed one give the same files (tests/minidem/resume.sh).
  add_test(NAME minidem.resume
    COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/minidem/resume.sh" $<TARGET_FILE:minidem>
      "${PROJECT_SOURCE_DIR}")
  set_tests_properties(minidem.resume PROPERTIES LABELS minidem)
  # Under ThreadSanitizer (DEMBREAK_SANITIZE_THREAD, scripts/test's build-tsan), label tsan: the
  # engine's test cases on 2 and 3 threads (several blocks, breakage, a swinging mesh); the
  # first report fails the test.
  if(DEMBREAK_SANITIZE_THREAD)
    foreach(name IN ITEMS engine mesh)
      add_test(NAME tsan.minidem_${name} COMMAND test_minidem_${name} "--test-case=*threads*")
    endforeach()
    set_tests_properties(tsan.minidem_engine tsan.minidem_mesh PROPERTIES
      LABELS tsan ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1 ignore_noninstrumented_modules=1")
  endif()
endif()

# --- host kit tests: tests/host/<name>.cpp, label "host" (Release ctest only) -----------------
# The contact benchmarks (Chung & Ooi 2011, SPEC §13) with minidem's floating-point options; the
# measured points go to contact_benchmarks.csv here (tools/plot_contact_benchmarks.py).
foreach(name IN ITEMS contact_benchmarks cylinder)
  add_executable(test_host_${name} host/${name}.cpp)
  target_include_directories(test_host_${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(test_host_${name} PRIVATE
    CONTACT_BENCHMARKS_CSV="${CMAKE_CURRENT_BINARY_DIR}/contact_benchmarks.csv")
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(test_host_${name} PRIVATE -fno-math-errno -fno-trapping-math
      -ffp-contract=off)
  endif()
  target_link_libraries(test_host_${name} PRIVATE dembreak::host dembreak_warnings
    dembreak_doctest_main)
  add_test(NAME host.${name} COMMAND test_host_${name})
  set_tests_properties(host.${name} PROPERTIES LABELS host)
endforeach()
