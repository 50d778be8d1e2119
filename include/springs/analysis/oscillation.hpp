#pragma once
/// \file oscillation.hpp
/// Turning points, periods, amplitude decay and energy variation of sampled oscillations.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace springs::analysis {

/// A turning point (local maximum or minimum) of a sampled signal.
struct Extremum {
  double time = 0.0;
  double value = 0.0;
  bool maximum = false;
};

/// Local extrema of y(t) from samples, each refined by the parabola through the three samples
/// around it (error O(h^3) in the value for smooth y and sample spacing h, instead of O(h^2)).
/// Plateaus of equal samples are skipped; the end points are not extrema.
inline std::vector<Extremum> find_extrema(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<Extremum> out;
  const std::size_t n = std::min(t.size(), y.size());
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double d1 = y[i] - y[i - 1];
    const double d2 = y[i + 1] - y[i];
    const bool is_max = d1 > 0.0 && d2 <= 0.0;
    const bool is_min = d1 < 0.0 && d2 >= 0.0;
    if (!is_max && !is_min) continue;
    // Parabola through (t[i-1], y[i-1]), (t[i], y[i]), (t[i+1], y[i+1]) with uniform spacing h.
    const double h = 0.5 * (t[i + 1] - t[i - 1]);
    const double curvature = y[i + 1] - 2.0 * y[i] + y[i - 1];
    double shift = 0.0, value = y[i];
    if (curvature != 0.0) {
      shift = 0.5 * (y[i - 1] - y[i + 1]) / curvature;  // in units of h, within [-1/2, 1/2]
      value = y[i] - 0.25 * (y[i - 1] - y[i + 1]) * shift;
    }
    out.push_back(Extremum{t[i] + shift * h, value, is_max});
  }
  return out;
}

/// Mean period from successive maxima [time]; NaN with fewer than two maxima.
inline double mean_period(const std::vector<Extremum>& extrema) {
  double first = 0.0, last = 0.0;
  int count = 0;
  for (const auto& e : extrema) {
    if (!e.maximum) continue;
    if (count == 0) first = e.time;
    last = e.time;
    ++count;
  }
  if (count < 2) return std::numeric_limits<double>::quiet_NaN();
  return (last - first) / (count - 1);
}

/// Result of an amplitude-decay measurement.
struct DecayMeasurement {
  double initial_amplitude = 0.0;  ///< |y - centre| at t = 0 [unit of y]
  double time_to_fraction = std::numeric_limits<double>::quiet_NaN();  ///< when the amplitude reaches fraction * initial [time]
  double decay_rate = std::numeric_limits<double>::quiet_NaN();        ///< gamma of a fit A = A0 exp(-gamma t) [1/time]
  int turning_points = 0;          ///< extrema used
};

/// The time at which the amplitude |y - centre| of a decaying oscillation falls to
/// `fraction` of its initial value y0: the amplitudes at successive turning points A_k (with A_0
/// the start, a turning point when the system starts at rest) are interpolated in log A, i.e.
/// assuming exponential decay between turning points, exact for the damped oscillator whose
/// turning-point amplitudes are A0 exp(-gamma t_k). Also a least-squares fit of ln A_k against
/// t_k for the decay rate. NaN when the amplitude never gets that low.
inline DecayMeasurement measure_decay(const std::vector<double>& t, const std::vector<double>& y, double centre,
                                      double fraction) {
  DecayMeasurement m;
  if (t.empty() || y.empty()) return m;
  std::vector<double> times{t.front()};
  std::vector<double> amps{std::abs(y.front() - centre)};
  for (const auto& e : find_extrema(t, y)) {
    times.push_back(e.time);
    amps.push_back(std::abs(e.value - centre));
  }
  m.initial_amplitude = amps.front();
  m.turning_points = static_cast<int>(times.size()) - 1;
  const double target = fraction * m.initial_amplitude;
  for (std::size_t k = 1; k < amps.size(); ++k) {
    if (amps[k] <= target && amps[k] > 0.0 && amps[k - 1] > 0.0) {
      const double la = std::log(amps[k - 1]), lb = std::log(amps[k]), lt = std::log(target);
      m.time_to_fraction = times[k - 1] + (la - lt) / (la - lb) * (times[k] - times[k - 1]);
      break;
    }
  }
  // Fit ln A = ln A0 - gamma t over all turning points with A > 0.
  double st = 0, sl = 0, stt = 0, stl = 0;
  int n = 0;
  for (std::size_t k = 0; k < amps.size(); ++k) {
    if (!(amps[k] > 0.0)) continue;
    const double l = std::log(amps[k]);
    st += times[k];
    sl += l;
    stt += times[k] * times[k];
    stl += times[k] * l;
    ++n;
  }
  if (n >= 2) {
    const double denom = n * stt - st * st;
    if (denom != 0.0) m.decay_rate = -(n * stl - st * sl) / denom;
  }
  return m;
}

/// The largest relative spread (max E - min E)/|mean E| of E(t) over consecutive windows of one
/// period each (only complete windows count) [1]. NaN if no complete window fits.
inline double max_variation_per_period(const std::vector<double>& t, const std::vector<double>& e, double period) {
  double worst = std::numeric_limits<double>::quiet_NaN();
  if (t.empty() || !(period > 0.0)) return worst;
  const double t0 = t.front();
  std::size_t i = 0;
  const std::size_t n = std::min(t.size(), e.size());
  for (long window = 0;; ++window) {
    const double begin = t0 + window * period, end = begin + period;
    if (t[n - 1] < end) break;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0.0;
    std::size_t count = 0;
    for (; i < n && t[i] <= end; ++i) {
      lo = std::min(lo, e[i]);
      hi = std::max(hi, e[i]);
      sum += e[i];
      ++count;
    }
    if (i > 0) --i;  // the window's end sample also starts the next window
    if (count == 0) continue;
    const double variation = (hi - lo) / std::abs(sum / static_cast<double>(count));
    worst = std::isnan(worst) ? variation : std::max(worst, variation);
  }
  return worst;
}

}  // namespace springs::analysis
