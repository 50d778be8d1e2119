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
/// The kernel on this form (accumulate below), L slots of one diagonal at a time in one pack of
/// L doubles (SpringPack: L = 4 with AVX2 + FMA, 2 with SSE2; one packed square root and one
/// packed divide per pack), everything in registers:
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
  /// holes: the unit the kernel loops over, one pack of slots at a time.
  struct Run {
    Index begin = 0, end = 0;
    std::size_t diagonal = 0;
  };
  std::vector<Run> runs;          ///< by chunk, then diagonal, then slot
  std::vector<std::size_t> chunk_runs;  ///< chunk c's runs are [chunk_runs[c], chunk_runs[c + 1])

  /// The small-system path (all particles in one chunk, e.g. the ex3 and ex4 objects): every
  /// spring listed with its parameters, L per group (one group per pack of L lanes), so the
  /// kernel is one loop without runs or per-diagonal set-up. Groups [0, shared) hold L springs of
  /// the same first particle (its row is read and written once for all of them); the rest group
  /// the leftovers, and the last may hold fewer than L (`partial` of them; its other lanes repeat
  /// its last spring and are not written).
  template <int L>
  struct SlotGroups {
    struct Group {
      double ks[L], ksl[L], kd[L];  ///< ks, ks L, kd of the springs
      Index a[L], b[L];             ///< their particles' first doubles in x, v, f (index times Dim)
    };
    std::vector<Group> list;  ///< empty unless the system fits one chunk
    std::size_t shared = 0;   ///< groups whose springs share a
    int partial = 0;          ///< springs in the last group when it is not full, else 0
  };
  SlotGroups<2> pairs;  ///< for two-lane packs
  SlotGroups<4> quads;  ///< for four-lane packs
  bool small_damped = false;  ///< some spring has kd != 0
  bool small_same_k = false;  ///< every spring has ks = small_ks and kd = small_kd (only L varies)
  double small_ks = 0.0, small_kd = 0.0;

  /// True when the system takes the small-system path.
  bool small_system() const { return !pairs.list.empty(); }

  template <int L>
  const SlotGroups<L>& groups() const {
    if constexpr (L == 2) {
      return pairs;
    } else {
      return quads;
    }
  }

  /// Derives the runs and the small-system groups (set-up work done once, not per step or per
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
    pairs = {};
    quads = {};
    small_damped = small_same_k = false;
    if (chunks != 1) return;
    std::vector<Slot> slots;
    for (const Run& run : runs) {
      const Diagonal& g = diagonals[run.diagonal];
      for (Index a = run.begin; a < run.end; ++a) {
        const auto j = static_cast<std::size_t>(a - g.begin);
        const double ks = g.uniform ? g.ks_u : g.ks[j], rest = g.uniform ? g.rest_u : g.rest[j];
        const double kd = g.uniform ? g.kd_u : g.kd[j];
        slots.push_back(Slot{a * dimension, (a + g.delta) * dimension, ks, ks * rest, kd});
        small_damped = small_damped || kd != 0.0;
      }
    }
    std::stable_sort(slots.begin(), slots.end(), [](const Slot& p, const Slot& q) { return p.a < q.a; });
    small_same_k = !slots.empty();
    for (const Slot& slot : slots) small_same_k = small_same_k && slot.ks == slots[0].ks && slot.kd == slots[0].kd;
    if (small_same_k) {
      small_ks = slots[0].ks;
      small_kd = slots[0].kd;
    }
    group_slots(slots, pairs);
    group_slots(slots, quads);
  }

  /// Does nothing: the hooks of a plain force evaluation.
  struct NoHook {
    void operator()(Index, Index) const {}
  };

  /// Rows [lo, hi) of f (lo a multiple of `chunk`, hi one or n) receive their springs:
  ///   for each chunk in order, each diagonal in order, each pack of L slots a, ..., a + L - 1 of
  ///   it in order: f_{a+l} += F_{a+l} for l = 0 .. L-1, then f_{a+l+delta} -= F_{a+l}
  ///   (each where the row is in [lo, hi)),
  /// F_a = c r of the spring from a to a + delta (Eq. 5 as above, L slots per pack of L lanes).
  /// Every spring goes through the same compiled arithmetic whatever the thread split, and each
  /// row sums its terms in that one order, so any split gives the same bits. The chunks before
  /// lo (back to lo - max_delta - 1) are walked for the springs that end in [lo, hi); packs that
  /// end before lo are skipped unread, so a thread reads x and v only in
  /// [lo - max_delta - 1, hi + max_delta].
  ///
  /// Hooks for a step fused with this pass (detail::fused_leapfrog_step): before(c0, c1)
  /// runs before the springs of chunk [c0, c1) of [lo, hi) (which read and write rows up to
  /// c1 + max_delta), after(c0, c1) once the rows of the chunk have all their terms.
  template <int Dim, class Pack = SpringPack, class Before = NoHook, class After = NoHook>
  void accumulate(const double* x, const double* v, double* f, Index lo, Index hi, Before&& before = {},
                  After&& after = {}) const {
    if (hi <= lo) return;
    if (small_system()) {  // one chunk: the split puts every row in one range, [0, n)
      before(lo, hi);
      if (small_same_k) {
        if (small_damped) {
          springs_of_groups<Dim, Pack, true, true>(x, v, f);
        } else {
          springs_of_groups<Dim, Pack, false, true>(x, v, f);
        }
      } else {
        springs_of_groups<Dim, Pack, true, false>(x, v, f);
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
  struct Slot {
    Index a, b;
    double ks, ksl, kd;
  };

  /// Groups of L springs: first those of one first particle, L at a time, then the leftovers.
  template <int L>
  static void group_slots(const std::vector<Slot>& slots, SlotGroups<L>& out) {
    auto add = [&](const Slot* s, int count) {
      typename SlotGroups<L>::Group group;
      for (int l = 0; l < L; ++l) {
        const Slot& slot = s[std::min(l, count - 1)];
        group.ks[l] = slot.ks;
        group.ksl[l] = slot.ksl;
        group.kd[l] = slot.kd;
        group.a[l] = slot.a;
        group.b[l] = slot.b;
      }
      out.list.push_back(group);
    };
    std::vector<Slot> leftovers;
    for (std::size_t k = 0; k < slots.size();) {
      std::size_t end = k;
      while (end < slots.size() && slots[end].a == slots[k].a) ++end;
      for (; k + L <= end; k += L) add(&slots[k], L);
      for (; k < end; ++k) leftovers.push_back(slots[k]);
    }
    out.shared = out.list.size();
    std::size_t k = 0;
    for (; k + L <= leftovers.size(); k += L) add(&leftovers[k], L);
    if (k < leftovers.size()) {
      out.partial = static_cast<int>(leftovers.size() - k);
      add(&leftovers[k], out.partial);
    }
  }

  /// F = c r for the springs in the lanes of r (separations) and w (relative velocities):
  /// Eq. (5) as c = (ks L |r| - kd rdot . r)/|r|^2 - ks (one packed square root and one packed
  /// divide per pack of springs). Damped: kd != 0 somewhere (else w is not read: (ks L |r| - 0)/|r|^2
  /// is the same number). The sums of products are Pack::muladd / mulsub: fused (one rounding)
  /// in the AVX2 pack, a product and a sum in the others.
  template <int Dim, class Pack, bool Damped>
  [[gnu::always_inline]] static void spring_forces(const Pack r[Dim], const Pack w[Dim], Pack ks, Pack ksl, Pack kd, Pack F[Dim]) {
    Pack length2 = r[0] * r[0];
    for (int d = 1; d < Dim; ++d) length2 = Pack::muladd(r[d], r[d], length2);
    Pack numerator = ksl * sqrt(length2);
    if constexpr (Damped) {
      Pack rate = r[0] * w[0];
      for (int d = 1; d < Dim; ++d) rate = Pack::muladd(r[d], w[d], rate);
      numerator = Pack::mulsub(kd, rate, numerator);
    }
    const Pack c = numerator / length2 - ks;
    for (int d = 0; d < Dim; ++d) F[d] = c * r[d];
  }

  /// The forces of the springs (a[l], b[l]) (SameK: ks and kd from ks_all, kd_all). Always
  /// inlined, like the pack's helpers: the kernel must not depend on what else a translation
  /// unit holds (in a larger one GCC once left these calls out of line, and the 8 x 4 step took
  /// 1.35x as long).
  template <int Dim, class Pack, bool Damped, bool SameK, class Group>
  [[gnu::always_inline]] static void group_forces(const double* x, const double* v, Pack ks_all, Pack kd_all,
                                                  const Group& p, const Index* a, const Index* b, Pack F[Dim]) {
    Pack r[Dim], w[Dim];
    Pack::template gathered<Dim>(x, a, b, r);
    if constexpr (Damped) Pack::template gathered<Dim>(v, a, b, w);
    const Pack ks = SameK ? ks_all : Pack::template load_lanes<Dim>(p.ks);
    const Pack kd = SameK ? kd_all : Pack::template load_lanes<Dim>(p.kd);
    spring_forces<Dim, Pack, Damped>(r, w, ks, Pack::template load_lanes<Dim>(p.ksl), kd, F);
  }

  /// The small-system path: every spring of groups<Pack::lanes>(). SameK: ks and kd from
  /// small_ks, small_kd (the same numbers as the groups hold).
  template <int Dim, class Pack, bool Damped, bool SameK>
  [[gnu::noinline]] void springs_of_groups(const double* x, const double* v, double* __restrict f) const {
    constexpr int L = Pack::lanes;
    const SlotGroups<L>& g = groups<L>();
    const auto* const list = g.list.data();
    const std::size_t shared = g.shared, full = g.list.size() - (g.partial > 0 ? 1 : 0);
    const Pack ks_all = Pack::broadcast(small_ks), kd_all = Pack::broadcast(small_kd);
    for (std::size_t k = 0; k < shared; ++k) {
      const auto& p = list[k];
      Index a[L], b[L];  // before any store
      for (int l = 0; l < L; ++l) {
        a[l] = p.a[0];
        b[l] = p.b[l];
      }
      Pack F[Dim];
      group_forces<Dim, Pack, Damped, SameK>(x, v, ks_all, kd_all, p, a, b, F);
      Pack::template add_sum<Dim>(f + a[0], F);
      Pack::template scatter_gathered<Dim, false>(f, b, F);
    }
    for (std::size_t k = shared; k < full; ++k) {
      const auto& p = list[k];
      Index a[L], b[L];
      for (int l = 0; l < L; ++l) {
        a[l] = p.a[l];
        b[l] = p.b[l];
      }
      Pack F[Dim];
      group_forces<Dim, Pack, Damped, SameK>(x, v, ks_all, kd_all, p, a, b, F);
      Pack::template scatter_gathered<Dim, true>(f, a, F);
      Pack::template scatter_gathered<Dim, false>(f, b, F);
    }
    if (g.partial > 0) {
      const auto& p = list[full];
      Pack F[Dim];
      group_forces<Dim, Pack, Damped, SameK>(x, v, ks_all, kd_all, p, p.a, p.b, F);
      write_lanes<Dim, Pack>(F, g.partial, [&](int l) { return p.a[l] / Dim; }, [&](int l) { return p.b[l] / Dim; },
                             f, 0, static_cast<Index>(particle_count));
    }
  }

  /// Lanes [0, count) of F: f_{a(l)} += F_l for each l, then f_{b(l)} -= F_l for each l, only
  /// at the rows in [lo, hi) (the order of Pack::scatter, lane by lane).
  template <int Dim, class Pack, class A, class B>
  static void write_lanes(const Pack F[Dim], int count, A&& a_of, B&& b_of, double* f, Index lo, Index hi) {
    double lanes[Pack::lanes][Dim];
    Pack::template lanes_of<Dim>(F, lanes);
    for (int l = 0; l < count; ++l) {
      const Index a = a_of(l);
      if (a >= lo && a < hi) {
        for (int d = 0; d < Dim; ++d) f[a * Dim + d] += lanes[l][d];
      }
    }
    for (int l = 0; l < count; ++l) {
      const Index b = b_of(l);
      if (b >= lo && b < hi) {
        for (int d = 0; d < Dim; ++d) f[b * Dim + d] -= lanes[l][d];
      }
    }
  }

  /// The springs of one run, L slots per pack and the last count % L slots as one partial pack
  /// (spring_forces). Uniform: the diagonal's shared parameters; Damped: kd != 0.
  template <int Dim, class Pack, bool Uniform, bool Damped>
  static void springs_of_run(const Diagonal& g, const Run& run, const double* x, const double* v, double* f, Index lo,
                             Index hi) {
    constexpr int L = Pack::lanes;
    // Locals, not members: the pack stores may alias any memory, so members would be reloaded.
    const Index delta = g.delta, begin = g.begin;
    const double* const ks_of = g.ks.data();
    const double* const rest_of = g.rest.data();
    const double* const kd_of = g.kd.data();
    Pack ks = Pack::broadcast(g.ks_u), ksl = Pack::broadcast(g.ks_u * g.rest_u), kd = Pack::broadcast(g.kd_u);
    // Pack k holds slots a = run.begin + L k, ..., a + L - 1. Packs [fast_begin, fast_end) have
    // all their rows in [lo, hi) (every pack, on one thread); the others go through the edge code.
    const Index start = run.begin, count = (run.end - run.begin) / L;
    const Index fast_begin = std::clamp<Index>(lo > start ? (lo - start + L - 1) / L : 0, 0, count);
    const Index room = hi - (L - 1) - delta - start;  // pack k is fast while L k < room
    const Index fast_end = std::clamp<Index>(room > 0 ? (room + L - 1) / L : 0, fast_begin, count);
    auto edge = [&](Index k) {
      const Index a = start + L * k;
      if (a + L - 1 + delta < lo) return;  // ends before the range: not read
      if constexpr (!Uniform) run_parameters<Dim, Pack>(a - begin, ks_of, rest_of, kd_of, ks, ksl, kd);
      Pack r[Dim], w[Dim], F[Dim];
      Pack::template differences<Dim>(x + a * Dim, x + (a + delta) * Dim, r);
      if constexpr (Damped) Pack::template differences<Dim>(v + a * Dim, v + (a + delta) * Dim, w);
      spring_forces<Dim, Pack, Damped>(r, w, ks, ksl, kd, F);
      write_lanes<Dim, Pack>(F, L, [&](int l) { return a + l; }, [&](int l) { return a + l + delta; }, f, lo, hi);
    };
    for (Index k = 0; k < fast_begin; ++k) edge(k);
    for (Index k = fast_begin; k < fast_end; ++k) {
      const Index a = start + L * k;
      if constexpr (!Uniform) run_parameters<Dim, Pack>(a - begin, ks_of, rest_of, kd_of, ks, ksl, kd);
      Pack r[Dim], w[Dim], F[Dim];
      Pack::template differences<Dim>(x + a * Dim, x + (a + delta) * Dim, r);
      if constexpr (Damped) Pack::template differences<Dim>(v + a * Dim, v + (a + delta) * Dim, w);
      spring_forces<Dim, Pack, Damped>(r, w, ks, ksl, kd, F);
      Pack::template scatter<Dim, true>(f + a * Dim, F);
      Pack::template scatter<Dim, false>(f + (a + delta) * Dim, F);
    }
    for (Index k = fast_end; k < count; ++k) edge(k);
    const Index a = start + L * count, rest = run.end - a;  // the partial pack: its lanes [0, rest)
    if (rest > 0 && a + rest - 1 + delta >= lo) {
      Index rows_a[L], rows_b[L];
      typename SlotGroups<L>::Group parameters;
      for (int l = 0; l < L; ++l) {
        const Index slot = a + std::min<Index>(l, rest - 1);
        rows_a[l] = slot * Dim;
        rows_b[l] = (slot + delta) * Dim;
        const auto j = static_cast<std::size_t>(slot - begin);
        parameters.ks[l] = Uniform ? g.ks_u : ks_of[j];
        parameters.ksl[l] = Uniform ? g.ks_u * g.rest_u : ks_of[j] * rest_of[j];
        parameters.kd[l] = Uniform ? g.kd_u : kd_of[j];
      }
      Pack F[Dim];
      group_forces<Dim, Pack, Damped, false>(x, v, ks, kd, parameters, rows_a, rows_b, F);
      write_lanes<Dim, Pack>(F, static_cast<int>(rest), [&](int l) { return a + l; }, [&](int l) { return a + l + delta; },
                             f, lo, hi);
    }
  }

  /// The parameters of slots j, ..., j + L - 1 of a diagonal with per-slot arrays.
  template <int Dim, class Pack>
  [[gnu::always_inline]] static void run_parameters(Index j, const double* ks_of, const double* rest_of,
                                                    const double* kd_of, Pack& ks, Pack& ksl, Pack& kd) {
    ks = Pack::template load_lanes<Dim>(ks_of + j);
    ksl = ks * Pack::template load_lanes<Dim>(rest_of + j);
    kd = Pack::template load_lanes<Dim>(kd_of + j);
  }
};

}  // namespace springs::detail
