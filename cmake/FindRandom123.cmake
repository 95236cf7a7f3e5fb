# FindRandom123
# -------------
# Finds the header-only Random123 library (counter-based RNGs: Philox, Threefry).
#
# Result variables:  Random123_FOUND, Random123_INCLUDE_DIR
# Imported target:   Random123::Random123 (INTERFACE)
# Hint:              Random123_ROOT (the prefix holding include/Random123/philox.h)

find_path(Random123_INCLUDE_DIR NAMES Random123/philox.h)
mark_as_advanced(Random123_INCLUDE_DIR)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Random123 REQUIRED_VARS Random123_INCLUDE_DIR)

if(Random123_FOUND AND NOT TARGET Random123::Random123)
  add_library(Random123::Random123 INTERFACE IMPORTED)
  set_target_properties(Random123::Random123 PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${Random123_INCLUDE_DIR}")
endif()
