#pragma once
/// \file spring_pair.hpp
/// Exercise 2 (section 3.2): two particles and one spring, parts a to d.
///   a) the motion;  b) energies, and the largest dt with less than 1 % energy variation per
///   oscillation (leap-frog and explicit Euler);  c) damped: the time for the amplitude to fall
///   to 10 %, numerically for several dt and analytically;  d) the rotating spring: angular
///   momentum, length, angular velocity, equilibrium length.
/// Each part runs the scene of scenes/two_body.hpp and returns a described result; apps and
/// tests run the same code. A signal stops a part with springs::Interrupted.

#include <springs/analysis/oscillation.hpp>
#include <springs/analysis/rotating_spring.hpp>
#include <springs/analysis/step_halving.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/interrupt.hpp>
#include <springs/io/csv_writer.hpp>
#include <springs/io/describe.hpp>
#include <springs/scenes/two_body.hpp>
#include <springs/simulation.hpp>
#include <springs/stability.hpp>
#include <springs/time_step.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace springs::experiments {

/// How the parts are run. Defaults are the exercise's values.
struct SpringPairSettings {
  IntegratorKind integrator = IntegratorKind::leapfrog;  ///< for every part's time series
  double tolerance = 1e-6;       ///< atol = rtol of the adaptive integrators (dopri5, tsit5) [1]
  double dt = 1e-3;              ///< time step of the time series [time]
  double t_end = 10.0;           ///< length of each part's time series [time]
  long sample_every = 10;        ///< CSV row every this many steps
  double damped_kd = 0.5;        ///< kd of part c [force time/length]
  double rotation_speed = 5.0;   ///< speed of each mass in part d [length/time]
  double energy_tolerance = 0.01;  ///< part b: allowed energy variation per oscillation [1]
  long sweep_periods = 20;       ///< part b: oscillations simulated per dt
  double fraction = 0.1;         ///< part c: amplitude fraction to reach [1]
  std::vector<double> decay_dts = {0.001, 0.002, 0.005, 0.01, 0.02, 0.05};  ///< part c: time steps [time]
};

/// Part c's scene (the damped spring) and its duration: t_end or 1.5 times the analytic decay
/// time, whichever is longer [time].
inline scenes::TwoBodyDefinition damped_body(const scenes::TwoBodyDefinition& body, const SpringPairSettings& s) {
  scenes::TwoBodyDefinition b = body;
  b.kd = s.damped_kd;
  return b;
}
inline double damped_duration(const scenes::TwoBodyDefinition& body, const SpringPairSettings& s) {
  return std::max(s.t_end, 1.5 * analysis::damped_spring_decay_time(body.mass, s.damped_kd, s.fraction));
}
/// Part d's scene: the masses start with opposite velocities perpendicular to the spring.
inline scenes::TwoBodyDefinition rotating_body(const scenes::TwoBodyDefinition& body, const SpringPairSettings& s) {
  scenes::TwoBodyDefinition b = body;
  b.speed = s.rotation_speed;
  return b;
}

/// Does nothing at each step (no frames).
struct NoPairObserver {
  void operator()(double, const scenes::TwoBodyModel&) const {}
};

