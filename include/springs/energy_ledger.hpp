#pragma once
/// \file energy_ledger.hpp
/// EnergyLedger: the energy books of a run, fed with E(t) at each sample. Without damping E(t)
/// should stay at E(0); with damping E(t) + dissipated(t) should, the dissipated energy tallied
/// from the damping's power (trapezoid between samples) and from lumps the contacts report
/// (inelastic losses). The ledger keeps the residual E(t) + dissipated(t) - E(0), the largest
/// relative one, and the time it first crossed a tolerance: what a run reports as its energy
/// drift, so that a run that kept its energy can say so and one that did not is seen.

#include <springs/particle_system.hpp>
#include <springs/spring_list.hpp>
#include <springs/types.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

namespace springs {

/// The relative drift a run's books may reach before the run counts as not having kept its
/// energy [1]. 5 %: the exercises' default runs stay below 2.2 % (exercise 4c, damped and
/// tumbling at dt = 0.01, 1.05 to 2.12 % over seeds 1-5: leap-frog's damping force lags half a
/// step and the damping's power jumps at each of its ~1000 contacts, both first order in dt),
/// the undamped ones below 0.4 % with the split-step contact; the exercise's mirror rule
/// drifts by 38 to 89 % over a long undamped run (docs/contacts.md).
inline constexpr double default_drift_tolerance = 0.05;

/// The books. Relative figures are against `scale` (by default |E(0)|, or the sum of the
/// magnitudes of the energy's parts when E(0) is near zero: the caller passes that).
class EnergyLedger {
 public:
  /// `tolerance`: the relative residual beyond which the run has drifted [1]; `dissipative`:
  /// something in the scene removes energy (damping, drag, inelastic contacts), so the books are
  /// E(t) + dissipated(t) - E(0) rather than E(t) - E(0) (the same arithmetic; what it means).
  explicit EnergyLedger(double tolerance, bool dissipative = false)
      : tolerance_(tolerance), dissipative_(dissipative) {}
  EnergyLedger() = default;  ///< default_drift_tolerance, nothing dissipative

  /// The first sample: time t, energy E(0), the scale of relative figures (0: |E(0)|) and the
  /// damping's power at t [energy/time].
  void start(double t, double energy, double scale = 0.0, double power = 0.0) {
    initial_ = energy;
    scale_ = scale > 0.0 ? scale : std::abs(energy);
    t_last_ = t;
    power_last_ = power;
    dissipated_ = 0.0;
    residual_ = 0.0;
    max_relative_ = 0.0;
    max_time_ = t;
    first_crossing_ = std::numeric_limits<double>::quiet_NaN();
    samples_ = 1;
  }

  /// Energy removed by something other than the damping's power since the last sample (the
  /// inelastic loss 1/2 mu (1 - e^2) u^2 of contacts) [energy].
  void add_dissipated(double energy) { dissipated_ += energy; }

  /// A sample: time t, energy E(t), the damping's power at t (the rate it removes energy,
  /// >= 0; dissipation_rate) [energy/time]. The power is integrated by the trapezoid rule
  /// between samples, which errs by O(interval^2) where the power is smooth.
  void record(double t, double energy, double power = 0.0) {
    dissipated_ += 0.5 * (t - t_last_) * (power_last_ + power);
    t_last_ = t;
    power_last_ = power;
    residual_ = energy + dissipated_ - initial_;
    const double relative = scale_ > 0.0 ? std::abs(residual_) / scale_ : std::abs(residual_);
    if (relative > max_relative_) {
      max_relative_ = relative;
      max_time_ = t;
    }
    if (relative > tolerance_ && std::isnan(first_crossing_)) first_crossing_ = t;
    ++samples_;
  }

