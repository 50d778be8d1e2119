#pragma once
/// \file friction.hpp
/// The friction coefficient of a slide (exercise 3e) from the centre-of-mass deceleration and
/// from the floor's impulse, with errors from the run's own correlations; the same over many
/// floors; and the split of the sliding phase into deceleration and creep.

#include <springs/analysis/block_jackknife.hpp>
#include <springs/analysis/statistics.hpp>
#include <springs/io/format.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace springs::analysis {

/// When a friction estimate is trusted. R^2 is not among the criteria: a noisy deceleration
/// has a low R^2 however long it is measured; the interval says how well mu is known.
/// max_relative_half_width = 0.1: the exercise asks whether mu depends on v0 between 3 and 7,
/// and the values there differ by about 10 % (docs/exercises/ex3.md).
struct FrictionCriteria {
  long min_points = 20;            ///< fewer samples in the sliding phase: too short
  double min_duration = 0.25;      ///< a shorter sliding phase is too short [time] (ex4b's stiff object slides 0.47)
  long min_blocks = 8;             ///< fewer correlation blocks: no error estimate (block_jackknife.hpp)
  double max_relative_half_width = 0.1;  ///< the 95 % interval of mu within +- this share of mu [1]
};

/// Coulomb friction from one slide (exercise 3e), by two estimators of the same mu over the
/// decelerating phase [t_begin, t_end]:
///  - the deceleration: a constant friction force mu N = mu M g decelerates the centre of mass
///    uniformly, vx_cm(t) = v_start + a t, so mu = -a/g with a the least-squares slope;
///  - the impulse ratio: mu = -F_t/F_n, the floor's mean tangential over its mean normal force,
///    each the least-squares slope of the floor's cumulative impulse J_t(t) (along the direction
///    of travel), J_n(t) (along +y) over the same samples. Slopes, not the impulse between the
///    end points: the microscopic object hops from circle to circle, a dozen kicks over the
///    exercise's floor, and a difference of end points would count a kick at either end whole.
/// Since J_t = M (v_slide - v_start) exactly, the two differ by F_n against M g: they agree when
/// the object neither rises nor sinks on average (mean vertical acceleration zero), which is
/// the assumption N = M g behind the deceleration estimate.
/// The headline mu is the impulse ratio: Coulomb's coefficient is friction over the normal force
/// that acts, and over a floor of 16 circles that force is not M g (the phase starts and ends
/// with the object in the air between kicks, and its vertical momentum changes by up to a fifth
/// of M g T). -a/g is the exercise's estimate and is reported beside it, with the normal force
/// it implies, F_n/(M g) = mu_deceleration/mu_impulse, and their difference in units of its
/// error: a difference is a statement about the normal force, not a fault of either estimate.
/// Both errors, and their covariance, come from the delete-one-block jackknife over blocks ten
/// correlation lengths long (block_jackknife.hpp), with B - 1 degrees of freedom. mu is trusted
/// when the phase is long enough to measure, has enough blocks for an error, and its 95 %
/// interval is within max_relative_half_width of mu. A straight v(t) (whatever its R^2) says
/// the friction force does not depend on the speed.
struct FrictionFit {
  LinearFit fit;             ///< vx_cm against t over the sliding phase (independent-residual errors)
  double g = 0.0;            ///< gravitational acceleration used [length/time^2]
  double t_begin = 0.0;      ///< first sample of the sliding phase [time]
  double t_end = 0.0;        ///< last sample [time]
  bool has_impulse = false;  ///< the floor's impulse was given: both estimators
  double correlation_length = 0.0;  ///< of the residuals (correlation_length) [time]
  Estimate deceleration;     ///< -a/g [1]
  Estimate impulse;          ///< -F_t/F_n from the impulses' slopes [1]
  Comparison comparison;     ///< mu_deceleration against mu_impulse
  double mu = 0.0;           ///< the headline: mu_impulse, or mu_deceleration without the impulse [1]
  double mu_error = 0.0;     ///< its standard error [1]
  long dof = 0;              ///< degrees of freedom of the errors: blocks - 1 (0: no error estimate)
  bool trusted = false;      ///< every FrictionCriteria holds
  std::string verdict;       ///< "ok" or why mu is not to be trusted
  Estimate headline() const { return has_impulse ? impulse : deceleration; }
  /// F_n/(M g) over the phase, as the two estimates imply (J_t = M (v - v_start) exactly) [1].
  double normal_force_ratio() const {
    return has_impulse && impulse.value != 0.0 ? deceleration.value / impulse.value : 1.0;
  }
  /// Long enough to measure: points and duration (the runs an ensemble averages over).
  bool measured(const FrictionCriteria& c) const {
    return fit.points >= c.min_points && t_end - t_begin >= c.min_duration && (!has_impulse || !std::isnan(impulse.value));
  }
};