namespace detail {

/// Runs the two-body system with `kind` (at tolerance `tol` if adaptive) for `t_end` at `dt`
/// and calls sample(t, model, v_n) every `every` steps and on_step(t, model) after it. run()
/// checks the energy (EnergyGuard): the system is closed, so runaway growth means the
/// integrator is unstable at this dt, and the run stops with SimulationError. A signal throws
/// Interrupted.
template <class Sample, class OnStep = NoPairObserver>
RunResult simulate_pair(const scenes::TwoBodyDefinition& body, IntegratorKind kind, double tol, double dt, double t_end,
                        long every, Sample&& sample, OnStep&& on_step = OnStep{}) {
  return with_integrator(kind, [&](auto integrator) {
    set_tolerance(integrator, tol);
    auto model = scenes::make_two_body(body);
    const auto est = estimate_stability(model.system, model.forces.template get<SpringForce>().springs);
    RunSettings rs;
    rs.dt = dt;
    rs.steps = step_count(t_end, dt, "the duration");
    rs.sample_every = every;
    rs.stability_limit = stable_time_step<decltype(integrator)>(est.omega_max, est.damping_rate);
    const RunResult r = run_synchronized(model, integrator, rs, [&](long, double t, const Matrix2& v) {
      sample(t, model, v);
      on_step(t, model);
      return true;
    });
    if (r.status == RunStatus::interrupted) throw Interrupted{};
    return r;
  });
}

inline double spring_length(const scenes::TwoBodyModel& m) { return (m.system.x.row(1) - m.system.x.row(0)).norm(); }

/// The discretisation error of `answer`, measured at dt, from `at(dt/2)` and `at(dt/4)`
/// (analysis::step_halving_error). An adaptive integrator's dt is only its output interval
/// (its error is set by the tolerance), so halving it measures nothing of the kind: no estimate
/// (error 0, and the two runs are not made).
template <class At>
analysis::StepHalvingError discretisation_error(IntegratorKind kind, double answer, double dt, At&& at) {
  const bool adaptive = with_integrator(kind, [](auto i) { return is_adaptive_v<decltype(i)>; });
  if (adaptive) {
    analysis::StepHalvingError none;
    none.value = answer;
    return none;
  }
  return analysis::step_halving_error(answer, at(dt / 2), at(dt / 4));
}

/// The mean length of a rotating spring where its acceleration vanishes (l'' = 0 exactly where
/// U'(l) = 0), fed one sampled length at a time: l interpolated where the second difference of
/// the lengths changes sign.
class EquilibriumLength {
 public:
  void add(double length) {
    if (n_ == 4) {
      for (int k = 0; k < 3; ++k) l_[k] = l_[k + 1];
      n_ = 3;
    }
    l_[n_++] = length;
    if (n_ < 4) return;
    const double a0 = l_[2] - 2 * l_[1] + l_[0];
    const double a1 = l_[3] - 2 * l_[2] + l_[1];
    if ((a0 < 0) != (a1 < 0)) {
      const double w = a0 / (a0 - a1);
      sum_ += l_[1] + w * (l_[2] - l_[1]);
      ++crossings_;
    }
  }
  /// NaN when the second difference never changed sign [length].
  double value() const { return crossings_ > 0 ? sum_ / crossings_ : std::numeric_limits<double>::quiet_NaN(); }

 private:
  double l_[4] = {0.0, 0.0, 0.0, 0.0};
  int n_ = 0;
  double sum_ = 0.0;
  int crossings_ = 0;
};

}  // namespace detail

/// Plans the time series' step over the parts that run (part c has its own damping): --dt is
/// checked against the lowest stability limit among them, and every run's step count (each
/// part's duration at dt, part c's at each of decay_dts) before any output. Throws
/// std::invalid_argument (exit 2 in the apps) naming the refused value.
inline TimeStepPlan plan_spring_pair(const scenes::TwoBodyDefinition& body, const SpringPairSettings& s,
                                     const std::vector<char>& parts, TimeStepRequest request) {
  StabilityEstimate est;
  double lowest = std::numeric_limits<double>::infinity();
  for (char part : parts) {
    const auto b = part == 'c' ? damped_body(body, s) : body;
    const auto model = scenes::make_two_body(b);
    const auto e = estimate_stability(model.system, model.forces.get<SpringForce>().springs);
    if (!(e.omega_max > 0.0)) {  // a spring always has a mode: the estimate overflowed
      throw std::invalid_argument("part " + std::string(1, part) + ": the stability estimate overflows (ks/m = " +
                                  io::format_number(b.ks / b.mass) + "): the parameters are too extreme to simulate");
    }
    const double limit = stable_time_step(s.integrator, e);
    if (limit < lowest || lowest == std::numeric_limits<double>::infinity()) {
      lowest = limit;
      est = e;
    }
  }
  const TimeStepPlan plan = plan_time_step(s.integrator, est, request);
  // Parts a and d run again at dt/2 and dt/4 for the discretisation error of their answers, as
  // does each of part c's decay_dts.
  for (char part : parts) {
    const double duration = part == 'c' ? damped_duration(body, s) : s.t_end;
    step_count(duration, plan.dt, "--t-end");
    if (part == 'a' || part == 'd') step_count(duration, plan.dt / 4, "--t-end at dt/4");
  }
  if (std::find(parts.begin(), parts.end(), 'c') != parts.end()) {
    for (double dt : s.decay_dts) {
      step_count(damped_duration(body, s), dt, "part c's duration with --decay-dts");
      step_count(damped_duration(body, s), dt / 4, "part c's duration with --decay-dts at dt/4");
    }
  }
  return plan;
}

// ---- part a: the motion ------------------------------------------------------------------------

