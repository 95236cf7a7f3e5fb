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

include("${CMAKE_CURRENT_LIST_DIR}/../subproject_consumer.cmake")
