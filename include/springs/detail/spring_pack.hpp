#pragma once
/// \file spring_pack.hpp
/// The lanes the spring kernel computes on together: two doubles (one SSE2 register, or two
/// scalars where SSE2 is missing) or, where the compiler targets AVX2 and FMA, four doubles (one
/// AVX register, fused multiply-adds). Each pack also knows how particle rows [x y] / [x y z]
/// become component lanes [x_0 x_1 ...] and back (its shuffles).
///
/// Lane l of every function below is spring l: differences(p, q) holds row l of p minus row l
/// of q in lane l, lanes() returns lane l as element l; how the lanes lie inside a register
/// (AVX, 2D: springs 0 2 1 3) is the pack's own business, and every pack computes each lane with
/// the same IEEE operations in the same order, so a spring's force does not depend on its lane.
/// Rows are summed in the orders given on each function, the same in every pack of one width.

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define SPRINGS_HAVE_SSE2_PACK 1
#endif
#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#define SPRINGS_HAVE_AVX2_PACK 1
#endif

#include <springs/types.hpp>

#include <cmath>

namespace springs::detail {

/// Portable pack of L lanes: every operation lane by lane in plain double arithmetic. Fused:
/// muladd and mulsub are single roundings (std::fma), as in AvxPack; else a product and a sum,
/// as in SsePack. PortablePack<2, false> and SsePack, and PortablePack<4, true> and AvxPack,
/// give the same bits (tests/forces/test_spring_kernel.cpp; without FMA contraction of the portable
/// arithmetic by the compiler, i.e. the default flags).
template <int L, bool Fused>
struct PortablePack {
  static constexpr int lanes = L;
  double l[L];

  static PortablePack load(const double* p) {
    PortablePack r;
    for (int i = 0; i < L; ++i) r.l[i] = p[i];
    return r;
  }
  static PortablePack broadcast(double s) {
    PortablePack r;
    for (int i = 0; i < L; ++i) r.l[i] = s;
    return r;
  }
  void store(double* p) const {
    for (int i = 0; i < L; ++i) p[i] = l[i];
  }
  /// Lane l = p[l] (per-spring parameters; load() may lie the lanes otherwise in a register).
  template <int Dim>
  static PortablePack load_lanes(const double* p) {
    return load(p);
  }
  template <class Op>
  static PortablePack each(PortablePack a, PortablePack b, Op op) {
    PortablePack r;
    for (int i = 0; i < L; ++i) r.l[i] = op(a.l[i], b.l[i]);
    return r;
  }
  friend PortablePack operator+(PortablePack a, PortablePack b) { return each(a, b, [](double p, double q) { return p + q; }); }
  friend PortablePack operator-(PortablePack a, PortablePack b) { return each(a, b, [](double p, double q) { return p - q; }); }
  friend PortablePack operator*(PortablePack a, PortablePack b) { return each(a, b, [](double p, double q) { return p * q; }); }
  friend PortablePack operator/(PortablePack a, PortablePack b) { return each(a, b, [](double p, double q) { return p / q; }); }
  friend PortablePack sqrt(PortablePack a) {
    for (int i = 0; i < L; ++i) a.l[i] = std::sqrt(a.l[i]);
    return a;
  }
  /// a b + c
  static PortablePack muladd(PortablePack a, PortablePack b, PortablePack c) {
    for (int i = 0; i < L; ++i) c.l[i] = Fused ? std::fma(a.l[i], b.l[i], c.l[i]) : a.l[i] * b.l[i] + c.l[i];
    return c;
  }
  /// c - a b
  static PortablePack mulsub(PortablePack a, PortablePack b, PortablePack c) {
    for (int i = 0; i < L; ++i) c.l[i] = Fused ? std::fma(-a.l[i], b.l[i], c.l[i]) : c.l[i] - a.l[i] * b.l[i];
    return c;
  }