/// One row of a_motion.csv.
struct MotionSample {
  double t = 0.0;
  Matrix2 x = Matrix2::Zero(2, 2);  ///< the two positions [length]
  double length = 0.0;              ///< |x2 - x1| [length]
};
template <class F>
void describe(F& f, const MotionSample& s) {
  f.field("t", s.t, "time", "time of the sample");
  f.field("x1", s.x(0, 0), "length", "particle 1, x");
  f.field("y1", s.x(0, 1), "length", "particle 1, y");
  f.field("x2", s.x(1, 0), "length", "particle 2, x");
  f.field("y2", s.x(1, 1), "length", "particle 2, y");
  f.field("spring_length", s.length, "length", "distance between the particles");
}

struct MotionResult {
  double period_numeric = 0.0;   ///< mean period of the spring length [time]
  double period_error = 0.0;     ///< its discretisation error, by step halving [time]
  double period_order = 0.0;     ///< the observed order of that error (NaN: not asymptotic) [1]
  double period_analytic = 0.0;  ///< 2 pi / sqrt(2 ks/m) [time]
  double length_min = 0.0, length_max = 0.0;  ///< [length]
  double centre_of_mass_max_drift = 0.0;      ///< largest |x_cm - x_cm(0)| [length]
  std::string answer;
};
template <class F>
void describe(F& f, const MotionResult& r) {
  f.answer("period_numeric", r.period_numeric, r.period_error, "time",
           "mean period of the spring length's oscillation; its error is the discretisation error, by step halving (0: "
           "none for an adaptive integrator)");
  f.field("period_error_order", r.period_order, "1", "observed order of that error (null: dt outside the asymptotic range)");
  f.answer("period_analytic", r.period_analytic, "time", "2 pi / sqrt(2 ks/m) (reduced mass m/2)");
  f.field("length_min", r.length_min, "length", "shortest spring length");
  f.field("length_max", r.length_max, "length", "longest spring length");
  f.field("centre_of_mass_max_drift", r.centre_of_mass_max_drift, "length", "largest drift of the centre of mass along x");
  f.answer("answer", r.answer, "", "the answer in words");
}

/// Part a: the particles released at rest with the spring stretched; a row of `csv` every
/// sample_every steps.
template <class OnStep = NoPairObserver>
MotionResult run_motion(const scenes::TwoBodyDefinition& body, const SpringPairSettings& s, io::CsvWriter* csv,
                        OnStep&& on_step = OnStep{}) {
  double x_cm_drift = 0.0;
  double length_min = std::numeric_limits<double>::infinity(), length_max = -length_min;
  const double x_cm0 = 0.5 * body.separation;
  MotionSample row;
  analysis::TurningPoints turning;
  analysis::PeriodMeter period_meter;
  long n = 0;
  detail::simulate_pair(body, s.integrator, s.tolerance, s.dt, s.t_end, 1, [&](double time, const scenes::TwoBodyModel& m, const Matrix2&) {
    const double length = detail::spring_length(m);
    if (const auto e = turning.add(time, length)) period_meter.add(*e);
    length_min = std::min(length_min, length);
    length_max = std::max(length_max, length);
    x_cm_drift = std::max(x_cm_drift, std::abs(m.system.centre_of_mass()[0] - x_cm0));
    if (csv && n % s.sample_every == 0) {
      row.t = time;
      row.x = m.system.x;
      row.length = length;
      io::write_row(*csv, row);
    }
    ++n;
  }, on_step);
  // The same period at dt/2 and dt/4, without output, give its discretisation error.
  const auto period_at = [&](double dt) {
    analysis::TurningPoints points;
    analysis::PeriodMeter meter;
    detail::simulate_pair(body, s.integrator, s.tolerance, dt, s.t_end, 1, [&](double time, const scenes::TwoBodyModel& m, const Matrix2&) {
      if (const auto e = points.add(time, detail::spring_length(m))) meter.add(*e);
    });
    return meter.period();
  };
  MotionResult r;
  const auto period = detail::discretisation_error(s.integrator, period_meter.period(), s.dt, period_at);
  r.period_numeric = period.value;
  r.period_error = period.error;
  r.period_order = period.order;
  r.period_analytic = scenes::two_body_period(body);
  r.length_min = length_min;
  r.length_max = length_max;
  r.centre_of_mass_max_drift = x_cm_drift;
  std::ostringstream a;
  a << "The particles, released at rest with the spring stretched by " << body.separation - body.rest_length
    << ", oscillate symmetrically about their fixed centre of mass (x = " << x_cm0 << ", drift " << x_cm_drift
    << "): the length swings between " << r.length_min << " and " << r.length_max << " with period " << r.period_numeric
    << " +- " << r.period_error << " (discretisation error, by step halving; analytic 2 pi / sqrt(2 ks/m) = " << r.period_analytic << ").";
  r.answer = a.str();
  return r;
}

