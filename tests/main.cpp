// The Catch2 main of the springs test suite. Floating-point exceptions for invalid operations,
// division by zero and overflow are trapped (as Jolt's tests do), so a kernel that makes a NaN
// or an infinity fails its test at the operation that made it.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cfenv>

int main(int argc, char* argv[]) {
#if defined(__GLIBC__) && !defined(SPRINGS_NO_FP_TRAPS)
  feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
#endif
  return Catch::Session().run(argc, argv);
}
