#pragma once
/// \file oscillation.hpp
/// Turning points, periods, amplitude decay and energy variation of sampled oscillations, each
/// measured one sample at a time (no series stored: a run of any length measures in constant
/// memory); turning points, period and decay also over stored samples.

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace springs::analysis {

/// A turning point (local maximum or minimum) of a sampled signal.
struct Extremum {
  double time = 0.0;
  double value = 0.0;
  bool maximum = false;
};

/// The turning points of a signal sampled one value at a time, without storing it: each local
/// extremum refined by the parabola through the three samples around it (error O(h^3) in the
/// value for smooth y and sample spacing h, instead of O(h^2)). Plateaus of equal samples are
/// skipped; the end points are not extrema.
class TurningPoints {
 public:
  /// The next sample; the extremum at the sample before it, if that was one.
  std::optional<Extremum> add(double t, double y) {
    if (n_ == 3) {
      t_[0] = t_[1], t_[1] = t_[2];
      y_[0] = y_[1], y_[1] = y_[2];
      n_ = 2;
    }
    t_[n_] = t;
    y_[n_] = y;
    if (++n_ < 3) return std::nullopt;
    const double d1 = y_[1] - y_[0];
    const double d2 = y_[2] - y_[1];
    const bool is_max = d1 > 0.0 && d2 <= 0.0;
    const bool is_min = d1 < 0.0 && d2 >= 0.0;
    if (!is_max && !is_min) return std::nullopt;
    // Parabola through the three samples with uniform spacing h.
    const double h = 0.5 * (t_[2] - t_[0]);
    const double curvature = y_[2] - 2.0 * y_[1] + y_[0];
    double shift = 0.0, value = y_[1];
    if (curvature != 0.0) {
      shift = 0.5 * (y_[0] - y_[2]) / curvature;  // in units of h, within [-1/2, 1/2]
      value = y_[1] - 0.25 * (y_[0] - y_[2]) * shift;
    }
    return Extremum{t_[1] + shift * h, value, is_max};
  }

 private:
  double t_[3] = {0.0, 0.0, 0.0}, y_[3] = {0.0, 0.0, 0.0};
  int n_ = 0;
};

/// Local extrema of y(t) from stored samples (TurningPoints over them).
inline std::vector<Extremum> find_extrema(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<Extremum> out;
  TurningPoints points;
  const std::size_t n = std::min(t.size(), y.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (const auto e = points.add(t[i], y[i])) out.push_back(*e);
  }
  return out;
}

/// Mean period from successive maxima, fed one turning point at a time [time].
class PeriodMeter {
 public:
  void add(const Extremum& e) {
    if (!e.maximum) return;
    if (count_ == 0) first_ = e.time;
    last_ = e.time;
    ++count_;
  }
  /// NaN with fewer than two maxima.
  double period() const {
    if (count_ < 2) return std::numeric_limits<double>::quiet_NaN();
    return (last_ - first_) / (count_ - 1);
  }

 private:
  double first_ = 0.0, last_ = 0.0;
  int count_ = 0;
};

/// Mean period from successive maxima [time]; NaN with fewer than two maxima.
inline double mean_period(const std::vector<Extremum>& extrema) {
  PeriodMeter meter;
  for (const auto& e : extrema) meter.add(e);
  return meter.period();
}

/// Result of an amplitude-decay measurement.
struct DecayMeasurement {
  double initial_amplitude = 0.0;  ///< |y - centre| at t = 0 [unit of y]
  double time_to_fraction = std::numeric_limits<double>::quiet_NaN();  ///< when the amplitude reaches fraction * initial [time]
  double decay_rate = std::numeric_limits<double>::quiet_NaN();        ///< gamma of a fit A = A0 exp(-gamma t) [1/time]
  int turning_points = 0;          ///< extrema used
};

/// The time at which the amplitude |y - centre| of a decaying oscillation falls to `fraction`
/// of its initial value y0, fed one sample at a time: the amplitudes at successive turning
/// points A_k (with A_0 the start, a turning point when the system starts at rest) are
/// interpolated in log A, i.e. assuming exponential decay between turning points, exact for the
/// damped oscillator whose turning-point amplitudes are A0 exp(-gamma t_k). Also a
/// least-squares fit of ln A_k against t_k for the decay rate.
class DecayMeter {
 public:
  DecayMeter(double centre, double fraction) : centre_(centre), fraction_(fraction) {}

  void add(double t, double y) {
    if (!started_) {
      started_ = true;
      m_.initial_amplitude = std::abs(y - centre_);
      point(t, m_.initial_amplitude);
    }
    if (const auto e = points_.add(t, y)) {
      ++m_.turning_points;
      point(e->time, std::abs(e->value - centre_));
    }
  }
  /// time_to_fraction NaN when the amplitude never got that low.
  DecayMeasurement result() const {
    DecayMeasurement m = m_;
    if (n_ >= 2) {
      const double denom = n_ * stt_ - st_ * st_;
      if (denom != 0.0) m.decay_rate = -(n_ * stl_ - st_ * sl_) / denom;
    }
    return m;
  }

 private:
  void point(double t, double a) {
    const double target = fraction_ * m_.initial_amplitude;
    if (m_.turning_points > 0 && std::isnan(m_.time_to_fraction) && a <= target && a > 0.0 && a_prev_ > 0.0) {
      const double la = std::log(a_prev_), lb = std::log(a), lt = std::log(target);
      m_.time_to_fraction = t_prev_ + (la - lt) / (la - lb) * (t - t_prev_);
    }
    t_prev_ = t;
    a_prev_ = a;
    if (!(a > 0.0)) return;  // the fit of ln A = ln A0 - gamma t takes the turning points with A > 0
    const double l = std::log(a);
    st_ += t;
    sl_ += l;
    stt_ += t * t;
    stl_ += t * l;
    ++n_;
  }
  double centre_, fraction_;
  bool started_ = false;
  TurningPoints points_;
  DecayMeasurement m_;
  double t_prev_ = 0.0, a_prev_ = 0.0;
  double st_ = 0, sl_ = 0, stt_ = 0, stl_ = 0;
  int n_ = 0;
};

/// The decay of stored samples (DecayMeter over them); NaN when the amplitude never gets that low.
inline DecayMeasurement measure_decay(const std::vector<double>& t, const std::vector<double>& y, double centre,
                                      double fraction) {
  DecayMeter meter(centre, fraction);
  const std::size_t n = std::min(t.size(), y.size());
  for (std::size_t i = 0; i < n; ++i) meter.add(t[i], y[i]);
  return meter.result();
}

/// The largest relative spread (max E - min E)/|mean E| of E(t) over consecutive windows of one
/// period each [1], fed one sample at a time. Window k spans [t0 + k period, t0 + (k+1) period]
/// and shares its end sample with the next; only complete windows count.
class EnergyVariationMeter {
 public:
  explicit EnergyVariationMeter(double period) : period_(period) {}

  void add(double t, double e) {
    if (!(period_ > 0.0)) return;  // no windows: no answer (NaN)
    if (!started_) {
      started_ = true;
      t0_ = t;
      end_ = t0_ + period_;
    } else {
      while (t > end_) {  // the window is complete: the next one starts at its last sample
        close();
        ++window_;
        end_ = t0_ + static_cast<double>(window_) * period_ + period_;
        open(t_last_, e_last_);
      }
    }
    include(t, e);
  }
  /// NaN if no complete window fits.
  double result() const {
    double worst = worst_;
    if (started_ && count_ > 0 && t_last_ >= end_) worst = std::isnan(worst) ? variation() : std::max(worst, variation());
    return worst;
  }

 private:
  void include(double t, double e) {
    lo_ = std::min(lo_, e);
    hi_ = std::max(hi_, e);
    sum_ += e;
    ++count_;
    t_last_ = t;
    e_last_ = e;
  }
  void open(double t, double e) {
    lo_ = std::numeric_limits<double>::infinity();
    hi_ = -lo_;
    sum_ = 0.0;
    count_ = 0;
    include(t, e);
  }
  void close() { worst_ = std::isnan(worst_) ? variation() : std::max(worst_, variation()); }
  double variation() const { return (hi_ - lo_) / std::abs(sum_ / static_cast<double>(count_)); }

  double period_;
  bool started_ = false;
  double t0_ = 0.0, end_ = 0.0;
  long window_ = 0;
  double lo_ = std::numeric_limits<double>::infinity(), hi_ = -std::numeric_limits<double>::infinity(), sum_ = 0.0;
  long count_ = 0;
  double t_last_ = 0.0, e_last_ = 0.0;
  double worst_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace springs::analysis
