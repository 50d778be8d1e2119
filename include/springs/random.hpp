#pragma once
/// \file random.hpp
/// A seeded random generator whose output is the same on every platform and standard library.
///
/// std::uniform_real_distribution and std::normal_distribution are implementation-defined, so
/// the same seed would give different numbers with libstdc++ and libc++. Random draws here use
/// std::mt19937_64 (fully specified by the standard) with the conversions written out.

#include <cmath>
#include <cstdint>
#include <random>

namespace springs {

class Random {
 public:
  explicit Random(std::uint64_t seed = 1) : engine_(seed) {}

  void seed(std::uint64_t s) {
    engine_.seed(s);
    has_spare_ = false;
  }

  /// Uniform on [0, 1): the top 53 bits of one draw, scaled by 2^-53 (MATLAB's rand).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// Standard normal N(0, 1) by the Box-Muller transform (MATLAB's randn).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * 3.14159265358979323846 * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace springs
