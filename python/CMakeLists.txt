# The Python module `dembreak` (pybind11): the extension dembreak._core and the pure-Python
# package beside it, both in ${CMAKE_BINARY_DIR}/python/dembreak/, so that
# `PYTHONPATH=build/python /usr/bin/python3 -c "import dembreak"` works after a build.

# Debian's interpreter (the one with numpy and scipy), as for the Python checks of tests/.
find_program(DEMBREAK_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(DEMBREAK_PYTHON3 AND NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE "${DEMBREAK_PYTHON3}")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "dembreak: pybind11 not found (Debian: pybind11-dev), the Python module is skipped")
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)

set(DEMBREAK_PYTHON_DIR "${CMAKE_BINARY_DIR}/python/dembreak")

pybind11_add_module(dembreak_python MODULE NO_EXTRAS
  src/module.cpp
  src/options.cpp
  src/materials.cpp
  src/fracture_energy.cpp
  src/role_functions.cpp
  src/families.cpp
  src/breakage_model.cpp)
target_link_libraries(dembreak_python PRIVATE
  dembreak::dembreak dembreak_warnings nlohmann_json::nlohmann_json)
# GCC 12 reports a false -Wrestrict in std::string's operator+ at -O3 (GCC bug 105329).
target_compile_options(dembreak_python PRIVATE
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
set_target_properties(dembreak_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY "${DEMBREAK_PYTHON_DIR}")

# The pure-Python part, copied at every build so that edits reach build/python.
file(GLOB_RECURSE _dembreak_py_sources CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/dembreak/*.py" "${CMAKE_CURRENT_SOURCE_DIR}/dembreak/*.pyi"
  "${CMAKE_CURRENT_SOURCE_DIR}/dembreak/py.typed")
set(_dembreak_py_outputs)
foreach(source IN LISTS _dembreak_py_sources)
  file(RELATIVE_PATH relative "${CMAKE_CURRENT_SOURCE_DIR}/dembreak" "${source}")
  set(output "${DEMBREAK_PYTHON_DIR}/${relative}")
  add_custom_command(OUTPUT "${output}"
    COMMAND "${CMAKE_COMMAND}" -E copy "${source}" "${output}"
    DEPENDS "${source}" VERBATIM)
  list(APPEND _dembreak_py_outputs "${output}")
endforeach()
add_custom_target(dembreak_python_files ALL DEPENDS ${_dembreak_py_outputs})
add_dependencies(dembreak_python dembreak_python_files)

# --- tests: pytest from Debian, label "python" -------------------------------------------------

if(DEMBREAK_BUILD_TESTS AND DEMBREAK_PYTHON3)
  set(_dembreak_pytest_env
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    "DEMBREAK_MATERIALS=${PROJECT_SOURCE_DIR}/examples/materials")
  if(DEMBREAK_BUILD_TOOLS)
    list(APPEND _dembreak_pytest_env "DEMBREAK_CALC=$<TARGET_FILE:dembreak-calc>")
  endif()
  if(TARGET minidem)
    list(APPEND _dembreak_pytest_env "DEMBREAK_MINIDEM=$<TARGET_FILE:minidem>"
      "DEMBREAK_SCENARIOS=${PROJECT_SOURCE_DIR}/examples/scenarios")
  endif()
  foreach(name IN ITEMS module breakage_model virtual_tests calibrate cli)
    add_test(NAME python.${name}
      COMMAND "${DEMBREAK_PYTHON3}" -m pytest -q -p no:cacheprovider
        "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${name}.py")
    set_tests_properties(python.${name} PROPERTIES LABELS python
      ENVIRONMENT "${_dembreak_pytest_env}")
  endforeach()
endif()
