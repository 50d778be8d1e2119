#pragma once
/// \file colour.hpp
/// Colour: an 8-bit sRGB triple, and the strain colour map used for springs.

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace springs::render {

/// An sRGB colour, 8 bits per channel (0 = none, 255 = full intensity).
struct Colour {
  std::uint8_t red = 0;
  std::uint8_t green = 0;
  std::uint8_t blue = 0;

  friend bool operator==(const Colour& a, const Colour& b) {
    return a.red == b.red && a.green == b.green && a.blue == b.blue;
  }
  friend bool operator!=(const Colour& a, const Colour& b) { return !(a == b); }
};

/// The colours springs draws with by default.
namespace colours {
inline constexpr Colour background{250, 250, 250};  ///< near-white page
inline constexpr Colour particle{30, 30, 36};       ///< near-black particle discs
inline constexpr Colour obstacle{150, 170, 190};    ///< grey-blue rigid circles and walls
inline constexpr Colour compressed{30, 80, 230};    ///< spring at or beyond -strain_saturation
inline constexpr Colour relaxed{185, 185, 185};     ///< spring at its rest length
inline constexpr Colour stretched{220, 30, 30};     ///< spring at or beyond +strain_saturation
}  // namespace colours

/// Strain magnitude at which the spring colour map saturates: 0.1 = 10 % [dimensionless].
inline constexpr double strain_saturation = 0.1;

/// Linear blend a + t (b - a) per channel, t in [0, 1], rounded to the nearest integer.
inline Colour mix(const Colour& a, const Colour& b, double t) {
  auto channel = [t](std::uint8_t from, std::uint8_t to) {
    return static_cast<std::uint8_t>(std::lround(from + t * (static_cast<double>(to) - from)));
  };
  return Colour{channel(a.red, b.red), channel(a.green, b.green), channel(a.blue, b.blue)};
}

/// Colour of a spring with strain (|r| - L) / L [dimensionless]: blue when compressed, light grey
/// at rest length, red when stretched, blended linearly and saturating at +-strain_saturation.
inline Colour strain_colour(double strain) {
  const double t = std::clamp(strain / strain_saturation, -1.0, 1.0);
  return t < 0.0 ? mix(colours::relaxed, colours::compressed, -t) : mix(colours::relaxed, colours::stretched, t);
}

}  // namespace springs::render
