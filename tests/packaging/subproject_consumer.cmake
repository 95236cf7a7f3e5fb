# What the add_subdirectory and FetchContent consumers share, included once dembreak is added:
# as a subproject, dembreak must not build its own tests, benchmarks, examples or tools; the
# consumer program links dembreak::dembreak.
foreach(target IN ITEMS dembreak_doctest_main bench_core dembreak-calc)
  if(TARGET ${target})
    message(FATAL_ERROR "dembreak built its own target '${target}' as a subproject")
  endif()
endforeach()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dembreak::dembreak)
