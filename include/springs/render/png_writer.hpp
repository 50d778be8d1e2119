#pragma once
/// \file png_writer.hpp
/// write_png / read_png: 8-bit RGB PNG files through libpng.

#include <springs/render/image.hpp>

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace springs::render {

/// zlib level write_png uses by default: 1 is the fastest level that still compresses; with no
/// row filter a 1280x720 frame encodes in about 10 ms, against about 50 ms with libpng's defaults.
inline constexpr int default_png_compression_level = 1;

namespace detail {

/// libpng reports errors through a callback that must not return; it copies the message here and
/// long-jumps back to the setjmp in encode_png / decode_png, which then throw a C++ exception from
/// ordinary code (never through libpng's C frames).
struct PngErrorMessage {
  char text[256] = {};
};

[[noreturn]] inline void png_error_callback(png_structp png, png_const_charp message) {
  auto* error = static_cast<PngErrorMessage*>(png_get_error_ptr(png));
  std::snprintf(error->text, sizeof error->text, "%s", message);
  png_longjmp(png, 1);
}

inline void png_warning_callback(png_structp, png_const_charp) {}

/// Encodes `image` into the open `file`; false (with `error` filled in) if libpng fails. Only plain
/// C data lives in this frame, so the longjmp skips no destructor.
inline bool encode_png(std::FILE* file, const Image& image, int compression_level, PngErrorMessage& error) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, png_error_callback, png_warning_callback);
  if (png == nullptr) {
    std::snprintf(error.text, sizeof error.text, "cannot create the libpng write structure");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(error.text, sizeof error.text, "cannot create the libpng info structure");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width()), static_cast<png_uint_32>(image.height()), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_set_compression_level(png, compression_level);
  png_write_info(png, info);
  for (int row = 0; row < image.height(); ++row) png_write_row(png, image.row_data(row));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

/// Decodes the PNG in the open `file` into `image`, converting any bit depth and colour type to
/// 8-bit RGB (alpha dropped); false (with `error` filled in) if libpng fails.
inline bool decode_png(std::FILE* file, Image& image, PngErrorMessage& error) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, png_error_callback, png_warning_callback);
  if (png == nullptr) {
    std::snprintf(error.text, sizeof error.text, "cannot create the libpng read structure");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    std::snprintf(error.text, sizeof error.text, "cannot create the libpng info structure");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, file);
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  image.resize(static_cast<int>(png_get_image_width(png, info)), static_cast<int>(png_get_image_height(png, info)));
  for (int row = 0; row < image.height(); ++row) png_read_row(png, image.row_data(row), nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace detail

/// Writes `image` to `path` as an 8-bit RGB PNG with zlib level `compression_level` (0 = store,
/// 9 = smallest) and no row filter. Throws std::runtime_error naming the path if the file cannot
/// be opened, encoded or closed (a full disk shows up at close).
inline void write_png(const std::string& path, const Image& image,
                      int compression_level = default_png_compression_level) {
  if (image.empty()) throw std::invalid_argument("write_png: image for '" + path + "' is empty");
  if (compression_level < 0 || compression_level > 9) {
    throw std::invalid_argument("write_png: compression level must be in [0, 9], got " +
                                std::to_string(compression_level));
  }
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) {
    throw std::runtime_error("write_png: cannot open '" + path + "' for writing: " + std::strerror(errno));
  }
  detail::PngErrorMessage error;
  errno = 0;
  const bool encoded = detail::encode_png(file, image, compression_level, error);
  const int encode_errno = errno;
  const bool closed = std::fclose(file) == 0;
  const int close_errno = errno;
  // A frame that could not be written whole is removed, so that no truncated PNG is left behind.
  if (!encoded || !closed) std::remove(path.c_str());
  if (!encoded) {
    throw std::runtime_error("write_png: cannot encode '" + path + "': " + error.text +
                             (encode_errno != 0 ? std::string(": ") + std::strerror(encode_errno) : std::string()));
  }
  if (!closed) throw std::runtime_error("write_png: cannot finish writing '" + path + "': " + std::strerror(close_errno));
}

/// Reads the PNG at `path` as 8-bit RGB. Throws std::runtime_error naming the path if the file
/// cannot be opened or is not a valid PNG.
inline Image read_png(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    throw std::runtime_error("read_png: cannot open '" + path + "' for reading: " + std::strerror(errno));
  }
  Image image;
  detail::PngErrorMessage error;
  const bool decoded = detail::decode_png(file, image, error);
  std::fclose(file);
  if (!decoded) throw std::runtime_error("read_png: cannot decode '" + path + "': " + error.text);
  return image;
}

}  // namespace springs::render