  /// Lane l: row l of p minus row l of q (rows of Dim doubles, consecutive).
  template <int Dim>
  static void differences(const double* p, const double* q, PortablePack out[Dim]) {
    for (int i = 0; i < L; ++i) {
      for (int d = 0; d < Dim; ++d) out[d].l[i] = p[i * Dim + d] - q[i * Dim + d];
    }
  }
  /// Lane l: the row at p + a[l] minus the row at p + b[l].
  template <int Dim>
  static void gathered(const double* p, const Index* a, const Index* b, PortablePack out[Dim]) {
    for (int i = 0; i < L; ++i) {
      for (int d = 0; d < Dim; ++d) out[d].l[i] = p[a[i] + d] - p[b[i] + d];
    }
  }
  /// Rows l of f (consecutive) += lane l (Add) or -= lane l.
  template <int Dim, bool Add>
  static void scatter(double* f, const PortablePack F[Dim]) {
    for (int i = 0; i < L; ++i) {
      for (int d = 0; d < Dim; ++d) f[i * Dim + d] = Add ? f[i * Dim + d] + F[d].l[i] : f[i * Dim + d] - F[d].l[i];
    }
  }
  /// For l = 0, 1, ...: the row at f + rows[l] += lane l (Add) or -= lane l.
  template <int Dim, bool Add>
  static void scatter_gathered(double* f, const Index* rows, const PortablePack F[Dim]) {
    for (int i = 0; i < L; ++i) {
      double* out = f + rows[i];
      for (int d = 0; d < Dim; ++d) out[d] = Add ? out[d] + F[d].l[i] : out[d] - F[d].l[i];
    }
  }
  /// The row at f += the sum of the lanes: F_0 + F_1 (2 lanes), (F_0 + F_2) + (F_1 + F_3) (4).
  template <int Dim>
  static void add_sum(double* f, const PortablePack F[Dim]) {
    static_assert(L == 2 || L == 4);
    for (int d = 0; d < Dim; ++d) {
      const double* v = F[d].l;
      f[d] = f[d] + (L == 2 ? v[0] + v[1] : (v[0] + v[2]) + (v[1] + v[3]));
    }
  }
  /// out[l][d] = lane l of F[d].
  template <int Dim>
  static void lanes_of(const PortablePack F[Dim], double out[L][Dim]) {
    for (int i = 0; i < L; ++i) {
      for (int d = 0; d < Dim; ++d) out[i][d] = F[d].l[i];
    }
  }
};

/// The two-lane portable pack, the twin of SsePack.
using ScalarPack = PortablePack<2, false>;

#ifdef SPRINGS_HAVE_SSE2_PACK
/// Two lanes in one SSE2 register (packed square root and divide: two springs for the price of
/// one on the divider).
struct SsePack {
  static constexpr int lanes = 2;
  __m128d v;

  static SsePack load(const double* p) { return {_mm_loadu_pd(p)}; }
  static SsePack broadcast(double s) { return {_mm_set1_pd(s)}; }
  void store(double* p) const { _mm_storeu_pd(p, v); }
  template <int Dim>
  static SsePack load_lanes(const double* p) {
    return load(p);
  }
  friend SsePack operator+(SsePack a, SsePack b) { return {_mm_add_pd(a.v, b.v)}; }
  friend SsePack operator-(SsePack a, SsePack b) { return {_mm_sub_pd(a.v, b.v)}; }
  friend SsePack operator*(SsePack a, SsePack b) { return {_mm_mul_pd(a.v, b.v)}; }
  friend SsePack operator/(SsePack a, SsePack b) { return {_mm_div_pd(a.v, b.v)}; }
  friend SsePack sqrt(SsePack a) { return {_mm_sqrt_pd(a.v)}; }
  static SsePack muladd(SsePack a, SsePack b, SsePack c) { return a * b + c; }
  static SsePack mulsub(SsePack a, SsePack b, SsePack c) { return c - a * b; }

