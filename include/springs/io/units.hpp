#pragma once
/// \file units.hpp
/// How a unit of a field table is written out: in the exercise's normalised units or in SI.
///
/// The field tables (describe.hpp) and the parameters spell a unit in dimension words:
/// "length", "time", "mass", "energy", "force" and their products ("force time/length",
/// "length/time^2"). The exercise works in normalised units (section 3: L = 1, m = 1, "we do not
/// bother what these units mean in reality"), except the gas and the marble, which it sets in SI.
/// A unit is therefore written for the run's unit system: normalised, the dimension words with
/// " (normalised)" after them, so that a header such as `t [time (normalised)]` says which
/// units it means; SI, each word replaced by its SI unit (`t [s]`, `kd [N s/m]`). A unit that
/// names no dimension word ("1", "Pa", "s" of wall-clock time, "particles") is written as it is.

#include <array>
#include <cctype>
#include <string>
#include <utility>

namespace springs::io {

enum class UnitSystem {
  normalised,  ///< the exercise's normalised units (exercises 1 to 4, bonus 1)
  si           ///< SI: m, s, kg, J, N (bonus 2 and 3)
};

/// The dimension words and their SI units.
inline const std::array<std::pair<const char*, const char*>, 5>& dimension_words() {
  static const std::array<std::pair<const char*, const char*>, 5> words{
      {{"length", "m"}, {"time", "s"}, {"mass", "kg"}, {"energy", "J"}, {"force", "N"}}};
  return words;
}

/// `unit` as the unit system writes it (see above).
inline std::string unit_label(const std::string& unit, UnitSystem system) {
  std::string out;
  bool dimensional = false;
  for (std::size_t i = 0; i < unit.size();) {
    if (!std::isalpha(static_cast<unsigned char>(unit[i]))) {
      out += unit[i++];
      continue;
    }
    std::size_t end = i;
    while (end < unit.size() && std::isalpha(static_cast<unsigned char>(unit[end]))) ++end;
    const std::string word = unit.substr(i, end - i);
    const char* si = nullptr;
    for (const auto& [name, symbol] : dimension_words()) {
      if (word == name) si = symbol;
    }
    dimensional = dimensional || si;
    out += si && system == UnitSystem::si ? std::string(si) : word;
    i = end;
  }
  return dimensional && system == UnitSystem::normalised ? out + " (normalised)" : out;
}

}  // namespace springs::io