// ---- part b: energies and the largest dt under the tolerance ----------------------------------

/// One row of the energy time series (b_energy.csv).
struct PairEnergySample {
  double t = 0.0;
  Energies energies;
};
template <class F>
void describe(F& f, const PairEnergySample& s) {
  f.field("t", s.t, "time", "time of the sample");
  describe(f, s.energies);
}

/// One row of part c's time series (c_damped.csv): the energies and the spring length.
struct DampedSample {
  PairEnergySample energy;
  double length = 0.0;  ///< [length]
};
template <class F>
void describe(F& f, const DampedSample& s) {
  describe(f, s.energy);
  f.field("spring_length", s.length, "length", "distance between the particles");
}

/// One dt of part b's sweep (a row of b_dt_sweep_<integrator>.csv).
struct DtSweepPoint {
  double dt = 0.0;         ///< [time]
  double omega_dt = 0.0;   ///< omega0 dt [1]
  double variation = 0.0;  ///< largest relative energy variation per oscillation (inf: blew up) [1]
};
template <class F>
void describe(F& f, const DtSweepPoint& p) {
  f.field("dt", p.dt, "time", "time step");
  f.field("omega_dt", p.omega_dt, "1", "omega0 dt, omega0 = sqrt(2 ks/m)");
  f.field("energy_variation_per_oscillation", p.variation, "1",
          "largest relative energy variation over one oscillation (inf: the run blew up)");
}

/// The largest dt under the tolerance for one integrator, and the sweep that found it.
struct DtSweep {
  std::string integrator;
  std::vector<DtSweepPoint> points;  ///< the geometric grid of dt
  std::optional<double> largest_dt;  ///< none when no dt passed, or none failed after one passed [time]
  std::optional<double> omega_dt;    ///< omega0 times it [1]
};
template <class F>
void describe(F& f, const DtSweep& s) {
  f.answer("largest_dt", s.largest_dt, "time", "largest dt with less than the tolerance of energy variation per oscillation");
  f.field("omega_dt", s.omega_dt, "1", "omega0 times it");
}

struct EnergyResult {
  double energy_initial = 0.0;          ///< E_tot(0) [energy]
  double energy_variation = 0.0;        ///< largest relative variation per oscillation at dt [1]
  double leapfrog_limit = 0.0;          ///< 2/omega_max [time]
  double tolerance = 0.0;               ///< the allowed variation per oscillation [1]
  DtSweep leapfrog, euler;              ///< the sweeps of part b
  double energy_change = 0.0;           ///< (E(end) - E(0)) / E(0) [1]
  std::string answer;
};
template <class F>
void describe(F& f, const EnergyResult& r) {
  f.field("energy_initial", r.energy_initial, "energy", "total energy at t = 0");
  f.answer("energy_variation_per_oscillation", r.energy_variation, "1",
           "largest relative energy variation over one oscillation at --dt");
  f.field("leapfrog_stability_limit_dt", r.leapfrog_limit, "time", "leap-frog's stability limit 2/omega");
  f.field("tolerance", r.tolerance, "1", "the allowed relative energy variation per oscillation");
  f.group("largest_dt_under_tolerance", [&r](auto& g) {
    g.group("leapfrog", r.leapfrog, "leap-frog");
    g.group("euler", r.euler, "explicit Euler");
  }, "the largest dt under the tolerance, by bisection after a geometric sweep");
  f.field("energy_change_over_run", r.energy_change, "1", "(E(t_end) - E(0)) / E(0)");
  f.answer("answer", r.answer, "", "the answer in words");
}

