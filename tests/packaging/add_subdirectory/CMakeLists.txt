# Consumes dembreak's source tree: cmake -DDEMBREAK_SOURCE_DIR=<dembreak checkout>.
cmake_minimum_required(VERSION 3.20)
project(dembreak_add_subdirectory_consumer LANGUAGES CXX)

if(NOT DEMBREAK_SOURCE_DIR)
  message(FATAL_ERROR "set DEMBREAK_SOURCE_DIR to the dembreak source tree")
endif()
add_subdirectory("${DEMBREAK_SOURCE_DIR}" dembreak-build)

include("${CMAKE_CURRENT_LIST_DIR}/../subproject_consumer.cmake")
