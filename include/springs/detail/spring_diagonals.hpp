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
#include <vector>

namespace springs::detail {

/// Every spring of a SpringList runs from a to b = a + delta with delta > 0. Diagonal g holds the
/// springs with one delta, with a slot for every a in [begin, end): slot j is the spring from
/// particle begin + j to begin + j + delta, or an empty slot (ks = kd = 0, rest length 0) where
/// there is none. A lattice has few deltas (4 in 2D, 13 in 3D) and few empty slots (its edges),
/// so its springs fit this form; build() declines a list that does not fit.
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
    std::vector<double> rest, ks, kd;      ///< per slot when not uniform; 0 in empty slots
    std::vector<double> empty;             ///< 1 for an empty slot, else 0 (keeps |r|^2 > 0 there)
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
  /// list has too many distinct deltas or too many empty slots.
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
    for (const auto& [delta, r] : ranges) {
      Diagonal g;
      g.delta = delta;
      g.begin = r.begin;
      g.end = r.end;
      const auto n = static_cast<std::size_t>(r.end - r.begin);
      g.rest.assign(n, 0.0);
      g.ks.assign(n, 0.0);
      g.kd.assign(n, 0.0);
      g.empty.assign(n, 1.0);
      slot_of[delta] = d.diagonals.size();
      d.diagonals.push_back(std::move(g));
    }
    for (Index a = 0; a < list.particle_count(); ++a) {
      for (Index k = list.offsets[a]; k < list.offsets[a + 1]; ++k) {
        Diagonal& g = d.diagonals[slot_of[list.other[k] - a]];
        const auto j = static_cast<std::size_t>(a - g.begin);
        g.rest[j] = list.rest_length[k];
        g.ks[j] = list.ks[k];
        g.kd[j] = list.kd[k];
        g.empty[j] = 0.0;
      }
    }
    // A diagonal whose springs all share their parameters keeps three numbers instead of three
    // arrays: less memory to stream per step.
    for (Diagonal& g : d.diagonals) {
      bool same = true;
      bool seen = false;
      for (std::size_t j = 0; j < g.empty.size() && same; ++j) {
        if (g.empty[j] != 0.0) continue;
        if (!seen) {
          g.rest_u = g.rest[j];
          g.ks_u = g.ks[j];
          g.kd_u = g.kd[j];
          seen = true;
        }
        same = g.rest[j] == g.rest_u && g.ks[j] == g.ks_u && g.kd[j] == g.kd_u;
      }
      if (same) {
        g.uniform = true;
        g.rest.clear();
        g.ks.clear();
        g.kd.clear();
        g.rest.shrink_to_fit();
        g.ks.shrink_to_fit();
        g.kd.shrink_to_fit();
      }
    }
    return d;
  }

  /// Particles per chunk: every diagonal is evaluated for one chunk of first particles before
  /// the next chunk, so x and v are read from memory once per step, not once per diagonal.
  static constexpr int chunk = 256;

  /// The springs of every diagonal whose first particle is in [lo, hi), chunk by chunk, in
  /// three passes per diagonal: separations, |r|^2 and rdot . r (plain loops the compiler
  /// vectorises); then
  ///   c = (ks L |r| - kd rdot . r) / |r|^2 - ks   (= the c above, with one square root and one
  ///                                                 divide per slot, one Eigen expression);
  /// then sink(g, a0, n, c, r) with the first particle a0 of the n slots. An empty slot adds 1 to
  /// |r|^2, so it never divides by zero, and gets c = 0.
  template <int Dim, class Sink>
  void compute(Index lo, Index hi, const double* x, const double* v, Sink&& sink) const {
    using Lane = Eigen::Array<double, chunk, 1>;
    Lane r[Dim], length2, rate, c;
    for (Index c0 = lo; c0 < hi; c0 += chunk) {
      const Index c1 = std::min<Index>(c0 + chunk, hi);
      for (const Diagonal& g : diagonals) {
        const Index a0 = std::max(c0, g.begin), a1 = std::min(c1, g.end);
        if (a0 >= a1) continue;
        const int n = static_cast<int>(a1 - a0);
        const auto slot = static_cast<std::size_t>(a0 - g.begin);
        const double* xa = x + a0 * Dim;
        const double* xb = xa + g.delta * Dim;
        const double* va = v + a0 * Dim;
        const double* vb = va + g.delta * Dim;
        const double* empty = g.empty.data() + slot;
        for (int j = 0; j < n; ++j) {
          double l2 = empty[j], dot = 0.0;
          for (int d = 0; d < Dim; ++d) {
            const double rd = xa[j * Dim + d] - xb[j * Dim + d];
            r[d][j] = rd;
            l2 += rd * rd;
            dot += rd * (va[j * Dim + d] - vb[j * Dim + d]);
          }
          length2[j] = l2;
          rate[j] = dot;
        }
        // Fixed-size lanes written through head(n): no allocation, vectorised with a tail.
        if (g.uniform) {
          const Eigen::Map<const Eigen::ArrayXd> is_empty(empty, n);
          c.head(n) = ((g.ks_u * g.rest_u * length2.head(n).sqrt() - g.kd_u * rate.head(n)) / length2.head(n) - g.ks_u) *
                      (1.0 - is_empty);
        } else {
          const Eigen::Map<const Eigen::ArrayXd> rest(g.rest.data() + slot, n), ks(g.ks.data() + slot, n),
              kd(g.kd.data() + slot, n);
          c.head(n) = (ks * rest * length2.head(n).sqrt() - kd * rate.head(n)) / length2.head(n) - ks;
        }
        sink(g, a0, n, c, r);
      }
    }
  }

  /// Particles [lo, hi) of f: f_i += sum over diagonals, in order, of F_{i} - F_{i - delta}
  /// (each where its slot exists). F is kept in `ring`, a window of `window` first particles per
  /// diagonal (see prepare): chunk by chunk the slots of the chunk are computed and its particles
  /// gathered while their F is still in cache. The window must also hold the slots up to
  /// max_delta before lo, so they are computed first (a thread recomputes the few slots that the
  /// previous thread's range computes too: the same bits).
  template <int Dim>
  void accumulate(const double* x, const double* v, double* f, Index lo, Index hi, double* ring) const {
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
    // f_i (+/-)= F_{i - shift} for i in [i0, i1), reading the window with wrap-around.
    auto add = [&](double* fi, const double* base, Index i0, Index i1, Index shift, double sign) {
      for (Index i = i0; i < i1;) {
        const Index pos = (i - shift) & mask;
        const Index run = std::min<Index>(i1 - i, window - pos);
        const double* in = base + pos * Dim;
        double* out = fi + i * Dim;
        for (Index j = 0; j < run * Dim; ++j) out[j] += sign * in[j];
        i += run;
      }
    };
    compute<Dim>(std::max<Index>(0, lo - max_delta), lo, x, v, store);
    for (Index c0 = lo; c0 < hi; c0 += chunk) {
      const Index c1 = std::min<Index>(c0 + chunk, hi);
      compute<Dim>(c0, c1, x, v, store);
      for (const Diagonal& g : diagonals) {
        const double* base = ring + static_cast<std::size_t>(&g - diagonals.data()) * stride;
        add(f, base, std::max(c0, g.begin), std::min(c1, g.end), 0, 1.0);
        add(f, base, std::max(c0, g.begin + g.delta), std::min(c1, g.end + g.delta), g.delta, -1.0);
      }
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
