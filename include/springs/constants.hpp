#pragma once
/// \file constants.hpp
/// Mathematical constants (C++17 has no std::numbers).

namespace springs {

inline constexpr double pi = 3.14159265358979323846;

}  // namespace springs