/// The verdict on an estimate of mu with an error: `trusted` and why not.
inline void judge_friction(const Estimate& mu, const FrictionCriteria& c, bool& trusted, std::string& verdict) {
  trusted = mu.relative_half_width_95() <= c.max_relative_half_width;
  verdict = trusted ? "ok"
                    : "mu too uncertain (95 % interval wider than +-" +
                          io::format_number(c.max_relative_half_width * 100) + " % of mu)";
}

/// Estimates mu over the samples with t_begin <= t <= t_last (the decelerating phase: from the
/// first contact to its end, split_sliding_phases) and judges it by `criteria`. jt, jn: the
/// floor's cumulative tangential and normal impulse at each sample [mass length/time]; empty
/// for the deceleration alone.
inline FrictionFit estimate_friction(const std::vector<double>& t, const std::vector<double>& vx,
                                     const std::vector<double>& jt, const std::vector<double>& jn, double g,
                                     double t_begin, double t_last = std::numeric_limits<double>::infinity(),
                                     const FrictionCriteria& criteria = {}) {
  FrictionFit r;
  r.g = g;
  const std::size_t size = std::min(t.size(), vx.size());
  const std::size_t first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.begin() + size, t_begin) - t.begin());
  const std::size_t n = static_cast<std::size_t>(std::upper_bound(t.begin(), t.begin() + size, t_last) - t.begin());
  r.has_impulse = jt.size() >= size && jn.size() >= size && !jt.empty();
  if (first < n) {
    r.fit = fit_line(t.data() + first, vx.data() + first, n - first);
    r.t_begin = t[first];
    r.t_end = t[n - 1];
  }
  if (r.fit.points > 0 && g > 0.0) {
    const std::size_t m = n - first;
    // Per sample: x = t - t_begin and the impulses since t_begin (small numbers: little
    // cancellation in the sums).
    std::vector<double> x(m), jt_rel(r.has_impulse ? m : 0), jn_rel(r.has_impulse ? m : 0);
    for (std::size_t i = 0; i < m; ++i) {
      x[i] = t[first + i] - r.t_begin;
      if (r.has_impulse) {
        jt_rel[i] = jt[first + i] - jt[first];
        jn_rel[i] = jn[first + i] - jn[first];
      }
    }
    const auto slope_of = [&](const std::vector<double>& y) { return fit_line(x.data(), y.data(), m).slope; };
    const double jt_slope = r.has_impulse ? slope_of(jt_rel) : 0.0, jn_slope = r.has_impulse ? slope_of(jn_rel) : 0.0;
    const double mu_impulse = jn_slope > 0.0 ? -jt_slope / jn_slope : std::numeric_limits<double>::quiet_NaN();
    // The correlation length of the residuals of v_slide(t) and of J_t + mu J_n (the impulse
    // estimator's residual), the longer of the two.
    std::vector<double> residual(m);
    for (std::size_t i = 0; i < m; ++i) residual[i] = vx[first + i] - r.fit.intercept - r.fit.slope * t[first + i];
    double tau = correlation_length(residual.data(), m);
    if (r.has_impulse && !std::isnan(mu_impulse)) {
      for (std::size_t i = 0; i < m; ++i) residual[i] = jt_rel[i] + mu_impulse * jn_rel[i];
      const LinearFit line = fit_line(x.data(), residual.data(), m);
      for (std::size_t i = 0; i < m; ++i) residual[i] -= line.intercept + line.slope * x[i];
      tau = std::max(tau, correlation_length(residual.data(), m));
    }
    r.correlation_length = tau * (r.t_end - r.t_begin) / static_cast<double>(std::max<std::size_t>(1, m - 1));
    const long blocks = block_count(m, tau);
    // n, sum x, sum x^2, sum v, sum x v, sum J_t, sum x J_t, sum J_n, sum x J_n
    using Sums = Eigen::Matrix<double, 9, 1>;
    std::vector<Sums> block_sums(static_cast<std::size_t>(std::max(1L, blocks)), Sums::Zero());
    const long count = static_cast<long>(block_sums.size());
    for (long k = 0; k < count; ++k) {
      for (std::size_t i = block_begin(m, count, k); i < block_begin(m, count, k + 1); ++i) {
        const double xi = x[i], v = vx[first + i];
        const double a = r.has_impulse ? jt_rel[i] : 0.0, b = r.has_impulse ? jn_rel[i] : 0.0;
        block_sums[static_cast<std::size_t>(k)] +=
            (Sums() << 1.0, xi, xi * xi, v, xi * v, a, xi * a, b, xi * b).finished();
      }
    }
    // Both estimates from the sums of any set of samples: -slope(v)/g and -slope(J_t)/slope(J_n).
    const auto estimate = [g](const Sums& s) {
      const double sxx = s[2] - s[1] * s[1] / s[0];
      const auto slope = [&](int sy, int sxy) { return sxx > 0.0 ? (s[sxy] - s[1] * s[sy] / s[0]) / sxx : 0.0; };
      const double jn_rate = slope(7, 8);
      return Eigen::Vector2d(-slope(3, 4) / g, jn_rate > 0.0 ? -slope(5, 6) / jn_rate : 0.0);
    };
    const auto jk = block_jackknife(block_sums, estimate);
    r.dof = blocks >= criteria.min_blocks ? blocks - 1 : 0;
    const auto cov = [&](int i, int j) { return r.dof > 0 ? jk.covariance(i, j) : 0.0; };
    r.deceleration = {-r.fit.slope / g, std::sqrt(cov(0, 0)), r.dof};
    if (r.has_impulse) {
      r.impulse = {mu_impulse, std::sqrt(cov(1, 1)), r.dof};
      r.comparison = compare_estimates(r.deceleration.value, mu_impulse, cov(0, 0), cov(1, 1), cov(0, 1));
    }
    r.mu = r.headline().value;
    r.mu_error = r.headline().error;
  }
  if (r.fit.points < criteria.min_points) {
    r.verdict = "too few samples in the sliding phase (" + std::to_string(r.fit.points) + ")";
  } else if (r.t_end - r.t_begin < criteria.min_duration) {
    r.verdict = "sliding phase too short; lengthen the surface with --circles";
  } else if (r.has_impulse && std::isnan(r.impulse.value)) {
    r.verdict = "the floor gave no normal impulse in the sliding phase";
  } else if (r.dof == 0) {
    r.verdict = "sliding phase shorter than " + std::to_string(criteria.min_blocks) +
                " blocks of ten correlation lengths: no error estimate; measure over more floors (--seeds) or a "
                "longer surface (--circles)";
  } else {
    judge_friction(r.headline(), criteria, r.trusted, r.verdict);
  }
  return r;
}

