#pragma once
/// \file slide_sweep.hpp
/// The slide sweep: mu for several initial speeds over many random floors (seeds seed, seed+1,
/// ..., the same floors for every speed), with the straight-line test of a velocity dependence.
/// An interrupted sweep (Ctrl-C) counts only the runs that finished and is marked partial.

#include <springs/analysis/friction.hpp>
#include <springs/analysis/statistics.hpp>
#include <springs/experiments/slide.hpp>
#include <springs/interrupt.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace springs::experiments {

/// One run of the sweep.
template <int Dim>
struct SweepRun {
  double v0 = 0.0;
  std::uint64_t seed = 0;
  bool finished = false;    ///< ran to its end (not interrupted, not blown up)
  std::string error;        ///< non-empty if the run blew up
  SlideOutcome<Dim> outcome;
};

/// The finished runs of one speed.
struct SweepGroup {
  double v0 = 0.0;
  long runs = 0;             ///< finished runs of this speed
  double mu_mean = 0.0;
  double mu_sd = 0.0;        ///< sample standard deviation over the floors
  double mu_mean_error = 0.0;  ///< mu_sd / sqrt(runs)
};

template <int Dim>
struct SweepResult {
  std::vector<SweepRun<Dim>> runs;  ///< every planned run, in order (v0 outer, seed inner)
  std::vector<SweepGroup> groups;   ///< one per speed, over its finished runs
  long finished = 0, failed = 0, untrusted = 0;
  bool partial = false;             ///< interrupted: some runs never ran or did not finish
  /// mu = a + b v0 over the finished runs; only when every speed has >= 2 finished runs and
  /// there are >= 2 speeds (otherwise the sweep cannot support a conclusion).
  bool has_dependence = false;
  analysis::SlopeInterval dependence;
  long dependence_points = 0;
  long surfaces = 0;                ///< random floors per speed
  TimeStepPlan plan;                ///< the step every run used
  unsigned threads = 1;
  double wall_seconds = 0.0;
  std::string answer;               ///< the answer to "is mu velocity dependent?" in words
};

/// The sweep's answer in words: the slope dmu/dv0 with its 95 % interval, and whether it
/// excludes zero; or why the sweep cannot say.
template <int Dim>
std::string velocity_dependence_answer(const SweepResult<Dim>& r) {
  std::ostringstream answer;
  if (r.has_dependence) {
    const auto& ci = r.dependence;
    answer << (r.partial ? "Partial sweep: " : "") << "Fitting mu = a + b v0 over the " << r.dependence_points
           << " finished runs gives b = dmu/dv0 = " << ci.slope << " per unit speed, 95 % confidence interval ["
           << ci.low << ", " << ci.high << "]: the friction coefficient " << (ci.excludes_zero() ? "IS" : "is NOT")
           << " significantly velocity dependent at the 95 % level.";
  } else {
    answer << "No conclusion on a velocity dependence: it needs at least two speeds with two finished runs each"
           << (r.partial ? " (the sweep was interrupted)" : "") << ".";
  }
  return answer.str();
}

/// Does nothing after a run.
struct NoSweepObserver {
  void operator()(std::size_t) const {}
};

