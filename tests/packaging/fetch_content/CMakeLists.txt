# Consumes dembreak with FetchContent from a local checkout (no network):
#   cmake -DDEMBREAK_SOURCE_DIR=<dembreak checkout> [-DDEMBREAK_INSTALL=ON|OFF]
cmake_minimum_required(VERSION 3.20)
project(dembreak_fetch_content_consumer LANGUAGES CXX)

if(NOT DEMBREAK_SOURCE_DIR)
  message(FATAL_ERROR "set DEMBREAK_SOURCE_DIR to the dembreak source tree")
endif()

include(FetchContent)
FetchContent_Declare(dembreak SOURCE_DIR "${DEMBREAK_SOURCE_DIR}")
FetchContent_MakeAvailable(dembreak)

# As a subproject, dembreak must not build its own tests, benchmarks, examples or tools.
foreach(target IN ITEMS dembreak_doctest_main bench_core dembreak-calc)
  if(TARGET ${target})
    message(FATAL_ERROR "dembreak built its own target '${target}' as a subproject")
  endif()
endforeach()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dembreak::dembreak)
