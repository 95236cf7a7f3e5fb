# Configures, builds and runs one consumer project (tests/packaging/<kind>/).
#
#   cmake -DCONSUMER_SOURCE_DIR=... -DCONSUMER_BINARY_DIR=... -DCXX_COMPILER=...
#         [-DBUILD_TYPE=...] [-DPREFIX_PATH=...] [-DDEMBREAK_SOURCE_DIR=...]
#         -P run_consumer.cmake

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
