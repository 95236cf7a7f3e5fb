# Consumes dembreak's source tree: cmake -DDEMBREAK_SOURCE_DIR=<dembreak checkout>.
cmake_minimum_required(VERSION 3.20)
project(dembreak_add_subdirectory_consumer LANGUAGES CXX)

if(NOT DEMBREAK_SOURCE_DIR)
  message(FATAL_ERROR "set DEMBREAK_SOURCE_DIR to the dembreak source tree")
endif()
add_subdirectory("${DEMBREAK_SOURCE_DIR}" dembreak-build)

# As a subproject, dembreak must not build its own tests, benchmarks, examples or tools.
foreach(target IN ITEMS dembreak_doctest_main bench_core dembreak-calc)
  if(TARGET ${target})
    message(FATAL_ERROR "dembreak built its own target '${target}' as a subproject")
  endif()
endforeach()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dembreak::dembreak)