/// The deceleration estimator alone, from a velocity series without the floor's impulse.
inline FrictionFit estimate_friction(const std::vector<double>& t, const std::vector<double>& vx, double g,
                                     double t_begin, double t_last = std::numeric_limits<double>::infinity(),
                                     const FrictionCriteria& criteria = {}) {
  return estimate_friction(t, vx, {}, {}, g, t_begin, t_last, criteria);
}

/// mu over many floors (independent runs, one seed each): the mean of each estimator over the
/// measured runs, their errors and covariance from the spread between runs (the runs are
/// independent, so the plain standard error of the mean is the honest one, with N - 1 degrees
/// of freedom), the headline and its judgement as for one run. Runs that are not measured (too
/// short a sliding phase) are counted and left out; every measured run counts, trusted alone or
/// not (choosing runs by their own interval would bias the mean); the mean over the runs
/// trusted alone is reported beside it.
struct FrictionOverFloors {
  long runs = 0;            ///< runs given
  long measured = 0;        ///< with a sliding phase long enough to measure (FrictionFit::measured)
  long trusted_runs = 0;    ///< measured runs trusted on their own
  bool has_impulse = true;  ///< every measured run has both estimators
  Estimate deceleration;    ///< mean of -a/g over the measured runs [1]
  Estimate impulse;         ///< mean of -F_t/F_n [1]
  Comparison comparison;    ///< the two means compared
  double mu_sd = 0.0;       ///< standard deviation of the headline mu between floors [1]
  Estimate trusted_only;    ///< mean of the trusted runs' mu (reported only: selected by their own errors) [1]
  bool trusted = false;
  std::string verdict;
  Estimate headline() const { return has_impulse ? impulse : deceleration; }
  double normal_force_ratio() const {
    return has_impulse && impulse.value != 0.0 ? deceleration.value / impulse.value : 1.0;
  }
};

