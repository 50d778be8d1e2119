// The library's version.
#include <springs/version.hpp>

#include <catch2/catch.hpp>

#include <string>

TEST_CASE("The library version matches the CMake project version", "[version]") {
  CHECK(std::string(springs::version) == SPRINGS_PROJECT_VERSION);
}
