#pragma once
/// \file image.hpp
/// Image: an 8-bit RGB raster, row 0 at the top.

#include <springs/render/colour.hpp>

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace springs::render {

/// A width x height raster of 8-bit sRGB pixels, stored row by row from the top row down, three
/// bytes (red, green, blue) per pixel with no padding: the layout PNG rows use.
class Image {
 public:
  Image() = default;

  /// A width x height image [pixels] filled with `fill`.
  Image(int width, int height, Colour fill = Colour{}) { resize(width, height, fill); }

  /// Resizes to width x height [pixels] and fills with `fill`; keeps the buffer's capacity, so a
  /// reused image does not allocate once it has reached its largest size.
  void resize(int width, int height, Colour fill = Colour{}) {
    if (width < 0 || height < 0) {
      throw std::invalid_argument("image size must be non-negative, got " + std::to_string(width) + " x " +
                                  std::to_string(height));
    }
    width_ = width;
    height_ = height;
    pixels_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * channels);
    for (std::size_t i = 0; i < pixels_.size(); i += channels) {
      pixels_[i] = fill.red;
      pixels_[i + 1] = fill.green;
      pixels_[i + 2] = fill.blue;
    }
  }

  static constexpr int channels = 3;  ///< bytes per pixel: red, green, blue

  int width() const { return width_; }    ///< [pixels]
  int height() const { return height_; }  ///< [pixels]
  bool empty() const { return pixels_.empty(); }

  /// Bytes per row [bytes].
  std::size_t stride() const { return static_cast<std::size_t>(width_) * channels; }

  /// Colour of the pixel in `column` (0 = left) and `row` (0 = top).
  Colour pixel(int column, int row) const {
    const std::uint8_t* p = address(column, row);
    return Colour{p[0], p[1], p[2]};
  }

  void set_pixel(int column, int row, Colour colour) {
    std::uint8_t* p = address(column, row);
    p[0] = colour.red;
    p[1] = colour.green;
    p[2] = colour.blue;
  }

  /// The first byte of `row` (0 = top).
  std::uint8_t* row_data(int row) { return pixels_.data() + static_cast<std::size_t>(row) * stride(); }
  const std::uint8_t* row_data(int row) const { return pixels_.data() + static_cast<std::size_t>(row) * stride(); }

  std::uint8_t* data() { return pixels_.data(); }
  const std::uint8_t* data() const { return pixels_.data(); }
  std::size_t size_bytes() const { return pixels_.size(); }

  friend bool operator==(const Image& a, const Image& b) {
    return a.width_ == b.width_ && a.height_ == b.height_ && a.pixels_ == b.pixels_;
  }
  friend bool operator!=(const Image& a, const Image& b) { return !(a == b); }

 private:
  std::uint8_t* address(int column, int row) {
    assert(column >= 0 && column < width_ && row >= 0 && row < height_ && "pixel outside the image");
    return pixels_.data() + static_cast<std::size_t>(row) * stride() + static_cast<std::size_t>(column) * channels;
  }
  const std::uint8_t* address(int column, int row) const {
    assert(column >= 0 && column < width_ && row >= 0 && row < height_ && "pixel outside the image");
    return pixels_.data() + static_cast<std::size_t>(row) * stride() + static_cast<std::size_t>(column) * channels;
  }

  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> pixels_;
};

}  // namespace springs::render