namespace detail {

/// Largest relative energy variation per oscillation at dt, or +inf if the run blew up.
inline double energy_variation(const scenes::TwoBodyDefinition& body, IntegratorKind kind, double tol, double dt,
                               long periods) {
  const double period = scenes::two_body_period(body);
  analysis::EnergyVariationMeter meter(period);
  try {
    simulate_pair(body, kind, tol, dt, periods * period, 1, [&](double time, const scenes::TwoBodyModel& m, const Matrix2& v) {
      meter.add(time, m.energies(v).total());
    });
  } catch (const SimulationError&) {
    return std::numeric_limits<double>::infinity();
  }
  const double var = meter.result();
  return std::isnan(var) ? std::numeric_limits<double>::infinity() : var;
}

/// A geometric grid from 1e-5 to 2.2/omega (just past the leap-frog limit 2/omega), then
/// bisection between the last dt that passed and the first that failed.
inline DtSweep dt_sweep(const scenes::TwoBodyDefinition& body, const SpringPairSettings& s, IntegratorKind kind) {
  DtSweep r;
  r.integrator = integrator_name(kind);
  const double omega = scenes::two_body_omega(body);
  double last_pass = 0.0, first_fail = 0.0;
  const int points = 36;
  const double lo = 1e-5, hi = 2.2 / omega;
  for (int i = 0; i < points; ++i) {
    const double dt = lo * std::pow(hi / lo, static_cast<double>(i) / (points - 1));
    const double var = energy_variation(body, kind, s.tolerance, dt, s.sweep_periods);
    r.points.push_back({dt, omega * dt, var});
    if (var < s.energy_tolerance) {
      last_pass = dt;
    } else if (first_fail == 0.0 && last_pass > 0.0) {
      first_fail = dt;
    }
  }
  if (last_pass > 0.0 && first_fail > 0.0) {
    double a = last_pass, b = first_fail;
    for (int it = 0; it < 30 && (b - a) > 1e-4 * a; ++it) {
      const double mid = std::sqrt(a * b);
      (energy_variation(body, kind, s.tolerance, mid, s.sweep_periods) < s.energy_tolerance ? a : b) = mid;
    }
    r.largest_dt = a;
    r.omega_dt = omega * a;
  }
  return r;
}

}  // namespace detail

/// Part b: the energies at dt (a row of `csv` every sample_every steps), then the dt sweeps of
/// leap-frog and explicit Euler.
template <class OnStep = NoPairObserver>
EnergyResult run_energy(const scenes::TwoBodyDefinition& body, const SpringPairSettings& s, io::CsvWriter* csv,
                        OnStep&& on_step = OnStep{}) {
  const double period = scenes::two_body_period(body);
  analysis::EnergyVariationMeter meter(period);
  double e_first = 0.0, e_last = 0.0;
  long n = 0;
  PairEnergySample row;
  detail::simulate_pair(body, s.integrator, s.tolerance, s.dt, s.t_end, 1, [&](double time, const scenes::TwoBodyModel& m, const Matrix2& v) {
    const Energies en = m.energies(v);
    meter.add(time, en.total());
    if (n == 0) e_first = en.total();
    e_last = en.total();
    if (csv && n % s.sample_every == 0) {
      row.t = time;
      row.energies = en;
      io::write_row(*csv, row);
    }
    ++n;
  }, on_step);
  const auto model = scenes::make_two_body(body);
  const auto est = estimate_stability(model.system, model.forces.get<SpringForce>().springs);
  EnergyResult r;
  r.energy_initial = e_first;
  r.energy_variation = meter.result();
  r.leapfrog_limit = est.leapfrog_dt;
  r.tolerance = s.energy_tolerance;
  r.leapfrog = detail::dt_sweep(body, s, IntegratorKind::leapfrog);
  r.euler = detail::dt_sweep(body, s, IntegratorKind::euler);
  // What the energy did is said from the run, not assumed: a symplectic method keeps it in a
  // bounded band, any other may drift; the change over the run is printed for both.
  const bool symplectic = with_integrator(s.integrator, [](auto i) { return decltype(i)::symplectic; });
  r.energy_change = (e_last - e_first) / e_first;
  const auto number = [](const std::optional<double>& x) { return x ? std::to_string(*x) : std::string("not found"); };
  std::ostringstream a;
  a << "With " << integrator_name(s.integrator) << " at dt = " << s.dt << " the total energy " << e_first
    << " varies by " << r.energy_variation * 100 << " % per oscillation and changes by " << r.energy_change * 100
    << " % over the run"
    << (symplectic ? ": a symplectic method, its error stays bounded (no drift)"
                   : ": the method is not symplectic, so its energy error can grow with time")
    << ". The largest dt with less than " << s.energy_tolerance * 100 << " % variation per oscillation is "
    << number(r.leapfrog.largest_dt) << " for leap-frog (omega dt = "
    << (r.leapfrog.largest_dt ? std::to_string(*r.leapfrog.largest_dt * scenes::two_body_omega(body)) : "-")
    << "; it blows up above dt = " << est.leapfrog_dt << " = 2/omega) and " << number(r.euler.largest_dt)
    << " for explicit Euler, whose energy grows every step.";
  r.answer = a.str();
  return r;
}

// ---- part c: damping ---------------------------------------------------------------------------

