#pragma once
/// \file version.hpp
/// The library version (kept equal to project(VERSION) in CMakeLists.txt; a test checks it).

#define SPRINGS_VERSION_MAJOR 0
#define SPRINGS_VERSION_MINOR 1
#define SPRINGS_VERSION_PATCH 0

namespace springs {
inline constexpr const char* version = "0.1.0";
}  // namespace springs
