#pragma once
/// \file spring_diagonals.hpp
/// SpringDiagonals: the springs of a lattice-like system stored by diagonal (the DIA format of
/// banded sparse matrices), so that the force kernel reads and writes contiguous rows instead of
/// gathering and scattering through indices.

#include <springs/spring_list.hpp>
#include <springs/types.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <map>
#include <type_traits>
#include <vector>

namespace springs::detail {

/// Every spring of a SpringList runs from a to b = a + delta with delta > 0. Diagonal g holds the
/// springs with one delta, with a slot for every a in [begin, end): slot j is the spring from
/// particle begin + j to begin + j + delta, or a hole (no spring there). A lattice has few deltas
/// (4 in 2D, 13 in 3D) and few holes (its edges), so its springs fit this form; build() declines
/// a list that does not fit.
///
/// The kernel on this form, for one diagonal (SoA chunks, so the arithmetic vectorises):
///   r_j = x_a - x_{a+delta},  rdot_j = v_a - v_{a+delta},           a = begin + j,
///   c_j = -[ ks_j (1 - L_j/|r_j|) + kd_j (rdot_j . r_j)/|r_j|^2 ],   F_j = c_j r_j   (Eq. 5,
///   f_ab = -[ks (|r| - L) + kd (rdot . r)/|r|] r/|r| = c r),
/// then each particle i gathers, diagonal by diagonal in a fixed order,
///   f_i += F_{i - begin} - F_{i - delta - begin}
/// (each term where its slot exists). Threads split the particles into ranges; no two write the
/// same row of f, and every row sums the same terms in the same order whatever the split: the
/// same bits for any number of threads.
struct SpringDiagonals {
  struct Diagonal {
    Index delta = 0;                       ///< b - a of its springs
    Index begin = 0, end = 0;              ///< slots are the first particles [begin, end)
    bool uniform = false;                  ///< every spring has rest_u, ks_u, kd_u (a plain lattice)
    double rest_u = 0.0, ks_u = 0.0, kd_u = 0.0;  ///< the shared parameters when uniform
    std::vector<double> rest, ks, kd;      ///< per slot when not uniform
    std::vector<Index> holes;              ///< first particles a of the empty slots, ascending
    Index size() const { return end - begin; }
  };

  std::vector<Diagonal> diagonals;  ///< in increasing delta

  // The list this was built from (see SpringForce::refresh).
  const Index* offsets_data = nullptr;
  const Index* other_data = nullptr;
  std::size_t particle_count = 0;
  std::size_t spring_count = 0;
  int dimension = 0;

  /// At most this many diagonals, and at most this many slots per spring: beyond them the
  /// general kernel is used.
  static constexpr std::size_t max_diagonals = 32;
  static constexpr double max_slots_per_spring = 1.5;

  bool usable() const { return !diagonals.empty(); }

  bool built_for(const SpringList& list, int dim) const {
    return dimension == dim && offsets_data == list.offsets.data() && other_data == list.other.data() &&
           particle_count == list.offsets.size() && spring_count == list.other.size();
  }