/// One dt of part c (a row of c_decay.csv and an entry of by_dt).
struct DecayPoint {
  double dt = 0.0;            ///< [time]
  double decay_time = 0.0;    ///< time for the amplitude to fall to the fraction [time]
  double decay_time_error = 0.0;  ///< its discretisation error, by step halving [time]
  double analytic = 0.0;      ///< ln(1/fraction) m/kd [time]
  double relative_error = 0.0;  ///< (numeric - analytic) / analytic [1]
  double decay_rate = 0.0;    ///< fitted rate of the turning points' decay [1/time]
};
template <class F>
void describe(F& f, const DecayPoint& p) {
  f.field("dt", p.dt, "time", "time step");
  f.answer("decay_time_numeric", p.decay_time, p.decay_time_error, "time",
           "time for the amplitude to fall to the fraction; its error is the discretisation error, by step halving (0: "
           "none for an adaptive integrator)");
  f.field("decay_time_analytic", p.analytic, "time", "ln(1/fraction) m/kd");
  f.field("relative_error", p.relative_error, "1", "(numeric - analytic) / analytic");
  f.field("decay_rate_numeric", p.decay_rate, "1/time", "rate of the turning points' exponential decay");
}

struct DecayResult {
  double kd = 0.0;                 ///< [force time/length]
  double fraction = 0.0;           ///< [1]
  double decay_time_analytic = 0.0;  ///< [time]
  double decay_rate_analytic = 0.0;  ///< kd/m [1/time]
  std::vector<DecayPoint> by_dt;
  std::string answer;
};
template <class F>
void describe(F& f, const DecayResult& r) {
  f.field("kd", r.kd, "force time/length", "damping constant of part c");
  f.field("fraction", r.fraction, "1", "amplitude fraction whose time is measured");
  f.answer("decay_time_analytic", r.decay_time_analytic, "time", "ln(1/fraction) m/kd, from r'' + 2(kd/m) r' + 2(ks/m) r = 0");
  f.field("decay_rate_analytic", r.decay_rate_analytic, "1/time", "kd/m, the turning points' decay rate");
  f.list("by_dt", r.by_dt, "the decay time measured at each of --decay-dts");
  f.answer("answer", r.answer, "", "the answer in words");
}

/// Part c: the damped spring's time series at dt (`csv`), then the decay time at each of
/// decay_dts (a row of `decay_csv` each).
template <class OnStep = NoPairObserver>
DecayResult run_decay(const scenes::TwoBodyDefinition& base, const SpringPairSettings& s, io::CsvWriter* csv,
                      io::CsvWriter* decay_csv, OnStep&& on_step = OnStep{}) {
  const scenes::TwoBodyDefinition body = damped_body(base, s);
  DecayResult r;
  r.kd = body.kd;
  r.fraction = s.fraction;
  r.decay_time_analytic = analysis::damped_spring_decay_time(body.mass, body.kd, s.fraction);
  r.decay_rate_analytic = body.kd / body.mass;
  const double t_end = damped_duration(base, s);
  DampedSample row;
  detail::simulate_pair(body, s.integrator, s.tolerance, s.dt, t_end, s.sample_every, [&](double time, const scenes::TwoBodyModel& m, const Matrix2& v) {
    if (!csv) return;
    row.energy.t = time;
    row.energy.energies = m.energies(v);
    row.length = detail::spring_length(m);
    io::write_row(*csv, row);
  }, on_step);
  std::ostringstream per_dt;
  const auto decay_at = [&](double dt) {
    analysis::DecayMeter meter(body.rest_length, s.fraction);
    detail::simulate_pair(body, s.integrator, s.tolerance, dt, t_end, 1, [&](double time, const scenes::TwoBodyModel& m, const Matrix2&) {
      meter.add(time, detail::spring_length(m));
    });
    return meter.result();
  };
  for (double dt : s.decay_dts) {
    const auto m = decay_at(dt);
    // The same decay at dt/2 and dt/4 give its discretisation error.
    const auto e = detail::discretisation_error(s.integrator, m.time_to_fraction, dt,
                                                [&](double h) { return decay_at(h).time_to_fraction; });
    const double rel = (m.time_to_fraction - r.decay_time_analytic) / r.decay_time_analytic;
    r.by_dt.push_back({dt, m.time_to_fraction, e.error, r.decay_time_analytic, rel, m.decay_rate});
    if (decay_csv) io::write_row(*decay_csv, r.by_dt.back());
    per_dt << (per_dt.tellp() > 0 ? ", " : "") << m.time_to_fraction << " +- " << e.error << " (dt = " << dt << ")";
  }
  std::ostringstream a;
  a << "With kd = " << body.kd << " the amplitude |r| = ||x1 - x2| - L| falls to " << s.fraction * 100
    << " % of its start after t = " << per_dt.str() << " (discretisation errors by step halving). Analytically r'' + 2(kd/m) r' + 2(ks/m) r = 0 gives "
    << "turning points decaying as exp(-(kd/m) t), so t = ln(" << 1.0 / s.fraction << ") m/kd = " << r.decay_time_analytic
    << ". The times differ with dt: leap-frog takes the damping force from the velocity half a step back, an "
       "O(dt) error in the decay rate, so they converge to the analytic value as dt shrinks.";
  r.answer = a.str();
  return r;
}

