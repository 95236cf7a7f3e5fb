// The doctest runner shared by all unit tests (tests/CMakeLists.txt: dembreak_doctest_main).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
