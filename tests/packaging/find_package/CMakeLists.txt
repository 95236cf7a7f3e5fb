# Consumes an installed dembreak: cmake -DCMAKE_PREFIX_PATH=<install prefix>.
cmake_minimum_required(VERSION 3.20)
project(dembreak_find_package_consumer LANGUAGES CXX)

find_package(dembreak CONFIG REQUIRED)

# The installed target must not impose the project's own warning flags on its users.
get_target_property(opts dembreak::dembreak INTERFACE_COMPILE_OPTIONS)
if(opts AND opts MATCHES "-Werror|-fsanitize")
  message(FATAL_ERROR "dembreak::dembreak carries project-only options: ${opts}")
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dembreak::dembreak)