// ---- part d: the rotating spring ---------------------------------------------------------------

/// One row of d_rotation.csv.
struct RotationSample {
  double t = 0.0;
  double angular_momentum = 0.0;            ///< with synchronised velocities [mass length^2/time]
  double angular_momentum_half_step = 0.0;  ///< with the half-step velocities [mass length^2/time]
  double length = 0.0;                      ///< [length]
  double angular_velocity = 0.0;            ///< (r x rdot) / |r|^2 [1/time]
  Energies energies;
};
template <class F>
void describe(F& f, const RotationSample& s) {
  f.field("t", s.t, "time", "time of the sample");
  f.field("angular_momentum", s.angular_momentum, "mass length^2/time",
          "sum m (x vy - y vx) about the centre of mass, with velocities at the instant of x");
  f.field("angular_momentum_half_step", s.angular_momentum_half_step, "mass length^2/time",
          "the same with leap-frog's half-step velocities (conserved exactly)");
  f.field("spring_length", s.length, "length", "distance between the particles");
  f.field("angular_velocity", s.angular_velocity, "1/time", "omega = (r x rdot) / |r|^2");
  describe(f, s.energies);
}

struct RotationResult {
  double angular_momentum_initial = 0.0;    ///< J(0) [mass length^2/time]
  double angular_momentum_variation = 0.0;  ///< (max J - min J) / |J(0)| [1]
  double angular_velocity_min = 0.0, angular_velocity_max = 0.0;  ///< [1/time]
  double equilibrium_length_numeric = 0.0;  ///< mean length where l'' = 0 [length]
  double equilibrium_length_error = 0.0;    ///< its discretisation error, by step halving [length]
  double equilibrium_length_analytic = 0.0; ///< root of J^2/(mu l^3) = ks (l - L) [length]
  double equilibrium_angular_velocity = 0.0;  ///< omega there [1/time]
  std::vector<double> turning_points_numeric, turning_points_analytic;  ///< shortest, longest length [length]
  double mean_length = 0.0;                 ///< [length]
  std::string answer;
};
template <class F>
void describe(F& f, const RotationResult& r) {
  f.answer("angular_momentum_initial", r.angular_momentum_initial, "mass length^2/time", "J about the centre of mass at t = 0");
  f.field("angular_momentum_relative_variation", r.angular_momentum_variation, "1",
          "(largest - smallest J) / |J(0)|, with synchronised velocities");
  f.field("angular_velocity_min", r.angular_velocity_min, "1/time", "smallest angular velocity");
  f.field("angular_velocity_max", r.angular_velocity_max, "1/time", "largest angular velocity");
  f.answer("equilibrium_length_numeric", r.equilibrium_length_numeric, r.equilibrium_length_error, "length",
           "mean length where the length's acceleration vanishes; its error is the discretisation error, by step "
           "halving (0: none for an adaptive integrator)");
  f.answer("equilibrium_length_analytic", r.equilibrium_length_analytic, "length",
           "root of J^2/(mu l^3) = ks (l - L), mu = m/2");
  f.field("equilibrium_angular_velocity", r.equilibrium_angular_velocity, "1/time", "angular velocity at that length");
  f.field("turning_points_numeric", r.turning_points_numeric, "length", "shortest and longest length reached");
  f.field("turning_points_analytic", r.turning_points_analytic, "length", "where U(l) = E0");
  f.field("mean_length", r.mean_length, "length", "time average of the length");
  f.answer("answer", r.answer, "", "the answer in words");
}