inline FrictionOverFloors friction_over_floors(const std::vector<const FrictionFit*>& runs,
                                               const FrictionCriteria& criteria = {}) {
  FrictionOverFloors r;
  r.runs = static_cast<long>(runs.size());
  std::vector<double> a, b, trusted;
  for (const FrictionFit* f : runs) {
    if (!f->measured(criteria)) continue;
    a.push_back(f->deceleration.value);
    b.push_back(f->has_impulse ? f->impulse.value : f->deceleration.value);
    r.has_impulse = r.has_impulse && f->has_impulse;
    if (f->trusted) trusted.push_back(f->mu);
  }
  r.measured = static_cast<long>(a.size());
  r.trusted_runs = static_cast<long>(trusted.size());
  if (r.trusted_runs > 0) r.trusted_only = mean_estimate(trusted);
  r.deceleration = mean_estimate(a);
  r.impulse = mean_estimate(b);
  if (r.measured < 2) {
    r.verdict = "fewer than two runs long enough to measure (" + std::to_string(r.measured) + " of " +
                std::to_string(r.runs) + "); lengthen the surface with --circles";
    return r;
  }
  const double n = static_cast<double>(r.measured);
  double vab = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) vab += (a[i] - r.deceleration.value) * (b[i] - r.impulse.value);
  const double cov = vab / ((n - 1.0) * n);  // the covariance of the two means
  r.comparison = compare_estimates(r.deceleration.value, r.impulse.value, r.deceleration.error * r.deceleration.error,
                                   r.impulse.error * r.impulse.error, cov);
  r.mu_sd = r.headline().error * std::sqrt(n);
  judge_friction(r.headline(), criteria, r.trusted, r.verdict);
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