  static __m128d low(__m128d a, __m128d b) { return _mm_unpacklo_pd(a, b); }    ///< [a0 b0]
  static __m128d high(__m128d a, __m128d b) { return _mm_unpackhi_pd(a, b); }   ///< [a1 b1]
  static __m128d mix(__m128d a, __m128d b) { return _mm_shuffle_pd(a, b, 2); }  ///< [a0 b1]
  static __m128d cross(__m128d a, __m128d b) { return _mm_shuffle_pd(a, b, 1); }  ///< [a1 b0]
  static __m128d sub(const double* p, const double* q) { return _mm_sub_pd(_mm_loadu_pd(p), _mm_loadu_pd(q)); }
  static void update(double* p, __m128d value, bool add) {
    const __m128d now = _mm_loadu_pd(p);
    _mm_storeu_pd(p, add ? _mm_add_pd(now, value) : _mm_sub_pd(now, value));
  }

  template <int Dim>
  static void differences(const double* p, const double* q, SsePack out[Dim]) {
    if constexpr (Dim == 2) {
      const __m128d d0 = sub(p, q), d1 = sub(p + 2, q + 2);  // [x0 y0], [x1 y1]
      out[0].v = low(d0, d1);
      out[1].v = high(d0, d1);
    } else {
      const __m128d d0 = sub(p, q), d1 = sub(p + 2, q + 2), d2 = sub(p + 4, q + 4);  // [x0 y0] [z0 x1] [y1 z1]
      out[0].v = mix(d0, d1);
      out[1].v = cross(d0, d2);
      out[2].v = mix(d1, d2);
    }
  }
  template <int Dim>
  static void gathered(const double* p, const Index* a, const Index* b, SsePack out[Dim]) {
    const __m128d d0 = sub(p + a[0], p + b[0]), d1 = sub(p + a[1], p + b[1]);  // [x y] of each lane
    out[0].v = low(d0, d1);
    out[1].v = high(d0, d1);
    if constexpr (Dim == 3) out[2].v = _mm_sub_pd(_mm_set_pd(p[a[1] + 2], p[a[0] + 2]), _mm_set_pd(p[b[1] + 2], p[b[0] + 2]));
  }
  template <int Dim, bool Add>
  static void scatter(double* f, const SsePack F[Dim]) {
    if constexpr (Dim == 2) {
      update(f, low(F[0].v, F[1].v), Add);
      update(f + 2, high(F[0].v, F[1].v), Add);
    } else {
      update(f, low(F[0].v, F[1].v), Add);
      update(f + 2, mix(F[2].v, F[0].v), Add);
      update(f + 4, high(F[1].v, F[2].v), Add);
    }
  }
  template <int Dim, bool Add>
  static void scatter_gathered(double* f, const Index* rows, const SsePack F[Dim]) {
    for (int l = 0; l < 2; ++l) {
      double* out = f + rows[l];
      update(out, l == 0 ? low(F[0].v, F[1].v) : high(F[0].v, F[1].v), Add);
      if constexpr (Dim == 3) {
        const double z = l == 0 ? _mm_cvtsd_f64(F[2].v) : _mm_cvtsd_f64(_mm_unpackhi_pd(F[2].v, F[2].v));
        out[2] = Add ? out[2] + z : out[2] - z;
      }
    }
  }
  template <int Dim>
  static void add_sum(double* f, const SsePack F[Dim]) {
    update(f, _mm_add_pd(low(F[0].v, F[1].v), high(F[0].v, F[1].v)), true);
    if constexpr (Dim == 3) f[2] = f[2] + (_mm_cvtsd_f64(F[2].v) + _mm_cvtsd_f64(_mm_unpackhi_pd(F[2].v, F[2].v)));
  }
  template <int Dim>
  static void lanes_of(const SsePack F[Dim], double out[2][Dim]) {
    for (int d = 0; d < Dim; ++d) {
      double both[2];
      F[d].store(both);
      out[0][d] = both[0];
      out[1][d] = both[1];
    }
  }
};
#endif

#ifdef SPRINGS_HAVE_AVX2_PACK
/// Four lanes in one AVX register, with fused multiply-adds: one packed square root and one
/// packed divide per four springs. In 2D the lanes lie as springs [0 2 1 3] in the register
/// (what unpacking two loads of two rows gives); in 3D as [0 1 2 3].
struct AvxPack {
  static constexpr int lanes = 4;
  __m256d v;

