#pragma once
/// \file random_walk.hpp
/// Exercise 1 (section 3.1): three particles under the random force and drag
///   F = amplitude (offset - rand(NP, 2)) - drag V,
/// stepped N times (leap-frog, Eqs. 32-33, by default); positions as a time series, and the
/// velocity statistics of the second half of the run against the stationary state of the
/// discrete Ornstein-Uhlenbeck process the kick makes of it. Apps and tests run the same code.

#include <springs/analysis/ornstein_uhlenbeck.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/io/csv_writer.hpp>
#include <springs/io/describe.hpp>
#include <springs/scenes/three_particles.hpp>
#include <springs/simulation.hpp>
#include <springs/time_step.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

namespace springs::experiments {

/// How the walk is run.
struct RandomWalkSettings {
  long steps = 1500;      ///< time steps (the exercise's 1500 of dt = 0.1)
  long sample_every = 1;  ///< a CSV row every this many steps
};

/// One row of the time series: the three positions and the kinetic energy.
struct RandomWalkSample {
  double t = 0.0;                               ///< [time]
  Eigen::Matrix<double, 3, 2> x = Eigen::Matrix<double, 3, 2>::Zero();  ///< positions [length]
  double kinetic = 0.0;                         ///< E_k at the instant of x [energy]
};

template <class F>
void describe(F& f, const RandomWalkSample& s) {
  f.field("t", s.t, "time", "time of the sample");
  f.field("x1", s.x(0, 0), "length", "particle 1, x");
  f.field("y1", s.x(0, 1), "length", "particle 1, y");
  f.field("x2", s.x(1, 0), "length", "particle 2, x");
  f.field("y2", s.x(1, 1), "length", "particle 2, y");
  f.field("x3", s.x(2, 0), "length", "particle 3, x");
  f.field("y3", s.x(2, 1), "length", "particle 3, y");
  f.field("E_k", s.kinetic, "energy", "kinetic energy, sum 1/2 m |v|^2");
}

/// What the walk measured.
struct RandomWalkResult {
  RunResult run;
  std::vector<double> final_positions;  ///< x1, x2, x3, y1, y2, y3 at the end [length]
  double displacement_rms = 0.0;        ///< root-mean-square distance from the start [length]
  double force_mean = 0.0;              ///< mean of the random force per component, amplitude (offset - E[rand]) [force]
  double force_variance = 0.0;          ///< its variance per component [force^2]
  Vector2 velocity_mean = Vector2::Zero();  ///< mean velocity over the second half [length/time]
  double drift_velocity = 0.0;          ///< the terminal drift force_mean / drag (NaN without drag) [length/time]
  double velocity_variance = 0.0;       ///< measured variance per component over the second half [length^2/time^2]
  double velocity_variance_error = 0.0; ///< its standard error (0: none without drag) [length^2/time^2]
  std::optional<double> velocity_variance_stationary;  ///< the discrete OU value (none without drag)
  std::string answer;                   ///< the answer in words
  double wall_seconds = 0.0;            ///< run time [s]
};

template <class F>
void describe(F& f, const RandomWalkResult& r) {
  f.field("final_positions", r.final_positions, "length", "x1, x2, x3, y1, y2, y3 at the end");
  f.field("displacement_rms", r.displacement_rms, "length", "root-mean-square distance from the start");
  f.field("random_force_mean_per_component", r.force_mean, "force", "mean of the random force, amplitude (offset - E[rand])");
  f.field("random_force_variance_per_component", r.force_variance, "force^2", "variance of the random force");
  f.field("velocity_mean_second_half", r.velocity_mean, "length/time", "mean velocity over the second half of the run");
  f.field("terminal_drift_velocity", r.drift_velocity, "length/time", "the mean force over the drag (none without drag)");
  f.answer("velocity_variance_second_half", r.velocity_variance, r.velocity_variance_error, "length^2/time^2",
           "variance of a velocity component over the second half of the run, about the measured mean and corrected "
           "for it; its standard error from the velocity's AR(1) correlation, phi = 1 - c dt/m (0 without drag: no "
           "stationary state)");
  f.answer("velocity_variance_stationary", r.velocity_variance_stationary, "length^2/time^2",
           "the stationary variance of the discrete Ornstein-Uhlenbeck process, sigma^2 dt / (m (2c - c^2 dt/m))");
  f.answer("answer", r.answer, "", "the answer in words");
}

/// Walks the three particles with the planned step for s.steps steps, writing a row of `csv`
/// (when given) every sample_every steps and calling on_step(t, model) at every step (frames).
/// The half-step velocities of the second half (past ~7 drag relaxation times m/c with the
/// defaults) give the velocity statistics. Throws SimulationError if the state stops being finite.
template <class OnStep>
RandomWalkResult run_random_walk(const scenes::ThreeParticlesDefinition& d, const TimeStepPlan& plan,
                                 const RandomWalkSettings& s, io::CsvWriter* csv, OnStep&& on_step) {
  const auto wall_start = std::chrono::steady_clock::now();
  RandomWalkResult r;
  auto model = scenes::make_three_particles(d);
  const Matrix2 x0 = model.system.x;
  double sum_v2 = 0.0, sum_vx = 0.0, sum_vy = 0.0;
  long count = 0;
  RandomWalkSample sample;
  r.run = with_integrator(plan.integrator, [&](auto integrator) {
    RunSettings rs;
    rs.dt = plan.dt_used;
    rs.stability_limit = plan.limit;
    rs.steps = s.steps;
    rs.sample_every = 1;
    return run_synchronized(model, integrator, rs, [&](long n, double t, const Matrix2& v) {
      if (csv && n % s.sample_every == 0) {
        sample.t = t;
        sample.x = model.system.x;
        sample.kinetic = model.energies(v).kinetic;
        io::write_row(*csv, sample);
      }
      on_step(t, model);
      if (2 * n >= s.steps) {
        sum_v2 += model.system.v.squaredNorm();
        sum_vx += model.system.v.col(0).sum();
        sum_vy += model.system.v.col(1).sum();
        count += 3;
      }
      return true;
    });
  });
  const bool uniform = d.distribution == RandomDistribution::uniform;
  r.force_variance = d.amplitude * d.amplitude * (uniform ? 1.0 / 12.0 : 1.0);
  r.force_mean = d.amplitude * (d.offset - (uniform ? 0.5 : 0.0));
  const double mean_vx = count ? sum_vx / count : 0.0, mean_vy = count ? sum_vy / count : 0.0;
  r.velocity_mean = Vector2(mean_vx, mean_vy);
  r.velocity_variance = count ? (sum_v2 / count - mean_vx * mean_vx - mean_vy * mean_vy) / 2.0 : 0.0;
  if (d.drag > 0 && count > 0) {
    // Six independent series (three particles, two components) of count/3 samples, each an AR(1)
    // series with phi = 1 - c dt/m (the leap-frog kick with drag; the other integrators' phi
    // differs from it by O((c dt/m)^2)). Each component's mean is over its three series; the
    // variance about it is corrected for what subtracting it removed. |phi| >= 1 (c dt/m >= 2,
    // only with --force) has no stationary state: no error estimate.
    const double phi = 1.0 - d.drag * plan.dt_used / d.mass;
    if (std::abs(phi) < 1.0) {
      r.velocity_variance /= 1.0 - analysis::ar1_mean_variance_ratio(phi, static_cast<double>(count) / 3.0, 3.0);
      r.velocity_variance_error = analysis::ar1_variance_error(r.velocity_variance, phi, 2.0 * count);
    }
  }
  r.final_positions.assign(model.system.x.data(), model.system.x.data() + model.system.x.size());
  r.displacement_rms = std::sqrt((model.system.x - x0).rowwise().squaredNorm().mean());
  r.drift_velocity = d.drag > 0 ? r.force_mean / d.drag : std::numeric_limits<double>::quiet_NaN();
  if (d.drag > 0) {
    r.velocity_variance_stationary =
        analysis::stationary_velocity_variance(r.force_variance, d.drag, d.mass, plan.dt_used);
  }
  std::ostringstream a;
  a << "Three particles random-walk under the " << (uniform ? "uniform" : "normal")
    << " random force and drag: rms displacement " << r.displacement_rms << " after " << r.run.time
    << " time units. Over the second half the velocity variance per component is " << r.velocity_variance
    << " +- " << r.velocity_variance_error;
  if (r.velocity_variance_stationary) {
    a << " against " << *r.velocity_variance_stationary
      << " for the stationary state of the leap-frog kick with drag (a discrete Ornstein-Uhlenbeck process)";
  }
  a << "; the mean velocity is (" << r.velocity_mean[0] << ", " << r.velocity_mean[1] << "), expected drift "
    << r.force_mean / d.drag << " per component.";
  r.answer = a.str();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace springs::experiments
