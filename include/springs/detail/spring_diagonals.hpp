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

  /// The small-system path (all particles in one chunk, e.g. the ex3 and ex4 objects): every
  /// spring listed with its parameters, two per entry, so the kernel is one loop without runs or
  /// per-diagonal set-up. Entries [0, shared_pairs) hold two springs of the same first particle
  /// (its row is read and written once for both); the rest pair the leftovers, and the last may
  /// hold one spring (lane 1 repeats lane 0).
  struct SlotPair {
    double ks[2], ksl[2], kd[2];  ///< ks, ks L, kd of the two springs
    Index a[2], b[2];             ///< their particles' first doubles in x, v, f (index times Dim)
  };
  std::vector<SlotPair> pairs;   ///< empty unless the system fits one chunk
  std::size_t shared_pairs = 0;  ///< entries whose two springs share a
  bool pairs_single = false;     ///< the last entry holds one spring
  bool pairs_damped = false;     ///< some spring has kd != 0
  bool pairs_same_k = false;     ///< every spring has ks = pairs_ks and kd = pairs_kd (only L varies)
  double pairs_ks = 0.0, pairs_kd = 0.0;

  /// Derives the runs and the small-system pairs (set-up work done once, not per step or per
  /// diagonal and chunk) and max_delta.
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
    pairs.clear();
    shared_pairs = 0;
    pairs_single = pairs_damped = pairs_same_k = false;
    if (chunks != 1) return;
    struct Slot {
      Index a, b;
      double ks, ksl, kd;
    };
    std::vector<Slot> slots;
    for (const Run& run : runs) {
      const Diagonal& g = diagonals[run.diagonal];
      for (Index a = run.begin; a < run.end; ++a) {
        const auto j = static_cast<std::size_t>(a - g.begin);
        const double ks = g.uniform ? g.ks_u : g.ks[j], rest = g.uniform ? g.rest_u : g.rest[j];
        const double kd = g.uniform ? g.kd_u : g.kd[j];
        slots.push_back(Slot{a * dimension, (a + g.delta) * dimension, ks, ks * rest, kd});
        pairs_damped = pairs_damped || kd != 0.0;
      }
    }
    std::stable_sort(slots.begin(), slots.end(), [](const Slot& p, const Slot& q) { return p.a < q.a; });
    auto add = [&](const Slot& s0, const Slot& s1) {
      pairs.push_back(SlotPair{{s0.ks, s1.ks}, {s0.ksl, s1.ksl}, {s0.kd, s1.kd}, {s0.a, s1.a}, {s0.b, s1.b}});
    };
    std::vector<Slot> leftovers;
    for (std::size_t k = 0; k < slots.size();) {
      std::size_t end = k;
      while (end < slots.size() && slots[end].a == slots[k].a) ++end;
      for (; k + 1 < end; k += 2) add(slots[k], slots[k + 1]);
      if (k < end) leftovers.push_back(slots[k++]);
    }
    shared_pairs = pairs.size();
    pairs_same_k = !slots.empty();
    for (const Slot& slot : slots) pairs_same_k = pairs_same_k && slot.ks == slots[0].ks && slot.kd == slots[0].kd;
    if (pairs_same_k) {
      pairs_ks = slots[0].ks;
      pairs_kd = slots[0].kd;
    }
    for (std::size_t k = 0; k + 1 < leftovers.size(); k += 2) add(leftovers[k], leftovers[k + 1]);
    if (leftovers.size() % 2 == 1) {
      add(leftovers.back(), leftovers.back());
      pairs_single = true;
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
    if (!pairs.empty()) {  // one chunk: the split puts every row in one range, [0, n)
      before(lo, hi);
      if (pairs_same_k) {
        if (pairs_damped) {
          springs_of_pairs<Dim, Pack, true, true>(x, v, f);
        } else {
          springs_of_pairs<Dim, Pack, false, true>(x, v, f);
        }
      } else {
        springs_of_pairs<Dim, Pack, true, false>(x, v, f);
      }
      after(lo, hi);
      return;
    }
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
  /// F = c r for the two springs in the lanes of r (separations) and w (relative velocities):
  /// Eq. (5) as c = (ks L |r| - kd rdot . r)/|r|^2 - ks (one packed square root and one packed
  /// divide per two springs). Damped: kd != 0 somewhere (else w is not read: (ks L |r| - 0)/|r|^2
  /// is the same number).
  template <int Dim, class Pack, bool Damped>
  [[gnu::always_inline]] static void spring_forces(const Pack r[Dim], const Pack w[Dim], Pack ks, Pack ksl, Pack kd, Pack F[Dim]) {
    Pack length2 = r[0] * r[0];
    for (int d = 1; d < Dim; ++d) length2 = length2 + r[d] * r[d];
    Pack numerator = ksl * sqrt(length2);
    if constexpr (Damped) {
      Pack rate = r[0] * w[0];
      for (int d = 1; d < Dim; ++d) rate = rate + r[d] * w[d];
      numerator = numerator - kd * rate;
    }
    const Pack c = numerator / length2 - ks;
    for (int d = 0; d < Dim; ++d) F[d] = c * r[d];
  }

  /// The component lanes of p_a - p_b for the two springs (a[0], b[0]) and (a[1], b[1]), given
  /// as offsets of their rows in p.
  template <int Dim, class Pack>
  [[gnu::always_inline]] static void gathered_differences(const double* p, Index a0, Index a1, Index b0, Index b1, Pack out[Dim]) {
    const Pack d0 = Pack::load(p + a0) - Pack::load(p + b0);  // [x y] of lane 0
    const Pack d1 = Pack::load(p + a1) - Pack::load(p + b1);  // [x y] of lane 1
    out[0] = Pack::low(d0, d1);
    out[1] = Pack::high(d0, d1);
    if constexpr (Dim == 3) out[2] = Pack::set(p[a0 + 2], p[a1 + 2]) - Pack::set(p[b0 + 2], p[b1 + 2]);
  }

  /// f += F_0 + F_1 (both lanes' springs) at the row starting at f[offset].
  template <int Dim, class Pack>
  [[gnu::always_inline]] static void add_rows(double* f, Index offset, const Pack F[Dim]) {
    double* out = f + offset;
    (Pack::load(out) + (Pack::low(F[0], F[1]) + Pack::high(F[0], F[1]))).store(out);
    if constexpr (Dim == 3) out[2] = out[2] + (F[2].lane0() + F[2].lane1());
  }

  /// f += F (Add) or f -= F of lane l's spring at the row starting at f[offset].
  template <int Dim, class Pack, bool Add>
  [[gnu::always_inline]] static void add_row(double* f, Index offset, const Pack F[Dim], int l) {
    double* out = f + offset;
    const Pack value = l == 0 ? Pack::low(F[0], F[1]) : Pack::high(F[0], F[1]);
    const Pack now = Pack::load(out);
    (Add ? now + value : now - value).store(out);
    if constexpr (Dim == 3) {
      const double z = l == 0 ? F[2].lane0() : F[2].lane1();
      out[2] = Add ? out[2] + z : out[2] - z;
    }
  }

  /// F of the two springs of entry p, with the rows a0, a1, b0, b1 (SameK: ks and kd from
  /// ks_all, kd_all). Always inlined, like the helpers above: the kernel must not depend on what
  /// else a translation unit holds (in a larger one GCC once left these calls out of line, and the
  /// 8 x 4 step took 1.35x as long).
  template <int Dim, class Pack, bool Damped, bool SameK>
  [[gnu::always_inline]] static void pair_forces(const double* x, const double* v, Pack ks_all, Pack kd_all,
                                                 const SlotPair& p, Index a0, Index a1, Index b0, Index b1,
                                                 Pack F[Dim]) {
    Pack r[Dim], w[Dim];
    gathered_differences<Dim, Pack>(x, a0, a1, b0, b1, r);
    if constexpr (Damped) gathered_differences<Dim, Pack>(v, a0, a1, b0, b1, w);
    const Pack ks = SameK ? ks_all : Pack::load(p.ks), kd = SameK ? kd_all : Pack::load(p.kd);
    spring_forces<Dim, Pack, Damped>(r, w, ks, Pack::load(p.ksl), kd, F);
  }

  /// The small-system path: every spring of `pairs`; per entry the rows a0 (with a1), b0, b1.
  /// SameK: ks and kd from pairs_ks, pairs_kd (the same numbers as the entries hold).
  template <int Dim, class Pack, bool Damped, bool SameK>
  void springs_of_pairs(const double* x, const double* v, double* __restrict f) const {
    const SlotPair* const list = pairs.data();
    const std::size_t shared = shared_pairs, full = pairs.size() - (pairs_single ? 1 : 0);
    const Pack ks_all = Pack::broadcast(pairs_ks), kd_all = Pack::broadcast(pairs_kd);
    for (std::size_t k = 0; k < shared; ++k) {
      const SlotPair& p = list[k];
      const Index a = p.a[0], b0 = p.b[0], b1 = p.b[1];  // before any store
      Pack F[Dim];
      pair_forces<Dim, Pack, Damped, SameK>(x, v, ks_all, kd_all, p, a, a, b0, b1, F);
      add_rows<Dim, Pack>(f, a, F);
      add_row<Dim, Pack, false>(f, b0, F, 0);
      add_row<Dim, Pack, false>(f, b1, F, 1);
    }
    for (std::size_t k = shared; k < full; ++k) {
      const SlotPair& p = list[k];
      const Index a0 = p.a[0], a1 = p.a[1], b0 = p.b[0], b1 = p.b[1];
      Pack F[Dim];
      pair_forces<Dim, Pack, Damped, SameK>(x, v, ks_all, kd_all, p, a0, a1, b0, b1, F);
      add_row<Dim, Pack, true>(f, a0, F, 0);
      add_row<Dim, Pack, true>(f, a1, F, 1);
      add_row<Dim, Pack, false>(f, b0, F, 0);
      add_row<Dim, Pack, false>(f, b1, F, 1);
    }
    if (pairs_single) {
      const SlotPair& p = list[full];
      const Index a = p.a[0], b = p.b[0];
      Pack F[Dim];
      pair_forces<Dim, Pack, Damped, SameK>(x, v, ks_all, kd_all, p, a, a, b, b, F);
      add_row<Dim, Pack, true>(f, a, F, 0);
      add_row<Dim, Pack, false>(f, b, F, 0);
    }
  }

  /// The component lanes of r = p - q for the particles at p, p + Dim (pair) or at p alone
  /// (Single: both lanes the same particle): out[d] = [r_d of slot a, r_d of slot a + 1].
  template <int Dim, class Pack, bool Single>
  [[gnu::always_inline]] static void differences(const double* p, const double* q, Pack out[Dim]) {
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

  /// f_a += F (Add) or f_a -= F at the rows of slots a, a + 1 (a alone when Single), from the
  /// component lanes F[d]; the same additions as writing lane by lane.
  template <int Dim, class Pack, bool Single, bool Add>
  [[gnu::always_inline]] static void scatter(double* out, const Pack F[Dim]) {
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

  /// The springs of one run, two slots per step and a last single slot when the run is odd
  /// (spring_forces). Uniform: the diagonal's shared parameters; Damped: kd != 0.
  template <int Dim, class Pack, bool Uniform, bool Damped>
  static void springs_of_run(const Diagonal& g, const Run& run, const double* x, const double* v, double* f, Index lo,
                             Index hi) {
    // Locals, not members: the pack stores may alias any memory, so members would be reloaded.
    const Index delta = g.delta, begin = g.begin;
    const double* const ks_of = g.ks.data();
    const double* const rest_of = g.rest.data();
    const double* const kd_of = g.kd.data();
    Pack ks = Pack::broadcast(g.ks_u), ksl = Pack::broadcast(g.ks_u * g.rest_u), kd = Pack::broadcast(g.kd_u);
    auto parameters = [&](Index a, auto single) {
      if constexpr (!Uniform) {
        const auto j = static_cast<std::size_t>(a - begin);
        if constexpr (decltype(single)::value) {
          ks = Pack::broadcast(ks_of[j]);
          ksl = ks * Pack::broadcast(rest_of[j]);
          kd = Pack::broadcast(kd_of[j]);
        } else {
          ks = Pack::load(ks_of + j);
          ksl = ks * Pack::load(rest_of + j);
          kd = Pack::load(kd_of + j);
        }
      }
    };
    // Pair k holds slots a = run.begin + 2k and a + 1. Pairs [fast_begin, fast_end) have all
    // their rows in [lo, hi) (every pair, on one thread); the others go through the edge code.
    const Index start = run.begin, count = (run.end - run.begin) / 2;
    const Index fast_begin = std::clamp<Index>(lo > start ? (lo - start + 1) / 2 : 0, 0, count);
    const Index room = hi - 1 - delta - start;  // pair k is fast while 2k < room
    const Index fast_end = std::clamp<Index>(room > 0 ? (room + 1) / 2 : 0, fast_begin, count);
    auto edge = [&](Index k) {
      const Index a = start + 2 * k;
      if (a + 1 + delta < lo) return;  // ends before the range: not read
      parameters(a, std::false_type{});
      pair_of_run<Dim, Pack, Damped, false>(a, delta, x, v, f, lo, hi, ks, ksl, kd);
    };
    for (Index k = 0; k < fast_begin; ++k) edge(k);
    for (Index k = fast_begin; k < fast_end; ++k) {
      const Index a = start + 2 * k;
      parameters(a, std::false_type{});
      Pack r[Dim], w[Dim], F[Dim];
      differences<Dim, Pack, false>(x + a * Dim, x + (a + delta) * Dim, r);
      if constexpr (Damped) differences<Dim, Pack, false>(v + a * Dim, v + (a + delta) * Dim, w);
      spring_forces<Dim, Pack, Damped>(r, w, ks, ksl, kd, F);
      scatter<Dim, Pack, false, true>(f + a * Dim, F);
      scatter<Dim, Pack, false, false>(f + (a + delta) * Dim, F);
    }
    for (Index k = fast_end; k < count; ++k) edge(k);
    const Index a = start + 2 * count;
    if (a < run.end && a + delta >= lo) {
      parameters(a, std::true_type{});
      pair_of_run<Dim, Pack, Damped, true>(a, delta, x, v, f, lo, hi, ks, ksl, kd);
    }
  }

  /// Slots a, a + 1 (a alone when Single) of a diagonal: their forces onto the rows in [lo, hi).
  template <int Dim, class Pack, bool Damped, bool Single>
  static void pair_of_run(Index a, Index delta, const double* x, const double* v, double* f, Index lo, Index hi,
                          Pack ks, Pack ksl, Pack kd) {
    Pack r[Dim], w[Dim], F[Dim];
    differences<Dim, Pack, Single>(x + a * Dim, x + (a + delta) * Dim, r);
    if constexpr (Damped) differences<Dim, Pack, Single>(v + a * Dim, v + (a + delta) * Dim, w);
    spring_forces<Dim, Pack, Damped>(r, w, ks, ksl, kd, F);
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
  }
};

}  // namespace springs::detail