  static AvxPack load(const double* p) { return {_mm256_loadu_pd(p)}; }
  static AvxPack broadcast(double s) { return {_mm256_set1_pd(s)}; }
  void store(double* p) const { _mm256_storeu_pd(p, v); }
  /// Spring l's parameter p[l] into lane l: in 2D the register order [0 2 1 3].
  template <int Dim>
  static AvxPack load_lanes(const double* p) {
    if constexpr (Dim == 2) {
      return {_mm256_permute4x64_pd(_mm256_loadu_pd(p), 0xD8)};
    } else {
      return load(p);
    }
  }
  friend AvxPack operator+(AvxPack a, AvxPack b) { return {_mm256_add_pd(a.v, b.v)}; }
  friend AvxPack operator-(AvxPack a, AvxPack b) { return {_mm256_sub_pd(a.v, b.v)}; }
  friend AvxPack operator*(AvxPack a, AvxPack b) { return {_mm256_mul_pd(a.v, b.v)}; }
  friend AvxPack operator/(AvxPack a, AvxPack b) { return {_mm256_div_pd(a.v, b.v)}; }
  friend AvxPack sqrt(AvxPack a) { return {_mm256_sqrt_pd(a.v)}; }
  static AvxPack muladd(AvxPack a, AvxPack b, AvxPack c) { return {_mm256_fmadd_pd(a.v, b.v, c.v)}; }
  static AvxPack mulsub(AvxPack a, AvxPack b, AvxPack c) { return {_mm256_fnmadd_pd(a.v, b.v, c.v)}; }

  static __m128d sub2(const double* p, const double* q) { return _mm_sub_pd(_mm_loadu_pd(p), _mm_loadu_pd(q)); }
  static __m256d halves(__m128d lo, __m128d hi) { return _mm256_insertf128_pd(_mm256_castpd128_pd256(lo), hi, 1); }
  /// One row [x y] at p: += or -= value (128 bits, so that a later load of the same row is
  /// forwarded from this store).
  static void update(double* p, __m128d value, bool add) {
    const __m128d now = _mm_loadu_pd(p);
    _mm_storeu_pd(p, add ? _mm_add_pd(now, value) : _mm_sub_pd(now, value));
  }
  static void update_z(double* p, double value, bool add) { *p = add ? *p + value : *p - value; }
  /// The 3D rows of lanes X, Y, Z: m0 = [x0 y0 z0 x1], m1 = [y1 z1 x2 y2], m2 = [z2 x3 y3 z3].
  static void rows3(__m256d X, __m256d Y, __m256d Z, __m256d& m0, __m256d& m1, __m256d& m2) {
    const __m256d u = _mm256_unpacklo_pd(X, Y);        // [x0 y0 | x2 y2]
    const __m256d w = _mm256_shuffle_pd(Z, X, 0xA);    // [z0 x1 | z2 x3]
    const __m256d t = _mm256_unpackhi_pd(Y, Z);        // [y1 z1 | y3 z3]
    m0 = _mm256_permute2f128_pd(u, w, 0x20);
    m1 = _mm256_blend_pd(u, t, 0x3);
    m2 = _mm256_permute2f128_pd(w, t, 0x31);
  }

