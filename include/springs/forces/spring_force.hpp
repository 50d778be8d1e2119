#pragma once
/// \file spring_force.hpp
/// The damped spring force of Eq. (5), accumulated over a CSR SpringList, optionally on threads.

#include <springs/detail/spring_chunk.hpp>
#include <springs/detail/spring_diagonals.hpp>
#include <springs/detail/spring_force_cache.hpp>
#include <springs/detail/spring_partition.hpp>
#include <springs/detail/thread_pool.hpp>
#include <springs/energies.hpp>
#include <springs/particle_system.hpp>
#include <springs/spring_list.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

namespace springs {

/// Damped Hooke springs, Eq. (5):
///   f_ab = -[ ks (|r| - L) + kd (rdot . r)/|r| ] r/|r|,   r = x_a - x_b,  rdot = v_a - v_b,
/// and f_ba = -f_ab (Newton's third law). Energy 1/2 ks (|r| - L)^2 per spring.
/// A spring of zero length has no direction: the force is then NaN and the run stops there.
///
/// Kernels: a lattice-like list (few distinct b - a, e.g. every lattice of scenes/lattice.hpp)
/// is evaluated in diagonal form (detail::SpringDiagonals: four springs per AVX2 pack or two per
/// SSE2 pack, as compiled, computed and scattered in registers; runs of contiguous slots, or for
/// a system of at most one chunk a flat list of spring groups); any other list by the CSR kernel
/// below (chunks gathered through the indices).
/// Both are derived from `springs` on the first accumulate() and again whenever the thread count changes
/// or `springs` is assigned a list of another size or storage. After editing `springs` in place
/// (its topology, or its rest lengths, ks or kd, which the diagonal form copies) or copy-assigning
/// a list of the same size, call refresh().
///
/// Threads: `threads` is the most threads the force may use; it uses one per
/// `springs_per_thread` springs, between 1 and `threads` (active_threads()), so that a small
/// system never pays for a dispatch that costs more than its work (the default is the measured
/// cross-over, docs/performance.md; set springs_per_thread = 0 to use `threads` at every size).
/// With one active thread accumulate() runs on the caller; with more the work is split over a
/// persistent pool owned by this force: the diagonal kernel splits the rows of f into ranges on
/// its chunk grid, the CSR kernel its rows by spring counts (SpringPartition).
///
/// Determinism: every spring's force comes from one compiled loop per kernel, and each row of f
/// receives its contributions in the same order whatever the thread count, so the result is
/// bit-identical for 1, 2, ... threads (tests/forces/test_spring_kernel.cpp).
///
/// Leap-frog fuses its kick and drift with the diagonal kernel's pass over memory
/// (detail::fused_leapfrog_step, integrators/fused_step.hpp).
struct SpringForce {
  SpringList springs;  ///< the springs (CSR), setup data
  int threads = 1;     ///< most threads that accumulate the force, >= 1 (1: the calling thread only)
  /// Springs per active thread (see active_threads()); 0: always `threads`. The default is the
  /// 2-thread cross-over of the full step measured by benchmarks/throughput.cpp on a quiet
  /// machine (docs/performance.md): even at 3 906 springs, 1.34x faster at 39 402, so two
  /// threads from 20 000 springs.
  Index springs_per_thread = 10000;
  mutable detail::SpringForceCache cache;  ///< derived from springs and threads; see refresh()

  /// Forgets everything derived from `springs` (rebuilt on the next accumulate()).
  void refresh() const {
    cache.diagonals = detail::SpringDiagonals{};
    cache.prepared = false;
    cache.partition = detail::SpringPartition{};
  }

  /// Threads this force runs on: one per springs_per_thread springs, at least 1, at most `threads`.
  int active_threads() const {
    if (threads <= 1) return 1;
    if (springs_per_thread <= 0) return threads;
    return static_cast<int>(std::clamp<Index>(springs.size() / springs_per_thread, 1, threads));
  }

  /// f += spring forces at the system's x and v. Allocates nothing once the cache is built.
  /// Lattice-like lists (few distinct b - a) take the diagonal kernel (SpringDiagonals), any
  /// other list the CSR kernel; both for any thread count.
  template <int Dim>
  void accumulate(const ParticleSystem<Dim>& s, Matrix<Dim>& f) const {
    assert(springs.particle_count() == s.size() && f.rows() == s.size() && "springs built for another system");
    if (cache.prepare_diagonals<Dim>(springs)) {
      accumulate_diagonals(s, f);
      return;
    }
    const int parts = active_threads();
    if (parts <= 1) {
      accumulate_rows(s, f, 0, springs.particle_count());
      return;
    }
    if (!cache.partition.built_for(springs, parts)) cache.partition = detail::SpringPartition::build(springs, parts);
    detail::ThreadPool& pool = cache.pool_of(parts);
    const detail::SpringPartition& p = cache.partition;
    auto block = [&](int t) {
      const auto b = static_cast<std::size_t>(t);
      accumulate_incoming(s, f, p.incoming[b], p.incoming_from.data() + p.incoming_begin(b));
      accumulate_rows(s, f, p.first[b], p.first[b + 1]);
    };
    pool.run(block);
  }