/// Part d: the spring rotating about its centre of mass; a row of `csv` every sample_every steps.
template <class OnStep = NoPairObserver>
RotationResult run_rotation(const scenes::TwoBodyDefinition& base, const SpringPairSettings& s, io::CsvWriter* csv,
                            OnStep&& on_step = OnStep{}) {
  const scenes::TwoBodyDefinition body = rotating_body(base, s);
  detail::EquilibriumLength equilibrium_meter;
  analysis::TurningPoints turning;
  double num_lo = std::numeric_limits<double>::infinity(), num_hi = -num_lo, length_sum = 0.0;
  double j_min = std::numeric_limits<double>::infinity(), j_max = -j_min, j0 = 0.0, e0 = 0.0;
  double w_min = j_min, w_max = -j_min;
  long n = 0;
  RotationSample row;
  detail::simulate_pair(body, s.integrator, s.tolerance, s.dt, s.t_end, 1, [&](double time, const scenes::TwoBodyModel& m, const Matrix2& v) {
    const Vector2 r = m.system.x.row(1) - m.system.x.row(0);
    const Vector2 rdot = v.row(1) - v.row(0);
    const double omega = (r[0] * rdot[1] - r[1] * rdot[0]) / r.squaredNorm();  // (r x rdot)/|r|^2
    const double jn = m.system.angular_momentum(v);
    if (n == 0) {
      j0 = jn;
      e0 = m.energies(v).total();
    }
    j_min = std::min(j_min, jn);
    j_max = std::max(j_max, jn);
    w_min = std::min(w_min, omega);
    w_max = std::max(w_max, omega);
    const double length = r.norm();
    equilibrium_meter.add(length);
    if (const auto e = turning.add(time, length)) {
      num_lo = std::min(num_lo, e->value);
      num_hi = std::max(num_hi, e->value);
    }
    if (n == 0) num_lo = std::min(num_lo, length);  // released with no radial velocity: a turning point
    length_sum += length;
    if (csv && n % s.sample_every == 0) {
      row.t = time;
      row.angular_momentum = jn;
      row.angular_momentum_half_step = m.system.angular_momentum();
      row.length = r.norm();
      row.angular_velocity = omega;
      row.energies = m.energies(v);
      io::write_row(*csv, row);
    }
    ++n;
  }, on_step);
  analysis::RotatingSpring rot{body.mass, body.ks, body.rest_length, j0};
  const double l_eq = rot.equilibrium_length();
  // The centre of mass is at rest, so all of E0 is in the relative motion: U(l) = E0 at the turning points.
  const auto [l_lo, l_hi] = rot.turning_points(e0);
  // The same length at dt/2 and dt/4, without output, give its discretisation error.
  const auto equilibrium_at = [&](double dt) {
    detail::EquilibriumLength meter;
    detail::simulate_pair(body, s.integrator, s.tolerance, dt, s.t_end, 1, [&](double, const scenes::TwoBodyModel& m, const Matrix2&) {
      meter.add(detail::spring_length(m));
    });
    return meter.value();
  };
  const auto equilibrium = detail::discretisation_error(s.integrator, equilibrium_meter.value(), s.dt, equilibrium_at);
  const double mean_length = length_sum / static_cast<double>(n);
  RotationResult r;
  r.angular_momentum_initial = j0;
  r.angular_momentum_variation = (j_max - j_min) / std::abs(j0);
  r.angular_velocity_min = w_min;
  r.angular_velocity_max = w_max;
  r.equilibrium_length_numeric = equilibrium.value;
  r.equilibrium_length_error = equilibrium.error;
  r.equilibrium_length_analytic = l_eq;
  r.equilibrium_angular_velocity = rot.angular_velocity(l_eq);
  r.turning_points_numeric = {num_lo, num_hi};
  r.turning_points_analytic = {l_lo, l_hi};
  r.mean_length = mean_length;
  std::ostringstream a;
  a << "The spring rotates about the centre of mass with angular momentum J = " << j0 << " (relative variation "
    << r.angular_momentum_variation << " with synchronised velocities; exactly conserved in the "
    << "half-step form). Its length oscillates between " << num_lo << " and " << num_hi << " (analytic turning points "
    << l_lo << " and " << l_hi << ") while the angular velocity swings between " << w_min << " and " << w_max
    << ". The equilibrium length, where the length's acceleration vanishes, is " << r.equilibrium_length_numeric
    << " +- " << r.equilibrium_length_error << " (discretisation error, by step halving)"
    << " (analytic " << l_eq << ", from J^2/(mu l^3) = ks (l - L) with mu = m/2). It is longer than L = "
    << body.rest_length << " because the rotating masses need a centripetal force, m omega^2 l/2, which only a "
    << "stretched spring provides.";
  r.answer = a.str();
  return r;
}

}  // namespace springs::experiments
