#pragma once
/// \file statistics.hpp
/// Statistics of samples: the mean with its standard error, block means, the straight-line
/// least-squares fit with its uncertainties and 95 % confidence interval, an estimate with its
/// interval, and two correlated estimates compared.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <vector>

namespace springs::analysis {

/// Mean and standard error of the mean of independent samples.
struct MeanError {
  double mean = 0.0;
  double error = 0.0;
};
inline MeanError mean_and_error(const std::vector<double>& x) {
  MeanError r;
  const auto n = static_cast<double>(x.size());
  if (x.empty()) return r;
  r.mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  if (x.size() < 2) return r;
  double ss = 0.0;
  for (double v : x) ss += (v - r.mean) * (v - r.mean);
  r.error = std::sqrt(ss / (n - 1.0) / n);
  return r;
}

/// Block means of pairs of blocks (blocks twice as long), to check that blocks are independent.
inline std::vector<double> merge_pairs(const std::vector<double>& x) {
  std::vector<double> out;
  for (std::size_t k = 0; k + 1 < x.size(); k += 2) out.push_back(0.5 * (x[k] + x[k + 1]));
  return out;
}

/// y = intercept + slope x fitted by ordinary least squares.
struct LinearFit {
  long points = 0;               ///< samples used; the other fields are 0 with fewer than 3
  double intercept = 0.0;        ///< [unit of y]
  double slope = 0.0;            ///< [unit of y / unit of x]
  double intercept_error = 0.0;  ///< standard error of the intercept, independent residuals
  double slope_error = 0.0;      ///< standard error of the slope, independent residuals
  double residual_sd = 0.0;      ///< s = sqrt(SSR/(n-2)) [unit of y]
  double r_squared = 0.0;        ///< 1 - SSR/SST [1]; 1 when y is constant and fitted exactly
  double lag1_autocorrelation = 0.0;  ///< rho_1 of consecutive residuals [1]
  /// The slope error for residuals correlated from one sample to the next (AR(1) model):
  /// slope_error sqrt((1 + rho_1)/(1 - rho_1)) for rho_1 > 0, else slope_error. Closely spaced
  /// samples of a vibrating object are far from independent, so this is the honest error.
  double slope_error_correlated = 0.0;
};

/// Least squares on n points:
///   slope = Sxy/Sxx,  intercept = ybar - slope xbar,  s^2 = SSR/(n-2),
///   se(slope) = s/sqrt(Sxx),  se(intercept) = s sqrt(1/n + xbar^2/Sxx),  R^2 = 1 - SSR/Syy,
/// with Sxx = sum (x - xbar)^2, Sxy = sum (x - xbar)(y - ybar), Syy = sum (y - ybar)^2.
inline LinearFit fit_line(const double* x, const double* y, std::size_t n) {
  LinearFit f;
  if (n < 3) return f;
  double xbar = 0.0, ybar = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    xbar += x[i];
    ybar += y[i];
  }
  xbar /= static_cast<double>(n);
  ybar /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - xbar, dy = y[i] - ybar;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  if (!(sxx > 0.0)) return f;  // all x equal: no slope
  f.points = static_cast<long>(n);
  f.slope = sxy / sxx;
  f.intercept = ybar - f.slope * xbar;
  double ssr = 0.0, lag = 0.0, previous = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = y[i] - f.intercept - f.slope * x[i];
    ssr += e * e;
    if (i > 0) lag += e * previous;
    previous = e;
  }
  const double s2 = ssr / static_cast<double>(n - 2);
  f.residual_sd = std::sqrt(s2);
  f.slope_error = std::sqrt(s2 / sxx);
  f.intercept_error = std::sqrt(s2 * (1.0 / static_cast<double>(n) + xbar * xbar / sxx));
  f.r_squared = syy > 0.0 ? 1.0 - ssr / syy : 1.0;
  f.lag1_autocorrelation = ssr > 0.0 ? lag / ssr : 0.0;
  const double rho = std::min(f.lag1_autocorrelation, 0.999);  // cap: rho -> 1 means no information
  f.slope_error_correlated = rho > 0.0 ? f.slope_error * std::sqrt((1.0 + rho) / (1.0 - rho)) : f.slope_error;
  return f;
}

