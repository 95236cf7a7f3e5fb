# Configures, builds and runs one consumer project (tests/packaging/<kind>/).
#
#   cmake -DCONSUMER_SOURCE_DIR=... -DCONSUMER_BINARY_DIR=... -DCXX_COMPILER=...
#         [-DBUILD_TYPE=...] [-DPREFIX_PATH=...] [-DDEMBREAK_SOURCE_DIR=...]
#         [-DDEMBREAK_INSTALL=ON|OFF] [-DEXPECT_INSTALLED=ON|OFF] -P run_consumer.cmake
#
# With EXPECT_INSTALLED set, the consumer is also installed into a scratch prefix, which must
# then hold dembreak's headers and package files (ON) or nothing at all (OFF).

foreach(var IN ITEMS CONSUMER_SOURCE_DIR CONSUMER_BINARY_DIR CXX_COMPILER)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_consumer.cmake: ${var} is not set")
  endif()
endforeach()

set(configure_args
  -S "${CONSUMER_SOURCE_DIR}" -B "${CONSUMER_BINARY_DIR}"
  "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
if(BUILD_TYPE)
  list(APPEND configure_args "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}")
endif()
if(PREFIX_PATH)
  list(APPEND configure_args "-DCMAKE_PREFIX_PATH=${PREFIX_PATH}")
endif()
if(DEMBREAK_SOURCE_DIR)
  list(APPEND configure_args "-DDEMBREAK_SOURCE_DIR=${DEMBREAK_SOURCE_DIR}")
endif()
if(DEFINED DEMBREAK_INSTALL)
  list(APPEND configure_args "-DDEMBREAK_INSTALL=${DEMBREAK_INSTALL}")
endif()

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer ${step} failed (${rc}): ${ARGN}")
  endif()
endfunction()

# Always start from a fresh tree so a stale cache cannot hide a packaging bug.
file(REMOVE_RECURSE "${CONSUMER_BINARY_DIR}")
run(configure "${CMAKE_COMMAND}" ${configure_args})
run(build "${CMAKE_COMMAND}" --build "${CONSUMER_BINARY_DIR}")
run(run "${CONSUMER_BINARY_DIR}/consumer")

if(DEFINED EXPECT_INSTALLED)
  set(prefix "${CONSUMER_BINARY_DIR}/install-check")
  run(install "${CMAKE_COMMAND}" --install "${CONSUMER_BINARY_DIR}" --prefix "${prefix}")
  file(GLOB_RECURSE installed LIST_DIRECTORIES false RELATIVE "${prefix}" "${prefix}/*")
  if(EXPECT_INSTALLED)
    foreach(wanted IN ITEMS "dembreak/dembreak.hpp" "dembreakConfig.cmake")
      set(found ${installed})
      list(FILTER found INCLUDE REGEX "${wanted}$")
      if(NOT found)
        message(FATAL_ERROR "consumer install: no ${wanted} in ${prefix}")
      endif()
    endforeach()
  elseif(installed)
    list(JOIN installed "\n  " shown)
    message(FATAL_ERROR "consumer install: dembreak installed files with DEMBREAK_INSTALL off:"
      "\n  ${shown}")
  endif()
endif()
