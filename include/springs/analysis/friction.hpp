#pragma once
/// \file friction.hpp
/// The friction coefficient from the centre-of-mass velocity (exercise 3e), by the straight-line
/// fit of statistics.hpp, and the split of the sliding phase into deceleration and creep.

#include <springs/analysis/statistics.hpp>
#include <springs/io/format.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace springs::analysis {

/// When a friction fit is trusted.
struct FrictionCriteria {
  long min_points = 20;            ///< fewer samples in the sliding phase: too short
  double min_duration = 0.5;       ///< a shorter sliding phase is too short [time]
  double min_r_squared = 0.9;      ///< below: vx_cm(t) is not a straight line
  double max_relative_error = 0.2; ///< mu_error/|mu| above this: too uncertain
};

/// Coulomb friction from the centre-of-mass velocity (exercise 3e). A constant friction force
/// mu N = mu M g decelerates the centre of mass uniformly, so over the sliding phase
///   vx_cm(t) = v_start + a t,   a = -mu g   =>   mu = -a/g,   se(mu) = se(a)/g,
/// with a from fit_line and se(a) its correlated-residual error. A straight line with R^2 near 1
/// answers "does vx_cm decrease linearly?" with yes, and says the friction force does not depend
/// on the speed (dry, Coulomb friction).
struct FrictionFit {
  LinearFit fit;             ///< vx_cm against t over the sliding phase
  double g = 0.0;            ///< gravitational acceleration used [length/time^2]
  double mu = 0.0;           ///< -slope/g [1]
  double mu_error = 0.0;     ///< slope_error_correlated/g [1]
  double t_begin = 0.0;      ///< first sample of the sliding phase [time]
  double t_end = 0.0;        ///< last sample [time]
  bool trusted = false;      ///< every FrictionCriteria holds
  std::string verdict;       ///< "ok" or why mu is not to be trusted
};

/// Fits vx_cm(t) over the samples with t_begin <= t <= t_last (the decelerating phase: from the
/// first contact to its end, split_sliding_phases) and judges the fit by `criteria`.
inline FrictionFit estimate_friction(const std::vector<double>& t, const std::vector<double>& vx, double g,
                                     double t_begin, double t_last = std::numeric_limits<double>::infinity(),
                                     const FrictionCriteria& criteria = {}) {
  FrictionFit r;
  r.g = g;
  const std::size_t size = std::min(t.size(), vx.size());
  const std::size_t first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.begin() + size, t_begin) - t.begin());
  const std::size_t n = static_cast<std::size_t>(std::upper_bound(t.begin(), t.begin() + size, t_last) - t.begin());
  if (first < n) {
    r.fit = fit_line(t.data() + first, vx.data() + first, n - first);
    r.t_begin = t[first];
    r.t_end = t[n - 1];
  }
  if (r.fit.points > 0 && g > 0.0) {
    r.mu = -r.fit.slope / g;
    r.mu_error = r.fit.slope_error_correlated / g;
  }
  if (r.fit.points < criteria.min_points) {
    r.verdict = "too few samples in the sliding phase (" + std::to_string(r.fit.points) + ")";
  } else if (r.t_end - r.t_begin < criteria.min_duration) {
    r.verdict = "sliding phase too short; lengthen the surface with --circles";
  } else if (r.fit.r_squared < criteria.min_r_squared) {
    r.verdict = "vx_cm(t) is not close to a straight line (R^2 below " + io::format_number(criteria.min_r_squared) + ")";
  } else if (!(r.mu_error <= criteria.max_relative_error * std::abs(r.mu))) {
    r.verdict = "mu too uncertain (error above " + io::format_number(criteria.max_relative_error * 100) + " % of mu)";
  } else {
    r.trusted = true;
    r.verdict = "ok";
  }
  return r;
}

/// When a slow tail counts as a creeping phase after the deceleration.
struct PhaseCriteria {
  long min_points = 20;           ///< each phase has at least this many samples
  double min_tail_share = 0.1;    ///< the creep lasts at least this share of the whole [1]
  double max_slope_ratio = 0.5;   ///< the creep's |slope| is below this share of the deceleration's [1]
  double max_speed_share = 0.3;   ///< the creep's mean |speed| is below this share of the speed at t_begin [1]
};

/// The sliding phase split into the deceleration that friction answers for and a slow creep after
/// it (with kd = 0 the heat never leaves, and on a long floor the object can creep on at a
/// fraction of its speed until t_end).
struct SlidingPhases {
  double t_begin = 0.0;          ///< first sample of the sliding phase [time]
  double t_break = 0.0;          ///< last sample of the deceleration [time]; = t_end without creep
  double t_end = 0.0;            ///< last sample [time]
  bool creeping = false;         ///< a creeping phase was found
  double deceleration_slope = 0.0;  ///< slope of the line over [t_begin, t_break] [velocity/time]
  double creep_slope = 0.0;      ///< slope of the line over the creep [velocity/time]
  double creep_mean_speed = 0.0; ///< mean of the velocity over the creep [velocity]
  double creep_duration = 0.0;   ///< t_end - t_break [time]
};