  template <int Dim>
  void add_energy(const ParticleSystem<Dim>& s, Energies& e) const {
    e.spring += energy(s);
  }

  /// E_spring = sum 1/2 ks (|r| - L)^2 [energy].
  template <int Dim>
  double energy(const ParticleSystem<Dim>& s) const {
    double total = 0.0;
    for (Index a = 0; a < springs.particle_count(); ++a) {
      for (Index k = springs.offsets[a]; k < springs.offsets[a + 1]; ++k) {
        const double stretch = (s.x.row(a) - s.x.row(springs.other[k])).norm() - springs.rest_length[k];
        total += 0.5 * springs.ks[k] * stretch * stretch;
      }
    }
    return total;
  }

 private:
  /// The diagonal kernel; with threads the rows are split into ranges on its chunk grid, one
  /// per thread (detail::SpringDiagonals::accumulate).
  template <int Dim>
  void accumulate_diagonals(const ParticleSystem<Dim>& s, Matrix<Dim>& f) const {
    const auto& diag = cache.diagonals;
    const double* x = s.x.data();
    const double* v = s.v.data();
    const Index n = s.size();
    const int parts = active_threads();
    if (parts == 1) {
      diag.accumulate<Dim>(x, v, f.data(), 0, n);
      return;
    }
    auto block = [&](int t) { diag.accumulate<Dim>(x, v, f.data(), detail::diagonal_range_bound(n, t, parts), detail::diagonal_range_bound(n, t + 1, parts)); };
    cache.pool_of(parts).run(block);
  }

  /// The springs of rows [begin, end), in index order: f_b -= f_ab where b is in [begin, end)
  /// too (a b beyond is another block's incoming spring), and f_a += sum of its row's f_ab once
  /// the row is done. Since every spring runs from a lower to a higher index, row a has by then
  /// received all its -f_ab, so each row of f sums its terms in the same order for any threads.
  template <int Dim>
  void accumulate_rows(const ParticleSystem<Dim>& s, Matrix<Dim>& f, Index begin, Index end) const {
    const double* x = s.x.data();
    const double* v = s.v.data();
    double* out = f.data();
    const Index* offsets = springs.offsets.data();
    const Index* other = springs.other.data();
    detail::SpringChunk<Dim> chunk;
    Index a = begin;      // row of the next spring to scatter
    Vector<Dim> fa = Vector<Dim>::Zero();  // its sum so far
    const Index last = offsets[end];
    for (Index k0 = offsets[begin]; k0 < last; k0 += detail::spring_chunk_size) {
      const int n = static_cast<int>(std::min<Index>(detail::spring_chunk_size, last - k0));
      Index row = a;
      for (int j = 0; j < n; ++j) {
        while (k0 + j >= offsets[row + 1]) ++row;
        chunk.load(j, row, other[k0 + j], x, v);
      }
      const int full = n / detail::spring_lane_block * detail::spring_lane_block;
      for (int j = full; j < n; ++j) chunk.load_parameters(j, k0 + j, springs);
      chunk.pad(n);
      const auto k = static_cast<std::size_t>(k0);
      chunk.compute(n, full, springs.rest_length.data() + k, springs.ks.data() + k, springs.kd.data() + k);
      for (int j = 0; j < n; ++j) {
        while (k0 + j >= offsets[a + 1]) {
          for (int d = 0; d < Dim; ++d) out[a * Dim + d] += fa[d];
          fa.setZero();
          ++a;
        }
        const Index b = other[k0 + j];
        for (int d = 0; d < Dim; ++d) fa[d] += chunk.force(j, d);
        if (b < end) {
          for (int d = 0; d < Dim; ++d) out[b * Dim + d] -= chunk.force(j, d);
        }
      }
    }
    for (; a < end; ++a) {
      for (int d = 0; d < Dim; ++d) out[a * Dim + d] += fa[d];
      fa.setZero();
    }
  }

  /// f_b -= f_ab for the incoming springs `list` (first particles `from`), in order.
  template <int Dim>
  void accumulate_incoming(const ParticleSystem<Dim>& s, Matrix<Dim>& f, const std::vector<Index>& list,
                           const Index* from) const {
    const double* x = s.x.data();
    const double* v = s.v.data();
    double* out = f.data();
    detail::SpringChunk<Dim> chunk;
    const auto count = static_cast<Index>(list.size());
    for (Index q0 = 0; q0 < count; q0 += detail::spring_chunk_size) {
      const int n = static_cast<int>(std::min<Index>(detail::spring_chunk_size, count - q0));
      for (int j = 0; j < n; ++j) {
        const Index k = list[static_cast<std::size_t>(q0 + j)];
        chunk.load(j, from[q0 + j], springs.other[static_cast<std::size_t>(k)], x, v);
        chunk.load_parameters(j, k, springs);
      }
      chunk.pad(n);
      chunk.compute(n, 0, nullptr, nullptr, nullptr);
      for (int j = 0; j < n; ++j) {
        const Index b = springs.other[static_cast<std::size_t>(list[static_cast<std::size_t>(q0 + j)])];
        for (int d = 0; d < Dim; ++d) out[b * Dim + d] -= chunk.force(j, d);
      }
    }
  }
};

}  // namespace springs