/// Runs every (v0, floor) pair with the same planned step (the object, hence its stability, is
/// the same in every run). `threads` workers take runs in turn from an atomic counter and write
/// only their own slot; after Ctrl-C no worker starts another run. after_run(i) is called by the
/// worker that finished run i.
template <int Dim, class Floor, class AfterRun = NoSweepObserver>
SweepResult<Dim> run_slide_sweep(const scenes::SlidingObjectDefinition& base, const SlideSettings& settings,
                                 const TimeStepPlan& plan, const std::vector<double>& speeds, long surfaces,
                                 unsigned threads, AfterRun&& after_run = AfterRun{}) {
  const auto wall_start = std::chrono::steady_clock::now();
  SweepResult<Dim> r;
  r.surfaces = surfaces;
  r.plan = plan;
  r.threads = std::max(1U, threads);
  for (double v0 : speeds) {
    for (long k = 0; k < surfaces; ++k) {
      SweepRun<Dim> run;
      run.v0 = v0;
      run.seed = base.surface.seed + static_cast<std::uint64_t>(k);
      r.runs.push_back(run);
    }
  }
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < r.runs.size() && !interrupt_requested(); i = next++) {
      scenes::SlidingObjectDefinition d = base;
      d.v0 = r.runs[i].v0;
      d.surface.seed = r.runs[i].seed;
      try {
        r.runs[i].outcome = run_slide<Dim, Floor>(d, settings, plan);
        r.runs[i].finished = r.runs[i].outcome.run.status != RunStatus::interrupted;
      } catch (const SimulationError& e) {
        r.runs[i].error = e.what();
      }
      after_run(i);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned w = 1; w < r.threads; ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();

  std::vector<double> x, y;
  bool every_speed_twice = speeds.size() >= 2;
  for (double v0 : speeds) {
    SweepGroup g;
    g.v0 = v0;
    std::vector<double> mus;
    for (const auto& run : r.runs) {
      if (run.v0 != v0) continue;
      if (!run.error.empty()) ++r.failed;
      if (!run.finished) continue;
      mus.push_back(run.outcome.friction.mu);
      r.untrusted += run.outcome.friction.trusted ? 0 : 1;
      x.push_back(v0);
      y.push_back(run.outcome.friction.mu);
    }
    g.runs = static_cast<long>(mus.size());
    for (double m : mus) g.mu_mean += m;
    g.mu_mean /= static_cast<double>(std::max<std::size_t>(1, mus.size()));
    double var = 0.0;
    for (double m : mus) var += (m - g.mu_mean) * (m - g.mu_mean);
    g.mu_sd = mus.size() > 1 ? std::sqrt(var / static_cast<double>(mus.size() - 1)) : 0.0;
    g.mu_mean_error = mus.empty() ? 0.0 : g.mu_sd / std::sqrt(static_cast<double>(mus.size()));
    every_speed_twice = every_speed_twice && g.runs >= 2;
    r.finished += g.runs;
    r.groups.push_back(g);
  }
  r.partial = r.finished + r.failed < static_cast<long>(r.runs.size());
  if (every_speed_twice) {
    const auto fit = analysis::fit_line(x, y);
    r.has_dependence = fit.points > 2;
    r.dependence = analysis::slope_interval_95(fit);
    r.dependence_points = fit.points;
  }
  r.answer = velocity_dependence_answer(r);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

/// A sweep run's row of sweep.csv (springs/io/describe.hpp).
template <class F, int Dim>
void describe(F& f, const SweepRun<Dim>& r) {
  f.field("v0", r.v0, "length/time", "initial speed");
  f.field("seed", static_cast<double>(r.seed), "1", "seed of the floor");
  f.field("mu", r.outcome.friction.mu, "1", "friction coefficient from the deceleration fit");
  f.field("mu_error", r.outcome.friction.mu_error, "1", "its standard error");
  f.field("r_squared", r.outcome.friction.fit.r_squared, "1", "coefficient of determination of the fit");
  f.field("mu_from_impulse", r.outcome.mu_from_impulse, "1", "friction coefficient from the floor's impulse");
  f.field("sliding_time", r.outcome.friction.t_end - r.outcome.friction.t_begin, "time", "duration of the fit");
  f.field("creep_time", r.outcome.phases.creep_duration, "time", "duration of the creep after the deceleration");
  f.field("trusted", r.outcome.friction.trusted ? 1.0 : 0.0, "1", "1 if the fit is trusted");
}

/// One speed of the sweep (springs/io/describe.hpp); no statistics (null) without a finished run.
template <class F>
void describe(F& f, const SweepGroup& g) {
  const double none = std::numeric_limits<double>::quiet_NaN();
  f.field("v0", g.v0, "length/time", "initial speed");
  f.field("runs", g.runs, "1", "finished runs of this speed");
  f.answer("mu_mean", g.runs > 0 ? g.mu_mean : none, g.runs > 0 ? g.mu_mean_error : none, "1",
           "mean friction coefficient over the floors; its error is the standard error of the mean, mu_sd / sqrt(runs)");
  f.field("mu_sd", g.runs > 0 ? g.mu_sd : none, "1", "sample standard deviation over the floors");
}

/// The sweep's field table (springs/io/describe.hpp).
template <class F, int Dim>
void describe(F& f, const SweepResult<Dim>& r) {
  f.field("mode", "sweep", "", "a sweep over speeds and floors");
  f.field("surfaces", r.surfaces, "1", "random floors per speed (seeds seed, seed+1, ...)");
  f.field("threads", static_cast<long>(r.threads), "1", "worker threads");
  f.field("wall_seconds", r.wall_seconds, "s", "run time of the sweep");
  f.group("stability", r.plan, "the time step of every run");
  f.field("planned_runs", static_cast<long>(r.runs.size()), "1", "runs planned (speeds x floors)");
  f.field("finished_runs", r.finished, "1", "runs that finished");
  f.field("partial", r.partial, "", "interrupted: some runs never ran or did not finish");
  f.list("by_v0", r.groups, "per speed, over its finished runs");
  f.group("velocity_dependence", [&r](auto& g) {
    const auto when_fit = [&r](auto x) { return r.has_dependence ? std::optional<decltype(x)>(x) : std::nullopt; };
    g.field("slope_dmu_dv0", when_fit(r.dependence.slope), "time/length", "b of the fit mu = a + b v0");
    g.field("ci95", r.has_dependence ? std::vector<double>{r.dependence.low, r.dependence.high} : std::vector<double>{},
            "time/length", "its 95 % confidence interval (empty without a fit)");
    g.field("points", when_fit(r.dependence_points), "1", "finished runs in the fit");
    g.field("significant", when_fit(r.dependence.excludes_zero()), "", "the interval excludes zero");
    g.answer("answer", r.answer, "", "the answer in words");
  }, "is mu velocity dependent? a straight-line fit of mu against v0");
  f.field("failed_runs", r.failed, "1", "runs that blew up");
  f.field("untrusted_fits", r.untrusted, "1", "finished runs whose friction fit is not trusted");
}

}  // namespace springs::experiments