  double initial() const { return initial_; }            ///< E(0) [energy]
  double scale() const { return scale_; }                ///< what relative figures are against [energy]
  double tolerance() const { return tolerance_; }        ///< [1]
  double dissipated() const { return dissipated_; }      ///< tallied so far [energy]
  double residual() const { return residual_; }          ///< E(t) + dissipated(t) - E(0) at the last sample [energy]
  double relative_residual() const { return scale_ > 0.0 ? residual_ / scale_ : residual_; }  ///< [1]
  double max_relative_residual() const { return max_relative_; }  ///< largest |residual| / scale [1]
  double max_residual_time() const { return max_time_; }  ///< when it was reached [time]
  /// First sample whose |residual| / scale exceeded the tolerance; NaN if none did [time].
  double first_crossing_time() const { return first_crossing_; }
  /// Whether every sample stayed within the tolerance.
  bool kept() const { return std::isnan(first_crossing_); }
  long samples() const { return samples_; }
  bool dissipative() const { return dissipative_; }  ///< the books count dissipated energy
  /// What the books check, for reports.
  const char* balance() const { return dissipative_ ? "E(t) + dissipated(t) - E(0)" : "E(t) - E(0)"; }

 private:
  double tolerance_ = default_drift_tolerance;
  bool dissipative_ = false;
  double initial_ = 0.0;
  double scale_ = 0.0;
  double t_last_ = 0.0;
  double power_last_ = 0.0;
  double dissipated_ = 0.0;
  double residual_ = 0.0;
  double max_relative_ = 0.0;
  double max_time_ = 0.0;
  double first_crossing_ = std::numeric_limits<double>::quiet_NaN();
  long samples_ = 0;
};

/// The ledger's field table (springs/io/describe.hpp): a run's energy drift.
template <class F>
void describe(F& f, const EnergyLedger& l) {
  f.field("balance", std::string(l.balance()), "", "what the books check: E(t) - E(0), or with dissipation E(t) + dissipated(t) - E(0)");
  f.field("initial", l.initial(), "energy", "E(0), the total energy at the first sample");
  f.field("dissipated", l.dissipated(), "energy", "energy dissipated up to the last sample (damping, drag, inelastic contacts)");
  f.answer("max_drift", l.max_relative_residual(), "1", "largest |balance| / |E(0)| over the samples");
  f.field("max_drift_time", l.max_residual_time(), "time", "when it was reached");
  f.field("final_drift", l.relative_residual(), "1", "balance / |E(0)| at the last sample");
  f.field("tolerance", l.tolerance(), "1", "the relative drift beyond which the run has not kept its energy (--drift-tolerance)");
  const double crossed = l.first_crossing_time();
  f.field("first_crossing_time", std::isnan(crossed) ? std::optional<double>() : std::optional<double>(crossed), "time",
          "first sample beyond the tolerance (null: none)");
  f.answer("kept", l.kept(), "", "the books balance: every sample within the tolerance");
  f.field("samples", l.samples(), "1", "samples the books were kept at");
}

/// The power the spring damping (Eq. 5) and a linear drag -c v on the free particles remove at
/// velocities `v` (at the instant of s.x) [energy/time]:
///   P = sum_springs kd (r^ . (v_a - v_b))^2 + sum_free c |v_i|^2 >= 0,   r^ = (x_a - x_b)/|x_a - x_b|.
template <int Dim>
double dissipation_rate(const ParticleSystem<Dim>& s, const SpringList& springs, const Matrix<Dim>& v,
                        double drag = 0.0) {
  double p = 0.0;
  for (Index a = 0; a < springs.particle_count(); ++a) {
    for (Index k = springs.offsets[a]; k < springs.offsets[a + 1]; ++k) {
      const double kd = springs.kd[static_cast<std::size_t>(k)];
      if (kd == 0.0) continue;
      const Index b = springs.other[static_cast<std::size_t>(k)];
      const Vector<Dim> r = s.x.row(a) - s.x.row(b);
      const double rate = r.dot(v.row(a) - v.row(b)) / r.norm();
      p += kd * rate * rate;
    }
  }
  if (drag > 0.0) {
    for (Index i = 0; i < s.size(); ++i) {
      if (!s.is_fixed(i)) p += drag * v.row(i).squaredNorm();
    }
  }
  return p;
}

}  // namespace springs
