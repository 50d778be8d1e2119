#pragma once
/// \file spring_pack.hpp
/// Two doubles that the spring kernel computes on together (one SSE2 register, or two scalars
/// where SSE2 is missing): the lanes of two springs, with the shuffles that turn particle rows
/// [x y] / [x y z] into component lanes [x_a x_a'] and back.

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define SPRINGS_HAVE_SSE2_PACK 1
#endif

#include <cmath>

namespace springs::detail {

/// Portable two-lane pack: every operation lane by lane in plain double arithmetic. The same
/// IEEE operations in the same order as SsePack, so both give the same bits (without FMA
/// contraction, i.e. the default flags; tests/test_spring_kernel.cpp compares them).
struct ScalarPack {
  double l0 = 0.0, l1 = 0.0;

  static ScalarPack load(const double* p) { return {p[0], p[1]}; }
  static ScalarPack broadcast(double s) { return {s, s}; }
  static ScalarPack set(double lane0, double lane1) { return {lane0, lane1}; }
  void store(double* p) const {
    p[0] = l0;
    p[1] = l1;
  }
  double lane0() const { return l0; }
  double lane1() const { return l1; }
  friend ScalarPack operator+(ScalarPack a, ScalarPack b) { return {a.l0 + b.l0, a.l1 + b.l1}; }
  friend ScalarPack operator-(ScalarPack a, ScalarPack b) { return {a.l0 - b.l0, a.l1 - b.l1}; }
  friend ScalarPack operator*(ScalarPack a, ScalarPack b) { return {a.l0 * b.l0, a.l1 * b.l1}; }
  friend ScalarPack operator/(ScalarPack a, ScalarPack b) { return {a.l0 / b.l0, a.l1 / b.l1}; }
  friend ScalarPack sqrt(ScalarPack a) { return {std::sqrt(a.l0), std::sqrt(a.l1)}; }
  static ScalarPack low(ScalarPack a, ScalarPack b) { return {a.l0, b.l0}; }    ///< [a0 b0]
  static ScalarPack high(ScalarPack a, ScalarPack b) { return {a.l1, b.l1}; }   ///< [a1 b1]
  static ScalarPack mix(ScalarPack a, ScalarPack b) { return {a.l0, b.l1}; }    ///< [a0 b1]
  static ScalarPack cross(ScalarPack a, ScalarPack b) { return {a.l1, b.l0}; }  ///< [a1 b0]
};

#ifdef SPRINGS_HAVE_SSE2_PACK
/// The same two lanes in one SSE2 register (packed square root and divide: two springs for the
/// price of one on the divider).
struct SsePack {
  __m128d v;

  static SsePack load(const double* p) { return {_mm_loadu_pd(p)}; }
  static SsePack broadcast(double s) { return {_mm_set1_pd(s)}; }
  static SsePack set(double lane0, double lane1) { return {_mm_set_pd(lane1, lane0)}; }
  void store(double* p) const { _mm_storeu_pd(p, v); }
  double lane0() const { return _mm_cvtsd_f64(v); }
  double lane1() const { return _mm_cvtsd_f64(_mm_unpackhi_pd(v, v)); }
  friend SsePack operator+(SsePack a, SsePack b) { return {_mm_add_pd(a.v, b.v)}; }
  friend SsePack operator-(SsePack a, SsePack b) { return {_mm_sub_pd(a.v, b.v)}; }
  friend SsePack operator*(SsePack a, SsePack b) { return {_mm_mul_pd(a.v, b.v)}; }
  friend SsePack operator/(SsePack a, SsePack b) { return {_mm_div_pd(a.v, b.v)}; }
  friend SsePack sqrt(SsePack a) { return {_mm_sqrt_pd(a.v)}; }
  static SsePack low(SsePack a, SsePack b) { return {_mm_unpacklo_pd(a.v, b.v)}; }
  static SsePack high(SsePack a, SsePack b) { return {_mm_unpackhi_pd(a.v, b.v)}; }
  static SsePack mix(SsePack a, SsePack b) { return {_mm_shuffle_pd(a.v, b.v, 2)}; }
  static SsePack cross(SsePack a, SsePack b) { return {_mm_shuffle_pd(a.v, b.v, 1)}; }
};
using SpringPack = SsePack;
#else
using SpringPack = ScalarPack;
#endif

}  // namespace springs::detail
