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
  unsigned threads = 1;
  double wall_seconds = 0.0;
};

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
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace springs::experiments
