#pragma once
/// \file spring_chunk.hpp
/// SpringChunk: a chunk of springs gathered from a CSR SpringList into small arrays, so that the
/// CSR kernel of SpringForce computes their forces, Eq. (5), in one vectorised pass.

#include <springs/spring_list.hpp>
#include <springs/types.hpp>

#include <Eigen/Core>

#include <cstddef>

namespace springs::detail {

/// Springs per chunk: the kernel gathers this many springs into small arrays, computes their
/// forces in one vectorised pass (packed square roots and divides) and scatters them.
constexpr int spring_chunk_size = 128;

/// Lanes per block of the vectorised pass: one AVX-512 register, four AVX or eight SSE ones.
constexpr int spring_lane_block = 8;

/// One chunk of springs, structure of arrays: separations r = x_a - x_b, relative velocities
/// rdot = v_a - v_b, and the result c with f_ab = c r. The parameters are read in place from the
/// SpringList when they are contiguous there, else gathered into rest, ks, kd.
template <int Dim>
struct SpringChunk {
  using Lane = Eigen::Array<double, spring_chunk_size, 1>;
  using Block = Eigen::Array<double, spring_lane_block, 1>;
  Lane r[Dim];
  Lane rdot[Dim];
  Lane rest, ks, kd;
  Lane c;

  /// Lanes [0, n) rounded up to whole blocks, so the vectorised pass has no scalar tail.
  static int padded(int n) { return (n + spring_lane_block - 1) / spring_lane_block * spring_lane_block; }

  /// Sets the separation and relative velocity of lane j to those of particles a and b.
  void load(int j, Index a, Index b, const double* x, const double* v) {
    for (int d = 0; d < Dim; ++d) {
      r[d][j] = x[a * Dim + d] - x[b * Dim + d];
      rdot[d][j] = v[a * Dim + d] - v[b * Dim + d];
    }
  }

  /// Copies the parameters of spring k into lane j.
  void load_parameters(int j, Index k, const SpringList& list) {
    const auto i = static_cast<std::size_t>(k);
    rest[j] = list.rest_length[i];
    ks[j] = list.ks[i];
    kd[j] = list.kd[i];
  }

  /// Fills lanes [n, padded(n)) with a unit spring at rest, so the pass over them raises no
  /// floating-point exception.
  void pad(int n) {
    for (int j = n; j < padded(n); ++j) {
      for (int d = 0; d < Dim; ++d) r[d][j] = d == 0 ? 1.0 : 0.0;
      for (int d = 0; d < Dim; ++d) rdot[d][j] = 0.0;
      rest[j] = ks[j] = kd[j] = 0.0;
    }
  }

  /// Eq. (5) per lane, with one square root and one divide:
  ///   f_ab = -[ ks (|r| - L) + kd (rdot . r)/|r| ] r/|r|  =  c r,
  ///   c = -[ ks (1 - L/|r|) + kd (rdot . r)/|r|^2 ].
  /// Lanes [0, padded(n)); lanes [0, full) take their parameters from rest_in, ks_in, kd_in, the
  /// others from the chunk's own arrays (pad(n) first). Kept out of line: every spring, whichever
  /// thread or pass handles it, goes through this one compiled loop, so the same inputs give the
  /// same bits.
  [[gnu::noinline]] void compute(int n, int full, const double* rest_in, const double* ks_in, const double* kd_in) {
    const int m = padded(n);
    for (int j = 0; j < m; j += spring_lane_block) {
      const bool in_place = j + spring_lane_block <= full;
      const Eigen::Map<const Block> L(in_place ? rest_in + j : rest.data() + j);
      const Eigen::Map<const Block> k_s(in_place ? ks_in + j : ks.data() + j);
      const Eigen::Map<const Block> k_d(in_place ? kd_in + j : kd.data() + j);
      Block length2 = r[0].template segment<spring_lane_block>(j).square();
      Block rate = r[0].template segment<spring_lane_block>(j) * rdot[0].template segment<spring_lane_block>(j);
      for (int d = 1; d < Dim; ++d) {
        length2 += r[d].template segment<spring_lane_block>(j).square();
        rate += r[d].template segment<spring_lane_block>(j) * rdot[d].template segment<spring_lane_block>(j);
      }
      const Block inverse_length = length2.sqrt().inverse();
      c.template segment<spring_lane_block>(j) = -(k_s * (1.0 - L * inverse_length) + k_d * rate * inverse_length.square());
    }
  }

  /// f_ab of lane j, component d.
  double force(int j, int d) const { return c[j] * r[d][j]; }
};

}  // namespace springs::detail
