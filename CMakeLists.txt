cmake_minimum_required(VERSION 3.20...3.31)

# The version lives in the header, so that header-only users see the same number.
file(STRINGS include/dembreak/version.hpp _dembreak_version REGEX "version_(major|minor|patch) =")
string(REGEX REPLACE ".*major = ([0-9]+).*minor = ([0-9]+).*patch = ([0-9]+).*" "\\1.\\2.\\3"
  _dembreak_version "${_dembreak_version}")

project(dembreak VERSION ${_dembreak_version} LANGUAGES CXX
  DESCRIPTION "Header-only particle-breakage library for DEM codes")

# PROJECT_IS_TOP_LEVEL exists from CMake 3.21; define it for 3.20.
if(NOT DEFINED PROJECT_IS_TOP_LEVEL)
  if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
    set(PROJECT_IS_TOP_LEVEL ON)
  else()
    set(PROJECT_IS_TOP_LEVEL OFF)
  endif()
endif()

option(DEMBREAK_BUILD_TESTS "Build dembreak's unit and packaging tests" ${PROJECT_IS_TOP_LEVEL})
option(DEMBREAK_BUILD_BENCHMARKS "Build dembreak's benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(DEMBREAK_BUILD_EXAMPLES "Build dembreak's examples (minidem, embed)" ${PROJECT_IS_TOP_LEVEL})
option(DEMBREAK_BUILD_TOOLS "Build the dembreak-calc command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(DEMBREAK_INSTALL "Generate dembreak's install and export rules" ${PROJECT_IS_TOP_LEVEL})
option(DEMBREAK_BUILD_PYTHON "Build the Python module dembreak (python/; skipped without pybind11)"
  ${PROJECT_IS_TOP_LEVEL})
option(DEMBREAK_SANITIZE "Build dembreak's own targets with ASan+UBSan" OFF)
option(DEMBREAK_SANITIZE_THREAD
  "Build dembreak's own targets with ThreadSanitizer (clang; tests labelled tsan)" OFF)
option(DEMBREAK_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; label fuzz)" OFF)
option(DEMBREAK_BUILD_LAMMPS
  "Build the LAMMPS plugin (integrations/lammps; needs scripts/setup-lammps first)" OFF)

# dembreak's own targets are compiled as ISO C++20 (-std=c++20, not gnu++20).
if(PROJECT_IS_TOP_LEVEL AND NOT DEFINED CMAKE_CXX_EXTENSIONS)
  set(CMAKE_CXX_EXTENSIONS OFF)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(Random123 REQUIRED)

# --- the library ------------------------------------------------------------------------------

add_library(dembreak INTERFACE)
add_library(dembreak::dembreak ALIAS dembreak)
target_compile_features(dembreak INTERFACE cxx_std_20)
target_include_directories(dembreak INTERFACE
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(dembreak INTERFACE Eigen3::Eigen Boost::headers Random123::Random123)

# The host kit (include/dembreak/host: the SPEC §13 contact law for a host's force loop). Its
# batch law is an OpenMP simd loop (-fopenmp-simd: the pragma only, no runtime); it vectorizes
# only with -fno-math-errno -fno-trapping-math, and gives the same bits in every instruction-set
# version only with -ffp-contract=off, flags left to the host's own target (minidem sets them).
add_library(dembreak_host INTERFACE)
add_library(dembreak::host ALIAS dembreak_host)
set_target_properties(dembreak_host PROPERTIES EXPORT_NAME host)
target_link_libraries(dembreak_host INTERFACE dembreak::dembreak)
target_compile_options(dembreak_host INTERFACE
  "$<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang,AppleClang>:-fopenmp-simd>")

# --- options for dembreak's own targets only (never installed, never on dembreak) -------------

add_library(dembreak_sanitizers INTERFACE)
if(DEMBREAK_SANITIZE)
  set(_dembreak_sanitize_flags
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_compile_options(dembreak_sanitizers INTERFACE ${_dembreak_sanitize_flags})
  target_link_options(dembreak_sanitizers INTERFACE ${_dembreak_sanitize_flags})
endif()
# ThreadSanitizer sees OpenMP's barriers only through LLVM's libomp and its Archer tool, loaded
# by libomp when the program runs under TSan: clang only. Its warnings as for tests/fuzz (clang
# 14's `a & b ? x : y` warning, `omp simd` loops the sanitizer keeps from vectorizing).
if(DEMBREAK_SANITIZE_THREAD)
  if(DEMBREAK_SANITIZE OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DEMBREAK_SANITIZE_THREAD needs clang (-DCMAKE_CXX_COMPILER=clang++) "
      "and excludes DEMBREAK_SANITIZE")
  endif()
  target_compile_options(dembreak_sanitizers INTERFACE -fsanitize=thread -fno-omit-frame-pointer
    -Wno-bitwise-conditional-parentheses -Wno-pass-failed)
  target_link_options(dembreak_sanitizers INTERFACE -fsanitize=thread)
endif()

add_library(dembreak_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(dembreak_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)
elseif(MSVC)
  target_compile_options(dembreak_warnings INTERFACE /W4 /WX)
endif()
target_link_libraries(dembreak_warnings INTERFACE dembreak_sanitizers)

# --- subprojects ------------------------------------------------------------------------------

if(DEMBREAK_BUILD_TESTS)
  enable_testing()
  # The interpreter of the Python checks (tests/, examples/validation), Debian's own with numpy.
  find_program(DEMBREAK_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  add_subdirectory(tests)
endif()
if(DEMBREAK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(DEMBREAK_BUILD_EXAMPLES AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt")
  add_subdirectory(examples)
endif()
if(DEMBREAK_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(DEMBREAK_FUZZ) # after examples/: the harnesses use minidem_engine
  add_subdirectory(tests/fuzz)
endif()
if(DEMBREAK_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(DEMBREAK_BUILD_LAMMPS)
  add_subdirectory(integrations/lammps)
endif()

# --- install + export -------------------------------------------------------------------------

# Off by default when dembreak is a subproject (add_subdirectory, FetchContent).
if(DEMBREAK_INSTALL)
  set(DEMBREAK_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/dembreak"
    CACHE STRING "Where to install dembreak's CMake package files")

  install(DIRECTORY include/
    DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
    FILES_MATCHING PATTERN "*.hpp")
  install(TARGETS dembreak dembreak_host EXPORT dembreakTargets)
  install(EXPORT dembreakTargets
    NAMESPACE dembreak::
    DESTINATION "${DEMBREAK_INSTALL_CMAKEDIR}")

  configure_package_config_file(cmake/dembreakConfig.cmake.in
    "${CMAKE_CURRENT_BINARY_DIR}/dembreakConfig.cmake"
    INSTALL_DESTINATION "${DEMBREAK_INSTALL_CMAKEDIR}")
  write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/dembreakConfigVersion.cmake"
    COMPATIBILITY SameMajorVersion
    ARCH_INDEPENDENT)
  install(FILES
    "${CMAKE_CURRENT_BINARY_DIR}/dembreakConfig.cmake"
    "${CMAKE_CURRENT_BINARY_DIR}/dembreakConfigVersion.cmake"
    cmake/FindRandom123.cmake
    DESTINATION "${DEMBREAK_INSTALL_CMAKEDIR}")
  install(FILES LICENSE DESTINATION "${CMAKE_INSTALL_DATADIR}/doc/dembreak")
endif()