inline LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  return fit_line(x.data(), y.data(), std::min(x.size(), y.size()));
}

/// The 97.5 % quantile of Student's t distribution with `dof` degrees of freedom, so that
/// estimate +- t se is a 95 % confidence interval. Tabulated for dof <= 30; above, the
/// Cornish-Fisher expansion in 1/dof around z = 1.959964 (error < 1e-4 at dof = 31).
/// Written here rather than taken from Boost.Math (which the apps and benchmarks have) because
/// the library's headers depend on Eigen alone; three decimals are what a 95 % interval needs.
inline double student_t_975(long dof) {
  static const double table[30] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                   2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                   2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return 0.0;
  if (dof <= 30) return table[dof - 1];
  const double z = 1.959964, n = static_cast<double>(dof);
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * n * n * n);
}

/// A slope with its 95 % confidence interval: slope +- t_{0.975, n-2} se(slope).
struct SlopeInterval {
  double slope = 0.0;
  double low = 0.0;
  double high = 0.0;
  bool excludes_zero() const { return low > 0.0 || high < 0.0; }
};

inline SlopeInterval slope_interval_95(const LinearFit& f) {
  const double half = student_t_975(f.points - 2) * f.slope_error;
  return {f.slope, f.slope - half, f.slope + half};
}

/// An estimate with its standard error and the degrees of freedom of that error; the 95 %
/// interval is value +- t_{0.975, dof} error. dof = 0: no error estimate (the interval is empty).
struct Estimate {
  double value = 0.0;
  double error = 0.0;
  long dof = 0;
  double half_width_95() const { return student_t_975(dof) * error; }
  double low_95() const { return value - half_width_95(); }
  double high_95() const { return value + half_width_95(); }
  /// The 95 % interval's half-width relative to |value| [1]; infinite without an error estimate.
  double relative_half_width_95() const {
    return dof > 0 && value != 0.0 ? half_width_95() / std::abs(value) : std::numeric_limits<double>::infinity();
  }
};

/// An estimate's 95 % interval as a field ([low, high]; empty without an error estimate).
inline std::vector<double> interval_95(const Estimate& e) {
  return e.dof > 0 ? std::vector<double>{e.low_95(), e.high_95()} : std::vector<double>{};
}

/// The mean of independent results (runs of independent seeds) as an estimate: the standard
/// error from their spread, sd / sqrt(n), with n - 1 degrees of freedom (no error below two).
inline Estimate mean_estimate(const std::vector<double>& x) {
  const MeanError m = mean_and_error(x);
  Estimate e;
  e.value = m.mean;
  e.error = m.error;
  e.dof = x.size() >= 2 ? static_cast<long>(x.size()) - 1 : 0;
  return e;
}

/// Two estimates a and b from the same data, with variances va, vb and covariance c, compared:
/// their difference and its error sqrt(va + vb - 2c) (the covariance counts: estimates from the
/// same samples are correlated, and ignoring it would misjudge the difference either way).
struct Comparison {
  double difference = 0.0;        ///< a - b
  double difference_error = 0.0;  ///< sqrt(va + vb - 2c)
  /// (a - b)/its error; 0 when both are exact and equal, infinite when exact and different.
  double z() const {
    return difference_error > 0.0 ? difference / difference_error : (difference == 0.0 ? 0.0 : std::numeric_limits<double>::infinity());
  }
  /// The two agree at the 95 % level: |a - b| within t_{0.975, dof} of its error.
  bool agree(long dof) const { return std::abs(difference) <= student_t_975(dof) * difference_error; }
};

inline Comparison compare_estimates(double a, double b, double va, double vb, double c) {
  Comparison r;
  r.difference = a - b;
  r.difference_error = std::sqrt(std::max(0.0, va + vb - 2.0 * c));
  return r;
}

}  // namespace springs::analysis