  /// The diagonal form of `list` for `dim`-dimensional particles; empty (not usable()) when the
  /// list has too many distinct deltas or too many holes.
  static SpringDiagonals build(const SpringList& list, int dim) {
    SpringDiagonals d;
    d.offsets_data = list.offsets.data();
    d.other_data = list.other.data();
    d.particle_count = list.offsets.size();
    d.spring_count = list.other.size();
    d.dimension = dim;
    if (list.empty()) return d;
    struct Range {
      Index begin, end;
    };
    std::map<Index, Range> ranges;
    for (Index a = 0; a < list.particle_count(); ++a) {
      for (Index k = list.offsets[a]; k < list.offsets[a + 1]; ++k) {
        const Index delta = list.other[k] - a;
        auto it = ranges.find(delta);
        if (it == ranges.end()) {
          if (ranges.size() == max_diagonals) return d;
          ranges.emplace(delta, Range{a, a + 1});
        } else {
          it->second.end = a + 1;  // rows are visited in increasing a
        }
      }
    }
    std::size_t slots = 0;
    for (const auto& [delta, r] : ranges) slots += static_cast<std::size_t>(r.end - r.begin);
    if (static_cast<double>(slots) > max_slots_per_spring * static_cast<double>(list.size()) + 64.0) return d;
    std::map<Index, std::size_t> slot_of;
    std::vector<std::vector<char>> filled;
    for (const auto& [delta, r] : ranges) {
      Diagonal g;
      g.delta = delta;
      g.begin = r.begin;
      g.end = r.end;
      const auto n = static_cast<std::size_t>(r.end - r.begin);
      g.rest.assign(n, 0.0);
      g.ks.assign(n, 0.0);
      g.kd.assign(n, 0.0);
      filled.emplace_back(n, 0);
      slot_of[delta] = d.diagonals.size();
      d.diagonals.push_back(std::move(g));
    }
    for (Index a = 0; a < list.particle_count(); ++a) {
      for (Index k = list.offsets[a]; k < list.offsets[a + 1]; ++k) {
        const std::size_t index = slot_of[list.other[k] - a];
        Diagonal& g = d.diagonals[index];
        const auto j = static_cast<std::size_t>(a - g.begin);
        g.rest[j] = list.rest_length[k];
        g.ks[j] = list.ks[k];
        g.kd[j] = list.kd[k];
        filled[index][j] = 1;
      }
    }
    // A diagonal whose springs all share their parameters keeps three numbers instead of three
    // arrays: less memory to stream per step.
    for (std::size_t index = 0; index < d.diagonals.size(); ++index) {
      Diagonal& g = d.diagonals[index];
      bool same = true;
      bool seen = false;
      for (std::size_t j = 0; j < filled[index].size(); ++j) {
        if (!filled[index][j]) {
          g.holes.push_back(g.begin + static_cast<Index>(j));
          continue;
        }
        if (!seen) {
          g.rest_u = g.rest[j];
          g.ks_u = g.ks[j];
          g.kd_u = g.kd[j];
          seen = true;
        }
        same = same && g.rest[j] == g.rest_u && g.ks[j] == g.ks_u && g.kd[j] == g.kd_u;
      }
      if (same) {
        g.uniform = true;
        g.rest = {};
        g.ks = {};
        g.kd = {};
      }
    }
    return d;
  }

  /// Particles per chunk: every diagonal is evaluated for one chunk of first particles before
  /// the next chunk, so x and v are read from memory once per step, not once per diagonal.
  static constexpr int chunk = 256;

  /// The springs of every diagonal whose first particle is in [c0, c1), c1 - c0 <= chunk: per
  /// diagonal one loop for the separations, |r|^2 and rdot . r (the compiler vectorises it), then
  ///   c = (ks L |r| - kd rdot . r) / |r|^2 - ks   (= the c above, with one square root and one
  ///                                                 divide per slot, one Eigen expression);
  /// then sink(g, a0, n, c, r) with the first particle a0 of the n slots. A hole gets |r|^2 = 1
  /// before the divide (so it never divides by zero) and c = 0 after it.
  template <int Dim, class Sink>
  void compute_chunk(Index c0, Index c1, const double* x, const double* v, Sink&& sink) const {
    using Lane = Eigen::Array<double, chunk, 1>;
    Lane r[Dim], length2, rate, c;
    for (const Diagonal& g : diagonals) {
      const Index a0 = std::max(c0, g.begin), a1 = std::min(c1, g.end);
      if (a0 >= a1) continue;
      const int n = static_cast<int>(a1 - a0);
      const double* xa = x + a0 * Dim;
      const double* xb = xa + g.delta * Dim;
      const double* va = v + a0 * Dim;
      const double* vb = va + g.delta * Dim;
      for (int j = 0; j < n; ++j) {
        double l2 = 0.0, dot = 0.0;
        for (int d = 0; d < Dim; ++d) {
          const double rd = xa[j * Dim + d] - xb[j * Dim + d];
          r[d][j] = rd;
          l2 += rd * rd;
          dot += rd * (va[j * Dim + d] - vb[j * Dim + d]);
        }
        length2[j] = l2;
        rate[j] = dot;
      }
      const auto first_hole = std::lower_bound(g.holes.begin(), g.holes.end(), a0);
      auto last_hole = first_hole;
      while (last_hole != g.holes.end() && *last_hole < a1) length2[static_cast<int>(*last_hole++ - a0)] = 1.0;
      // Fixed-size lanes written through head(n): no allocation, vectorised with a tail.
      if (g.uniform) {
        c.head(n) = (g.ks_u * g.rest_u * length2.head(n).sqrt() - g.kd_u * rate.head(n)) / length2.head(n) - g.ks_u;
      } else {
        const auto slot = static_cast<std::size_t>(a0 - g.begin);
        const Eigen::Map<const Eigen::ArrayXd> rest(g.rest.data() + slot, n), ks(g.ks.data() + slot, n),
            kd(g.kd.data() + slot, n);
        c.head(n) = (ks * rest * length2.head(n).sqrt() - kd * rate.head(n)) / length2.head(n) - ks;
      }
      for (auto h = first_hole; h != last_hole; ++h) c[static_cast<int>(*h - a0)] = 0.0;
      sink(g, a0, n, c, r);
    }
  }