/// Finds the end of the decelerating phase by a broken-stick fit: over t >= t_begin the samples
/// are split at every index m into two straight lines (least squares each, O(1) per split from
/// prefix sums, so O(n) in all) and the split with the smallest total squared residual wins. It
/// is a creep when the second line is nearly flat, |b_2| < max_slope_ratio |b_1| with b_1 < 0,
/// slow, its mean speed below max_speed_share of the speed at t_begin, and lasts at least
/// min_tail_share of the whole; otherwise the whole range is one deceleration (on a straight line
/// the best split gives b_2 ~ b_1, far from the ratio; a short slide that falls in steps over a
/// few reflections may give a flat tail, but a fast one).
inline SlidingPhases split_sliding_phases(const std::vector<double>& t, const std::vector<double>& v, double t_begin,
                                          const PhaseCriteria& c = {}) {
  SlidingPhases p;
  const std::size_t size = std::min(t.size(), v.size());
  const std::size_t first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.begin() + size, t_begin) - t.begin());
  if (first >= size) return p;
  p.t_begin = t[first];
  p.t_end = p.t_break = t[size - 1];
  const std::size_t n = size - first;
  const std::size_t min_points = static_cast<std::size_t>(std::max(3L, c.min_points));
  if (n < 2 * min_points) return p;
  // Prefix sums of x = t - t_begin (small numbers, little cancellation), y, x^2, x y, y^2.
  std::vector<double> sx(n + 1, 0.0), sy(n + 1, 0.0), sxx(n + 1, 0.0), sxy(n + 1, 0.0), syy(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = t[first + i] - p.t_begin, y = v[first + i];
    sx[i + 1] = sx[i] + x;
    sy[i + 1] = sy[i] + y;
    sxx[i + 1] = sxx[i] + x * x;
    sxy[i + 1] = sxy[i] + x * y;
    syy[i + 1] = syy[i] + y * y;
  }
  // Residual sum of squares and slope of the line over samples [a, b).
  const auto line = [&](std::size_t a, std::size_t b, double& slope) {
    const double m = static_cast<double>(b - a);
    const double X = sx[b] - sx[a], Y = sy[b] - sy[a];
    const double Sxx = (sxx[b] - sxx[a]) - X * X / m, Sxy = (sxy[b] - sxy[a]) - X * Y / m, Syy = (syy[b] - syy[a]) - Y * Y / m;
    slope = Sxx > 0.0 ? Sxy / Sxx : 0.0;
    return std::max(0.0, Syy - (Sxx > 0.0 ? Sxy * Sxy / Sxx : 0.0));
  };
  double best = std::numeric_limits<double>::infinity();
  std::size_t split = 0;
  for (std::size_t m = min_points; m + min_points <= n; ++m) {
    double b1 = 0.0, b2 = 0.0;
    const double ssr = line(0, m, b1) + line(m, n, b2);
    if (ssr < best) {
      best = ssr;
      split = m;
    }
  }
  double b1 = 0.0, b2 = 0.0;
  line(0, split, b1);
  line(split, n, b2);
  const double tail = p.t_end - t[first + split];
  const double tail_speed = (sy[n] - sy[split]) / static_cast<double>(n - split);
  if (b1 < 0.0 && std::abs(b2) < c.max_slope_ratio * std::abs(b1) && tail >= c.min_tail_share * (p.t_end - p.t_begin) &&
      std::abs(tail_speed) < c.max_speed_share * std::abs(v[first])) {
    p.creeping = true;
    p.t_break = t[first + split - 1];
    p.deceleration_slope = b1;
    p.creep_slope = b2;
    p.creep_duration = tail;
    p.creep_mean_speed = tail_speed;
  } else {
    p.t_break = p.t_end;
    line(0, n, p.deceleration_slope);
  }
  return p;
}

/// The friction fit's field table (springs/io/describe.hpp).
template <class F>
void describe(F& f, const FrictionFit& x) {
  f.answer("mu", x.mu, x.mu_error, "1",
           "friction coefficient -a/g from the straight-line fit of v_slide(t) over the decelerating phase; its "
           "error from the fit's residuals, widened for their lag-1 correlation");
  f.field("mu_error_independent_samples", x.fit.slope_error / (x.g > 0.0 ? x.g : 1.0), "1",
          "the error mu would have with independent residuals");
  f.field("slope", x.fit.slope, "length/time^2", "a, the fitted deceleration (negative while slowing)");
  f.field("intercept", x.fit.intercept, "length/time", "the fitted line's value at t = 0");
  f.field("r_squared", x.fit.r_squared, "1", "coefficient of determination of the fit");
  f.field("residual_sd", x.fit.residual_sd, "length/time", "standard deviation of the residuals");
  f.field("lag1_autocorrelation", x.fit.lag1_autocorrelation, "1", "correlation of neighbouring residuals");
  f.field("points", x.fit.points, "1", "samples in the fit");
  f.field("t_begin", x.t_begin, "time", "first sample of the fit");
  f.field("t_end", x.t_end, "time", "last sample of the fit");
  f.answer("trusted", x.trusted, "", "every criterion of a usable fit holds");
  f.answer("verdict", x.verdict, "", "ok, or why mu is not to be trusted");
}

/// The phases' field table (springs/io/describe.hpp).
template <class F>
void describe(F& f, const SlidingPhases& p) {
  f.field("t_begin", p.t_begin, "time", "first sample of the sliding phase");
  f.field("deceleration_end", p.t_break, "time", "last sample of the deceleration (t_end without a creep)");
  f.field("t_end", p.t_end, "time", "last sample");
  f.field("creeping", p.creeping, "", "a slow creep followed the deceleration");
  f.field("deceleration_slope", p.deceleration_slope, "length/time^2", "slope of v_slide over the deceleration");
  f.field("creep_slope", p.creep_slope, "length/time^2", "slope of v_slide over the creep");
  f.field("creep_mean_speed", p.creep_mean_speed, "length/time", "mean of v_slide over the creep");
  f.field("creep_duration", p.creep_duration, "time", "length of the creep, left out of the fit");
}

}  // namespace springs::analysis
