find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(dembreak-calc dembreak_calc.cpp)
target_link_libraries(dembreak-calc PRIVATE
  dembreak::dembreak dembreak_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)

install(TARGETS dembreak-calc RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