  /// Does nothing: the hooks of a plain force evaluation.
  struct NoHook {
    void operator()(Index, Index) const {}
  };

  /// Particles [lo, hi) of f: f_i += sum over diagonals, in order, of F_{i} - F_{i - delta}
  /// (each where its slot exists). F is kept in `ring`, a window of `window` first particles per
  /// diagonal (see prepare): chunk by chunk the slots of the chunk are computed and its particles
  /// gathered while their F is still in cache. The window must also hold the slots up to
  /// max_delta before lo, so they are computed first (a thread recomputes the few slots that the
  /// previous thread's range computes too: the same bits).
  ///
  /// Hooks for a step fused with this pass (see integrators/leapfrog.hpp): before(c0, c1) runs
  /// before the slots of chunk [c0, c1) are computed, after(c0, c1) once its particles have
  /// their force. The chunks of [lo, hi) start at lo and take `chunk` particles each.
  template <int Dim, class Before = NoHook, class After = NoHook>
  void accumulate(const double* x, const double* v, double* f, Index lo, Index hi, double* ring, Before&& before = {},
                  After&& after = {}) const {
    const Index mask = window - 1;
    const std::size_t stride = static_cast<std::size_t>(window) * Dim;  // per diagonal
    auto store = [&](const Diagonal& g, Index a0, int n, const auto& c, const auto& r) {
      double* base = ring + static_cast<std::size_t>(&g - diagonals.data()) * stride;
      for (int j0 = 0; j0 < n;) {  // two contiguous runs where the window wraps
        const Index pos = (a0 + j0) & mask;
        const int run = static_cast<int>(std::min<Index>(n - j0, window - pos));
        double* out = base + pos * Dim;
        for (int j = 0; j < run; ++j) {
          for (int d = 0; d < Dim; ++d) out[j * Dim + d] = c[j0 + j] * r[d][j0 + j];
        }
        j0 += run;
      }
    };
    // f_i += F_{i - shift} (Subtract: -=) for i in [i0, i1), reading the window with wrap-around.
    auto add = [&](auto subtract, double* fi, const double* base, Index i0, Index i1, Index shift) {
      for (Index i = i0; i < i1;) {
        const Index pos = (i - shift) & mask;
        const Index run = std::min<Index>(i1 - i, window - pos);
        const double* __restrict in = base + pos * Dim;  // the window and f never overlap
        double* __restrict out = fi + i * Dim;
        if constexpr (decltype(subtract)::value) {
          for (Index j = 0; j < run * Dim; ++j) out[j] -= in[j];
        } else {
          for (Index j = 0; j < run * Dim; ++j) out[j] += in[j];
        }
        i += run;
      }
    };
    for (Index c0 = std::max<Index>(0, lo - max_delta); c0 < lo; c0 += chunk) {
      compute_chunk<Dim>(c0, std::min<Index>(c0 + chunk, lo), x, v, store);
    }
    for (Index c0 = lo; c0 < hi; c0 += chunk) {
      const Index c1 = std::min<Index>(c0 + chunk, hi);
      before(c0, c1);
      compute_chunk<Dim>(c0, c1, x, v, store);
      for (const Diagonal& g : diagonals) {
        const double* base = ring + static_cast<std::size_t>(&g - diagonals.data()) * stride;
        add(std::false_type{}, f, base, std::max(c0, g.begin), std::min(c1, g.end), 0);
        add(std::true_type{}, f, base, std::max(c0, g.begin + g.delta), std::min(c1, g.end + g.delta), g.delta);
      }
      after(c0, c1);
    }
  }

  /// Sizes the window: a power of two of at least max_delta + chunk first particles, so that
  /// the slots a chunk's particles read (back to max_delta before it) are still there. Returns the
  /// doubles of ring scratch one thread needs.
  std::size_t prepare() {
    max_delta = 0;
    for (const Diagonal& g : diagonals) max_delta = std::max(max_delta, g.delta);
    window = 1;
    while (window < max_delta + chunk) window *= 2;
    return diagonals.size() * static_cast<std::size_t>(window) * static_cast<std::size_t>(dimension);
  }

  Index max_delta = 0;  ///< largest delta of the diagonals
  Index window = 0;     ///< first particles held per diagonal in the ring, a power of two
};

}  // namespace springs::detail
