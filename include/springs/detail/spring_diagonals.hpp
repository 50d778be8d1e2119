#pragma once
/// \file spring_diagonals.hpp
/// SpringDiagonals: the springs of a lattice-like system stored by diagonal (the DIA format of
/// banded sparse matrices), so that the force kernel reads and writes contiguous rows instead of
/// gathering and scattering through indices.

#include <springs/detail/spring_pack.hpp>
#include <springs/spring_list.hpp>
#include <springs/types.hpp>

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
/// The kernel on this form (accumulate below), two slots of one diagonal at a time in one pack
/// of two doubles (SSE2: packed square root and divide), everything in registers:
///   r = x_a - x_{a+delta},  rdot = v_a - v_{a+delta},                     a = begin + j,
///   c = (ks L |r| - kd rdot . r)/|r|^2 - ks,   F = c r                    (Eq. 5,
///   f_ab = -[ks (|r| - L) + kd (rdot . r)/|r|] r/|r| = c r),
///   f_a += F,  f_{a+delta} -= F,
/// over precomputed runs of slots without holes, chunk by chunk of first particles (all
/// diagonals of a chunk before the next, so x, v and f stay in cache). Threads split the rows of
/// f into ranges on the chunk grid; each writes only its rows, and every row sums the same terms
/// in the same order whatever the split: the same bits for any number of threads.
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
  /// the next chunk, so x, v and f are read from memory once per step, not once per diagonal.
  /// Chunks lie on a grid of multiples of `chunk` from particle 0 whatever the thread split.
  static constexpr Index chunk = 256;

  /// A run of consecutive slots [begin, end) of one diagonal, within one chunk and without
  /// holes: the unit the kernel loops over, two slots at a time.
  struct Run {
    Index begin = 0, end = 0;
    std::size_t diagonal = 0;
  };
  std::vector<Run> runs;          ///< by chunk, then diagonal, then slot
  std::vector<std::size_t> chunk_runs;  ///< chunk c's runs are [chunk_runs[c], chunk_runs[c + 1])

  /// Derives the runs (set-up work done once, not per step or per diagonal and chunk) and
  /// max_delta.
  void prepare() {
    max_delta = 0;
    for (const Diagonal& g : diagonals) max_delta = std::max(max_delta, g.delta);
    const Index n = static_cast<Index>(particle_count) - 1;
    const Index chunks = (n + chunk - 1) / chunk;
    runs.clear();
    chunk_runs.assign(static_cast<std::size_t>(chunks) + 1, 0);
    for (Index c = 0; c < chunks; ++c) {
      const Index c0 = c * chunk, c1 = std::min(c0 + chunk, n);
      for (std::size_t index = 0; index < diagonals.size(); ++index) {
        const Diagonal& g = diagonals[index];
        Index a = std::max(c0, g.begin);
        const Index a1 = std::min(c1, g.end);
        auto hole = std::lower_bound(g.holes.begin(), g.holes.end(), a);
        while (a < a1) {
          const Index stop = hole != g.holes.end() && *hole < a1 ? *hole : a1;
          if (stop > a) runs.push_back(Run{a, stop, index});
          a = stop + 1;
          if (hole != g.holes.end() && *hole == stop) ++hole;
        }
      }
      chunk_runs[static_cast<std::size_t>(c) + 1] = runs.size();
    }
  }

  /// Does nothing: the hooks of a plain force evaluation.
  struct NoHook {
    void operator()(Index, Index) const {}
  };

  /// Rows [lo, hi) of f (lo a multiple of `chunk`, hi one or n) receive their springs:
  ///   for each chunk in order, each diagonal in order, each slot a of it in order:
  ///     f_a += F_a, f_{a+delta} -= F_a   (each where the row is in [lo, hi)),
  /// F_a = c r of the spring from a to a + delta (Eq. 5 as above, two slots per pack). Every
  /// spring goes through the same compiled code in the same lane whatever the thread split, and
  /// each row sums its terms in that one order, so any split gives the same bits. The chunks
  /// before lo (back to lo - max_delta - 1) are walked for the springs that end in [lo, hi);
  /// pairs that end before lo are skipped unread, so a thread reads x and v only in
  /// [lo - max_delta - 1, hi + max_delta].
  ///
  /// Hooks for a step fused with this pass (SpringForce::fused_leapfrog_step): before(c0, c1)
  /// runs before the springs of chunk [c0, c1) of [lo, hi) (which read and write rows up to
  /// c1 + max_delta), after(c0, c1) once the rows of the chunk have all their terms.
  template <int Dim, class Pack = SpringPack, class Before = NoHook, class After = NoHook>
  void accumulate(const double* x, const double* v, double* f, Index lo, Index hi, Before&& before = {},
                  After&& after = {}) const {
    if (hi <= lo) return;
    const Index first = std::max<Index>(0, lo - max_delta - 1) / chunk;
    for (Index c = first; c * chunk < hi; ++c) {
      const Index c0 = c * chunk, c1 = std::min(c0 + chunk, hi);
      const bool own = c0 >= lo;
      if (own) before(c0, c1);
      for (std::size_t k = chunk_runs[static_cast<std::size_t>(c)]; k < chunk_runs[static_cast<std::size_t>(c) + 1]; ++k) {
        const Run& run = runs[k];
        const Diagonal& g = diagonals[run.diagonal];
        if (!g.uniform) {
          springs_of_run<Dim, Pack, false, true>(g, run, x, v, f, lo, hi);
        } else if (g.kd_u != 0.0) {
          springs_of_run<Dim, Pack, true, true>(g, run, x, v, f, lo, hi);
        } else {
          springs_of_run<Dim, Pack, true, false>(g, run, x, v, f, lo, hi);
        }
      }
      if (own) after(c0, c1);
    }
  }

  Index max_delta = 0;  ///< largest delta of the diagonals

 private:
  /// The component lanes of r = p - q for the particles at p, p + Dim (pair) or at p alone
  /// (Single: both lanes the same particle): out[d] = [r_d of slot a, r_d of slot a + 1].
  template <int Dim, class Pack, bool Single>
  static void differences(const double* p, const double* q, Pack out[Dim]) {
    if constexpr (Dim == 2) {
      const Pack d0 = Pack::load(p) - Pack::load(q);
      const Pack d1 = Single ? d0 : Pack::load(p + 2) - Pack::load(q + 2);
      out[0] = Pack::low(d0, d1);
      out[1] = Pack::high(d0, d1);
    } else if constexpr (Single) {
      const Pack d0 = Pack::load(p) - Pack::load(q);  // [x y]
      out[0] = Pack::low(d0, d0);
      out[1] = Pack::high(d0, d0);
      out[2] = Pack::broadcast(p[2]) - Pack::broadcast(q[2]);
    } else {
      const Pack d0 = Pack::load(p) - Pack::load(q);          // [x0 y0]
      const Pack d1 = Pack::load(p + 2) - Pack::load(q + 2);  // [z0 x1]
      const Pack d2 = Pack::load(p + 4) - Pack::load(q + 4);  // [y1 z1]
      out[0] = Pack::mix(d0, d1);
      out[1] = Pack::cross(d0, d2);
      out[2] = Pack::mix(d1, d2);
    }
  }

  /// f_a += F (sign +1) or f_a -= F at the rows of slots a, a + 1 (a alone when Single), from
  /// the component lanes F[d]; the same additions as writing lane by lane.
  template <int Dim, class Pack, bool Single, bool Add>
  static void scatter(double* out, const Pack F[Dim]) {
    auto apply = [](double* p, Pack value) {
      const Pack now = Pack::load(p);
      (Add ? now + value : now - value).store(p);
    };
    if constexpr (Single) {
      const Pack row = Pack::low(F[0], F[1]);
      apply(out, row);
      if constexpr (Dim == 3) out[2] = Add ? out[2] + F[2].lane0() : out[2] - F[2].lane0();
    } else if constexpr (Dim == 2) {
      apply(out, Pack::low(F[0], F[1]));
      apply(out + 2, Pack::high(F[0], F[1]));
    } else {
      apply(out, Pack::low(F[0], F[1]));
      apply(out + 2, Pack::mix(F[2], F[0]));
      apply(out + 4, Pack::high(F[1], F[2]));
    }
  }

  /// The springs of one run, two slots per step and a last single slot when the run is odd:
  /// Eq. (5) as c = (ks L |r| - kd rdot . r)/|r|^2 - ks, F = c r (one packed square root and
  /// one packed divide per two springs). Uniform: the diagonal's shared parameters; Damped:
  /// kd != 0 (else v is not read: (ks L |r| - 0)/|r|^2 is the same number).
  template <int Dim, class Pack, bool Uniform, bool Damped>
  void springs_of_run(const Diagonal& g, const Run& run, const double* x, const double* v, double* f, Index lo,
                      Index hi) const {
    const Index delta = g.delta;
    Pack ks = Pack::broadcast(g.ks_u), ksl = Pack::broadcast(g.ks_u * g.rest_u), kd = Pack::broadcast(g.kd_u);
    auto pair = [&](Index a, auto single) {
      constexpr bool Single = decltype(single)::value;
      if constexpr (!Uniform) {
        const auto j = static_cast<std::size_t>(a - g.begin);
        if constexpr (Single) {
          ks = Pack::broadcast(g.ks[j]);
          ksl = ks * Pack::broadcast(g.rest[j]);
          kd = Pack::broadcast(g.kd[j]);
        } else {
          ks = Pack::load(g.ks.data() + j);
          ksl = ks * Pack::load(g.rest.data() + j);
          kd = Pack::load(g.kd.data() + j);
        }
      }
      Pack r[Dim];
      differences<Dim, Pack, Single>(x + a * Dim, x + (a + delta) * Dim, r);
      Pack length2 = r[0] * r[0];
      for (int d = 1; d < Dim; ++d) length2 = length2 + r[d] * r[d];
      Pack numerator = ksl * sqrt(length2);
      if constexpr (Damped) {
        Pack w[Dim];
        differences<Dim, Pack, Single>(v + a * Dim, v + (a + delta) * Dim, w);
        Pack rate = r[0] * w[0];
        for (int d = 1; d < Dim; ++d) rate = rate + r[d] * w[d];
        numerator = numerator - kd * rate;
      }
      const Pack c = numerator / length2 - ks;
      Pack F[Dim];
      for (int d = 0; d < Dim; ++d) F[d] = c * r[d];
      const Index b = a + delta, last = Single ? a : a + 1;
      if (a >= lo && last + delta < hi) {  // every row of the pair is this range's
        scatter<Dim, Pack, Single, true>(f + a * Dim, F);
        scatter<Dim, Pack, Single, false>(f + b * Dim, F);
        return;
      }
      // At the edge of the range: lane by lane, only the rows in [lo, hi), in the same order.
      double lanes[2][Dim];
      for (int d = 0; d < Dim; ++d) {
        lanes[0][d] = F[d].lane0();
        lanes[1][d] = F[d].lane1();
      }
      const int count = Single ? 1 : 2;
      for (int l = 0; l < count; ++l) {
        if (a + l >= lo && a + l < hi) {
          for (int d = 0; d < Dim; ++d) f[(a + l) * Dim + d] += lanes[l][d];
        }
      }
      for (int l = 0; l < count; ++l) {
        if (b + l >= lo && b + l < hi) {
          for (int d = 0; d < Dim; ++d) f[(b + l) * Dim + d] -= lanes[l][d];
        }
      }
    };
    Index a = run.begin;
    for (; a + 2 <= run.end; a += 2) {
      if (a + 1 + delta < lo) continue;  // ends before the range: not read
      pair(a, std::false_type{});
    }
    if (a < run.end && a + delta >= lo) pair(a, std::true_type{});
  }
};

}  // namespace springs::detail