/// The friction estimate's field table (springs/io/describe.hpp).
template <class F>
void describe(F& f, const FrictionFit& x) {
  const double none = std::numeric_limits<double>::quiet_NaN();
  f.answer("mu", x.mu, x.mu_error, "1",
           "friction coefficient: mu_impulse (mu_deceleration without the floor's impulse); error from the block "
           "jackknife over the run's correlation blocks (0 without an error estimate)");
  f.field("mu_ci95", interval_95(x.headline()), "1", "its 95 % interval (empty without an error estimate)");
  f.field("mu_impulse", x.has_impulse ? x.impulse.value : none, "1",
          "-F_t/F_n, the floor's mean tangential over normal force (slopes of its cumulative impulses) over the "
          "decelerating phase");
  f.field("mu_impulse_error", x.has_impulse ? x.impulse.error : none, "1", "its standard error");
  f.field("mu_deceleration", x.deceleration.value, "1",
          "-a/g from the straight-line fit of v_slide(t) over the same phase (assumes a normal force M g)");
  f.field("mu_deceleration_error", x.deceleration.error, "1", "its standard error");
  f.field("normal_force_ratio", x.normal_force_ratio(), "1",
          "F_n/(M g) over the phase, mu_deceleration/mu_impulse (1 without the impulse)");
  f.field("estimators_difference_z", x.has_impulse ? x.comparison.z() : 0.0, "1",
          "(mu_deceleration - mu_impulse)/its error: how far F_n is from M g");
  f.field("error_dof", x.dof, "1", "degrees of freedom of the errors: correlation blocks - 1 (0: no error estimate)");
  f.field("correlation_length", x.correlation_length, "time", "correlation length of the residuals");
  f.field("slope", x.fit.slope, "length/time^2", "a, the fitted deceleration (negative while slowing)");
  f.field("intercept", x.fit.intercept, "length/time", "the fitted line's value at t = 0");
  f.field("r_squared", x.fit.r_squared, "1", "coefficient of determination of the fit (reported only)");
  f.field("residual_sd", x.fit.residual_sd, "length/time", "standard deviation of the residuals");
  f.field("points", x.fit.points, "1", "samples in the fit");
  f.field("t_begin", x.t_begin, "time", "first sample of the fit");
  f.field("t_end", x.t_end, "time", "last sample of the fit");
  f.answer("trusted", x.trusted, "", "the 95 % interval of mu is narrow enough (FrictionCriteria)");
  f.answer("verdict", x.verdict, "", "ok, or why mu is not to be trusted");
}

/// The field table of mu over many floors (springs/io/describe.hpp). Fewer than two measured
/// floors: no spread, hence no error; the answers are missing (null).
template <class F>
void describe(F& f, const FrictionOverFloors& x) {
  const bool has = x.measured >= 2;
  const double none = std::numeric_limits<double>::quiet_NaN();
  const Estimate mu = x.headline();
  f.field("runs", x.runs, "1", "runs (floors)");
  f.field("measured_runs", x.measured, "1", "runs with a sliding phase long enough to measure");
  f.field("trusted_runs", x.trusted_runs, "1", "measured runs trusted on their own");
  f.answer("mu", has ? mu.value : none, has ? mu.error : none, "1",
           "friction coefficient over the floors: the mean of the runs' mu; error from the spread between floors");
  f.field("mu_ci95", has ? interval_95(mu) : std::vector<double>{}, "1", "its 95 % interval");
  f.field("mu_impulse", has && x.has_impulse ? x.impulse.value : none, "1", "mean of the runs' -F_t/F_n");
  f.field("mu_impulse_error", has && x.has_impulse ? x.impulse.error : none, "1", "its standard error");
  f.field("mu_deceleration", has ? x.deceleration.value : none, "1", "mean of the runs' -a/g");
  f.field("mu_deceleration_error", has ? x.deceleration.error : none, "1", "its standard error");
  f.field("normal_force_ratio", has ? x.normal_force_ratio() : none, "1",
          "F_n/(M g) over the phase, mu_deceleration/mu_impulse");
  f.field("estimators_difference_z", has ? x.comparison.z() : none, "1",
          "(mu_deceleration - mu_impulse)/its error: how far F_n is from M g");
  f.field("mu_sd", has ? x.mu_sd : none, "1", "standard deviation of mu between floors");
  f.field("mu_trusted_runs", x.trusted_runs > 0 ? x.trusted_only.value : none, "1",
          "mean mu of the runs trusted on their own (selected by their own errors: reported only)");
  f.field("mu_trusted_runs_error", x.trusted_runs > 1 ? x.trusted_only.error : none, "1", "its standard error");
  f.answer("trusted", x.trusted, "", "the 95 % interval of mu is narrow enough (FrictionCriteria)");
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
