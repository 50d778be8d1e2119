#pragma once
/// \file osmesa_context.hpp
/// OsmesaContext: an offscreen OpenGL context (Mesa's llvmpipe software rasteriser) that owns the
/// colour buffer it renders into.

#include <GL/osmesa.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace springs::render {

/// An OSMesa context with an RGBA8 colour buffer of width x height pixels and a depth buffer of
/// `depth_bits` bits (24 by default; 0 for none, which saves clearing it when drawing in 2D).
/// The context owns the colour buffer; after glFinish() it holds the rendered frame, four
/// bytes (red, green, blue, alpha) per pixel, row 0 at the bottom (OpenGL's convention).
///
/// Movable, not copyable. A context is current on at most one thread at a time; make_current()
/// binds it to the calling thread.
class OsmesaContext {
 public:
  static constexpr int channels = 4;  ///< bytes per pixel in the colour buffer: RGBA

  /// Creates the context and makes it current. Throws std::runtime_error if OSMesa cannot create
  /// it (for instance a Mesa built without OSMesa) or cannot bind the buffer.
  OsmesaContext(int width, int height, int depth_bits = 24) : width_(width), height_(height) {
    if (width <= 0 || height <= 0) {
      throw std::invalid_argument("OsmesaContext: size must be positive, got " + std::to_string(width) + " x " +
                                  std::to_string(height));
    }
    context_ = OSMesaCreateContextExt(OSMESA_RGBA, depth_bits, 0, 0, nullptr);
    if (context_ == nullptr) {
      throw std::runtime_error("OsmesaContext: OSMesaCreateContextExt(OSMESA_RGBA, depth " +
                               std::to_string(depth_bits) +
                               ") failed; is Mesa's OSMesa (libosmesa6) installed and working?");
    }
    buffer_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * channels, 0);
    try {
      make_current();
    } catch (...) {
      OSMesaDestroyContext(context_);
      throw;
    }
  }

  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  OsmesaContext(OsmesaContext&& other) noexcept
      : context_(std::exchange(other.context_, nullptr)),
        buffer_(std::move(other.buffer_)),
        width_(other.width_),
        height_(other.height_) {}

  OsmesaContext& operator=(OsmesaContext&& other) noexcept {
    if (this != &other) {
      release();
      context_ = std::exchange(other.context_, nullptr);
      buffer_ = std::move(other.buffer_);
      width_ = other.width_;
      height_ = other.height_;
    }
    return *this;
  }

  ~OsmesaContext() { release(); }

  /// Binds the context and its buffer to the calling thread, if not bound already (moving a
  /// vector keeps its storage, so a moved context stays bound to the same buffer).
  void make_current() {
    if (OSMesaGetCurrentContext() == context_) return;
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_)) {
      throw std::runtime_error("OsmesaContext: OSMesaMakeCurrent failed for a " + std::to_string(width_) + " x " +
                               std::to_string(height_) + " RGBA buffer");
    }
  }

  int width() const { return width_; }    ///< [pixels]
  int height() const { return height_; }  ///< [pixels]

  /// The colour buffer, RGBA8, row 0 at the bottom; complete after glFinish().
  const std::uint8_t* pixels() const { return buffer_.data(); }

 private:
  void release() {
    if (context_ == nullptr) return;
    if (OSMesaGetCurrentContext() == context_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(context_);
    context_ = nullptr;
  }

  OSMesaContext context_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace springs::render
