#pragma once
/// \file run_deflate.hpp
/// run_deflate: a fast zlib stream (RFC 1950/1951) for images of flat colour, with matches only
/// against the previous pixel and the row above (the Adler-32 checksum from libdeflate).

#include <libdeflate.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace springs::render {

namespace detail {

/// Deflate's fixed Huffman codes (RFC 1951, 3.2.6) with the extra bits of each match length and
/// distance, bit-reversed so that they go straight into the LSB-first bit stream.
struct FixedDeflateCodes {
  struct Code {
    std::uint32_t bits = 0;   ///< code (reversed) followed by its extra bits
    std::uint32_t count = 0;  ///< number of bits
  };
  std::array<Code, 288> literal{};  ///< literal/length symbols 0..287 (no extra bits)
  std::array<Code, 259> length{};   ///< a match of length 3..258: symbol 257..285 with extra bits

  static std::uint32_t reversed(std::uint32_t code, std::uint32_t count) {
    std::uint32_t out = 0;
    for (std::uint32_t k = 0; k < count; ++k) out |= ((code >> k) & 1u) << (count - 1 - k);
    return out;
  }

  FixedDeflateCodes() {
    for (std::uint32_t s = 0; s < 288; ++s) {
      if (s < 144) literal[s] = {reversed(0x30 + s, 8), 8};
      else if (s < 256) literal[s] = {reversed(0x190 + s - 144, 9), 9};
      else if (s < 280) literal[s] = {reversed(s - 256, 7), 7};
      else literal[s] = {reversed(0xc0 + s - 280, 8), 8};
    }
    static constexpr std::uint32_t base[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                               31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
    static constexpr std::uint32_t extra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
    for (std::uint32_t n = 3; n <= 258; ++n) {
      std::uint32_t k = 28;
      while (base[k] > n) --k;
      const Code symbol = literal[257 + k];
      length[n] = {symbol.bits | ((n - base[k]) << symbol.count), symbol.count + extra[k]};
    }
  }

  /// The fixed code of distance d in [1, 32768]: 5-bit symbol and its extra bits.
  static Code distance(std::uint32_t d) {
    std::uint32_t symbol = 0, base = 1, extra = 0;
    // Distance symbols 0..3 have no extra bits; from 4 on, each pair doubles the span.
    while (true) {
      const std::uint32_t span = 1u << extra;
      if (d < base + span) break;
      base += span;
      ++symbol;
      if (symbol >= 4 && symbol % 2 == 0) ++extra;
    }
    return {reversed(symbol, 5) | ((d - base) << 5), 5 + extra};
  }
};

/// LSB-first bit stream into a byte buffer with room reserved in advance.
class BitWriter {
 public:
  explicit BitWriter(std::uint8_t* out) : out_(out) {}
  void put(std::uint32_t bits, std::uint32_t count) {
    buffer_ |= static_cast<std::uint64_t>(bits) << filled_;
    filled_ += count;
    while (filled_ >= 8) {
      *out_++ = static_cast<std::uint8_t>(buffer_);
      buffer_ >>= 8;
      filled_ -= 8;
    }
  }
  /// Pads the last byte with zero bits; returns one past the last byte written.
  std::uint8_t* finish() {
    if (filled_ > 0) put(0, 8 - filled_);
    return out_;
  }

 private:
  std::uint8_t* out_;
  std::uint64_t buffer_ = 0;
  std::uint32_t filled_ = 0;
};

/// How many of the first `limit` bytes at `a` and `b` agree: 8 bytes compared at a time.
inline std::size_t common_prefix(const std::uint8_t* a, const std::uint8_t* b, std::size_t limit) {
  std::size_t n = 0;
#if defined(__GNUC__) && defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  while (n + 8 <= limit) {
    std::uint64_t x, y;
    std::memcpy(&x, a + n, 8);
    std::memcpy(&y, b + n, 8);
    if (x != y) return n + static_cast<std::size_t>(__builtin_ctzll(x ^ y)) / 8;  // lowest byte first
    n += 8;
  }
#endif
  while (n < limit && a[n] == b[n]) ++n;
  return n;
}

}  // namespace detail

/// The largest size run_deflate() can produce for `size` input bytes: every byte a 9-bit literal,
/// plus the zlib header, the block's end and the checksum.
inline std::size_t run_deflate_bound(std::size_t size) { return size + size / 8 + 16; }

/// Compresses `size` bytes at `data` into `out` (at least run_deflate_bound(size) bytes) as one
/// zlib stream of one fixed-Huffman block; returns the bytes written. At each position the longer
/// of two matches is taken, against the data `pixel` bytes back (the previous pixel) and `row`
/// bytes back (the row above; 0 for none; at most 32768), if at least 3 bytes long, else one
/// literal. For frames of flat colour this finds almost every match a full search would, at a
/// fraction of the time: no hashing, each byte compared at most twice.
inline std::size_t run_deflate(const std::uint8_t* data, std::size_t size, std::size_t pixel, std::size_t row,
                               std::uint8_t* out) {
  static const detail::FixedDeflateCodes codes;
  const detail::FixedDeflateCodes::Code pixel_distance = detail::FixedDeflateCodes::distance(static_cast<std::uint32_t>(pixel));
  const detail::FixedDeflateCodes::Code row_distance =
      row > 0 ? detail::FixedDeflateCodes::distance(static_cast<std::uint32_t>(row)) : detail::FixedDeflateCodes::Code{};
  out[0] = 0x78;  // CMF: deflate, 32 KiB window
  out[1] = 0x01;  // FLG: (0x78 * 256 + 0x01) % 31 == 0, no dictionary, fastest
  detail::BitWriter bits(out + 2);
  bits.put(0x3, 3);  // BFINAL = 1, BTYPE = 01 (fixed Huffman codes)
  const auto match_length = [&](std::size_t at, std::size_t distance) {
    const std::size_t limit = size - at < 258 ? size - at : 258;
    return detail::common_prefix(data + at, data + at - distance, limit);
  };
  std::size_t at = 0;
  while (at < size) {
    std::size_t best = at >= pixel ? match_length(at, pixel) : 0;
    bool from_row = false;
    if (best < 258 && row > 0 && at >= row) {
      const std::size_t up = match_length(at, row);
      if (up > best) {
        best = up;
        from_row = true;
      }
    }
    if (best >= 3) {
      const auto& length = codes.length[best];
      bits.put(length.bits, length.count);
      const auto& distance = from_row ? row_distance : pixel_distance;
      bits.put(distance.bits, distance.count);
      at += best;
    } else {
      const auto& literal = codes.literal[data[at]];
      bits.put(literal.bits, literal.count);
      ++at;
    }
  }
  bits.put(codes.literal[256].bits, codes.literal[256].count);  // end of block
  std::uint8_t* end = bits.finish();
  const std::uint32_t adler = libdeflate_adler32(1, data, size);
  for (int shift = 24; shift >= 0; shift -= 8) *end++ = static_cast<std::uint8_t>(adler >> shift);
  return static_cast<std::size_t>(end - out);
}

}  // namespace springs::render
