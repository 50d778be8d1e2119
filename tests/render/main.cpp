// Catch2 main for test_render, so that the rendering tests build on their own.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