  template <int Dim>
  static void differences(const double* p, const double* q, AvxPack out[Dim]) {
    if constexpr (Dim == 2) {
      const __m256d d0 = _mm256_sub_pd(_mm256_loadu_pd(p), _mm256_loadu_pd(q));          // rows 0, 1
      const __m256d d1 = _mm256_sub_pd(_mm256_loadu_pd(p + 4), _mm256_loadu_pd(q + 4));  // rows 2, 3
      out[0].v = _mm256_unpacklo_pd(d0, d1);  // [x0 x2 x1 x3]
      out[1].v = _mm256_unpackhi_pd(d0, d1);
    } else {
      const __m256d m0 = _mm256_sub_pd(_mm256_loadu_pd(p), _mm256_loadu_pd(q));          // [x0 y0 z0 x1]
      const __m256d m1 = _mm256_sub_pd(_mm256_loadu_pd(p + 4), _mm256_loadu_pd(q + 4));  // [y1 z1 x2 y2]
      const __m256d m2 = _mm256_sub_pd(_mm256_loadu_pd(p + 8), _mm256_loadu_pd(q + 8));  // [z2 x3 y3 z3]
      const __m256d u = _mm256_blend_pd(m0, m1, 0xC);           // [x0 y0 | x2 y2]
      const __m256d w = _mm256_permute2f128_pd(m0, m2, 0x21);   // [z0 x1 | z2 x3]
      const __m256d t = _mm256_blend_pd(m1, m2, 0xC);           // [y1 z1 | y3 z3]
      out[0].v = _mm256_shuffle_pd(u, w, 0xA);
      out[1].v = _mm256_shuffle_pd(u, t, 0x5);
      out[2].v = _mm256_shuffle_pd(w, t, 0xA);
    }
  }
  template <int Dim>
  static void gathered(const double* p, const Index* a, const Index* b, AvxPack out[Dim]) {
    const __m128d d0 = sub2(p + a[0], p + b[0]), d1 = sub2(p + a[1], p + b[1]);
    const __m128d d2 = sub2(p + a[2], p + b[2]), d3 = sub2(p + a[3], p + b[3]);
    if constexpr (Dim == 2) {
      const __m256d r01 = halves(d0, d1), r23 = halves(d2, d3);
      out[0].v = _mm256_unpacklo_pd(r01, r23);  // [x0 x2 x1 x3]
      out[1].v = _mm256_unpackhi_pd(r01, r23);
    } else {
      const __m256d r02 = halves(d0, d2), r13 = halves(d1, d3);
      out[0].v = _mm256_unpacklo_pd(r02, r13);  // [x0 x1 x2 x3]
      out[1].v = _mm256_unpackhi_pd(r02, r13);
      out[2].v = _mm256_sub_pd(_mm256_set_pd(p[a[3] + 2], p[a[2] + 2], p[a[1] + 2], p[a[0] + 2]),
                               _mm256_set_pd(p[b[3] + 2], p[b[2] + 2], p[b[1] + 2], p[b[0] + 2]));
    }
  }
  /// 2D: the rows [x y] of the lanes as [row 0 | row 1] and [row 2 | row 3].
  static void rows2(const AvxPack F[2], __m256d& r01, __m256d& r23) {
    r01 = _mm256_unpacklo_pd(F[0].v, F[1].v);
    r23 = _mm256_unpackhi_pd(F[0].v, F[1].v);
  }
  template <int Dim, bool Add>
  static void scatter(double* f, const AvxPack F[Dim]) {
    if constexpr (Dim == 2) {
      __m256d r01, r23;
      rows2(F, r01, r23);
      update(f, _mm256_castpd256_pd128(r01), Add);
      update(f + 2, _mm256_extractf128_pd(r01, 1), Add);
      update(f + 4, _mm256_castpd256_pd128(r23), Add);
      update(f + 6, _mm256_extractf128_pd(r23, 1), Add);
    } else {
      __m256d m[3];
      rows3(F[0].v, F[1].v, F[2].v, m[0], m[1], m[2]);
      for (int k = 0; k < 3; ++k) {
        const __m256d now = _mm256_loadu_pd(f + 4 * k);
        _mm256_storeu_pd(f + 4 * k, Add ? _mm256_add_pd(now, m[k]) : _mm256_sub_pd(now, m[k]));
      }
    }
  }
  template <int Dim, bool Add>
  static void scatter_gathered(double* f, const Index* rows, const AvxPack F[Dim]) {
    if constexpr (Dim == 2) {
      __m256d r01, r23;
      rows2(F, r01, r23);
      update(f + rows[0], _mm256_castpd256_pd128(r01), Add);
      update(f + rows[1], _mm256_extractf128_pd(r01, 1), Add);
      update(f + rows[2], _mm256_castpd256_pd128(r23), Add);
      update(f + rows[3], _mm256_extractf128_pd(r23, 1), Add);
    } else {
      const __m256d xy02 = _mm256_unpacklo_pd(F[0].v, F[1].v);  // [x0 y0 | x2 y2]
      const __m256d xy13 = _mm256_unpackhi_pd(F[0].v, F[1].v);  // [x1 y1 | x3 y3]
      const __m128d z01 = _mm256_castpd256_pd128(F[2].v), z23 = _mm256_extractf128_pd(F[2].v, 1);
      const __m128d xy[4] = {_mm256_castpd256_pd128(xy02), _mm256_castpd256_pd128(xy13), _mm256_extractf128_pd(xy02, 1),
                             _mm256_extractf128_pd(xy13, 1)};
      const double z[4] = {_mm_cvtsd_f64(z01), _mm_cvtsd_f64(_mm_unpackhi_pd(z01, z01)), _mm_cvtsd_f64(z23),
                           _mm_cvtsd_f64(_mm_unpackhi_pd(z23, z23))};
      for (int l = 0; l < 4; ++l) {
        double* out = f + rows[l];
        update(out, xy[l], Add);
        update_z(out + 2, z[l], Add);
      }
    }
  }
  template <int Dim>
  static void add_sum(double* f, const AvxPack F[Dim]) {
    if constexpr (Dim == 2) {
      __m256d r01, r23;
      rows2(F, r01, r23);
      const __m256d s = _mm256_add_pd(r01, r23);  // [row 0 + row 2 | row 1 + row 3]
      update(f, _mm_add_pd(_mm256_castpd256_pd128(s), _mm256_extractf128_pd(s, 1)), true);
    } else {
      double sums[3];
      for (int d = 0; d < 3; ++d) {
        const __m256d s = _mm256_add_pd(F[d].v, _mm256_permute2f128_pd(F[d].v, F[d].v, 1));  // [0+2 1+3 ...]
        sums[d] = _mm256_cvtsd_f64(s) + _mm_cvtsd_f64(_mm_unpackhi_pd(_mm256_castpd256_pd128(s), _mm256_castpd256_pd128(s)));
      }
      update(f, _mm_loadu_pd(sums), true);
      update_z(f + 2, sums[2], true);
    }
  }
  template <int Dim>
  static void lanes_of(const AvxPack F[Dim], double out[4][Dim]) {
    constexpr int position[4] = {0, Dim == 2 ? 2 : 1, Dim == 2 ? 1 : 2, 3};  // spring l in the register
    for (int d = 0; d < Dim; ++d) {
      double all[4];
      F[d].store(all);
      for (int l = 0; l < 4; ++l) out[l][d] = all[position[l]];
    }
  }
};
#endif

/// The pack of the force kernel: the widest this compilation targets.
#if defined(SPRINGS_HAVE_AVX2_PACK)
using SpringPack = AvxPack;
#elif defined(SPRINGS_HAVE_SSE2_PACK)
using SpringPack = SsePack;
#else
using SpringPack = ScalarPack;
#endif

/// The portable pack that gives SpringPack's bits (its twin in the tests).
using PortableSpringPack = PortablePack<SpringPack::lanes, SpringPack::lanes == 4>;

/// Two doubles, for one particle's [x y] in the fused kick and drift.
#ifdef SPRINGS_HAVE_SSE2_PACK
using RowPack = SsePack;
#else
using RowPack = ScalarPack;
#endif

}  // namespace springs::detail
