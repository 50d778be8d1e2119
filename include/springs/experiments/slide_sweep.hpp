#pragma once
/// \file slide_sweep.hpp
/// The slide sweep: mu for several initial speeds over many random floors (seeds seed, seed+1,
/// ..., the same floors for every speed), judged per speed over the floors, with the
/// straight-line test of a velocity dependence; and the parallel runner of many slides under it.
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

/// The finished runs of one speed: mu over their floors (analysis::friction_over_floors).
struct SweepGroup {
  double v0 = 0.0;
  long runs = 0;                           ///< finished runs of this speed
  analysis::FrictionOverFloors friction;   ///< over the finished runs' floors
};

template <int Dim>
struct SweepResult {
  std::vector<SweepRun<Dim>> runs;  ///< every planned run, in order (v0 outer, seed inner)
  std::vector<SweepGroup> groups;   ///< one per speed, over its finished runs
  long finished = 0, failed = 0, untrusted = 0;  ///< untrusted: finished runs whose own mu is not trusted
  long trusted_speeds = 0;          ///< speeds whose mu over the floors is trusted
  bool partial = false;             ///< interrupted: some runs never ran or did not finish
  /// mu = a + b v0 over the measured runs (FrictionFit::measured); only when every speed has
  /// >= 2 of them and there are >= 2 speeds (otherwise the sweep cannot support a conclusion).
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
           << " measured runs gives b = dmu/dv0 = " << ci.slope << " per unit speed, 95 % confidence interval ["
           << ci.low << ", " << ci.high << "]: the friction coefficient " << (ci.excludes_zero() ? "IS" : "is NOT")
           << " significantly velocity dependent at the 95 % level.";
  } else {
    answer << "No conclusion on a velocity dependence: it needs at least two speeds with two measured runs each"
           << (r.partial ? " (the sweep was interrupted)" : "") << ".";
  }
  return answer.str();
}

/// Does nothing after a run.
struct NoSweepObserver {
  void operator()(std::size_t) const {}
};

/// Runs runs[begin, end) (each its v0 and seed over `base`) with the same planned step (the
/// object, hence its stability, is the same in every run). `threads` workers take runs in turn
/// from an atomic counter and write only their own slot; after Ctrl-C no worker starts another
/// run. after_run(i) is called by the worker that finished run i.
template <int Dim, class Floor, class AfterRun = NoSweepObserver>
void run_slides(const scenes::SlidingObjectDefinition& base, const SlideSettings& settings, const TimeStepPlan& plan,
                std::vector<SweepRun<Dim>>& runs, std::size_t begin, std::size_t end, unsigned threads,
                AfterRun&& after_run = AfterRun{}) {
  std::atomic<std::size_t> next{begin};
  auto work = [&] {
    for (std::size_t i = next++; i < end && !interrupt_requested(); i = next++) {
      scenes::SlidingObjectDefinition d = base;
      d.v0 = runs[i].v0;
      d.surface.seed = runs[i].seed;
      try {
        runs[i].outcome = run_slide<Dim, Floor>(d, settings, plan);
        runs[i].finished = runs[i].outcome.run.status != RunStatus::interrupted;
      } catch (const SimulationError& e) {
        runs[i].error = e.what();
      }
      after_run(i);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned w = 1; w < std::max(1U, threads); ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

/// Runs every (v0, floor) pair (run_slides) and judges mu per speed over the floors.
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
  run_slides<Dim, Floor>(base, settings, plan, r.runs, 0, r.runs.size(), r.threads, std::forward<AfterRun>(after_run));

  std::vector<double> x, y;
  bool every_speed_twice = speeds.size() >= 2;
  for (double v0 : speeds) {
    SweepGroup g;
    g.v0 = v0;
    std::vector<const analysis::FrictionFit*> fits;
    for (const auto& run : r.runs) {
      if (run.v0 != v0) continue;
      if (!run.error.empty()) ++r.failed;
      if (!run.finished) continue;
      fits.push_back(&run.outcome.friction);
      r.untrusted += run.outcome.friction.trusted ? 0 : 1;
      if (run.outcome.friction.measured(settings.friction)) {
        x.push_back(v0);
        y.push_back(run.outcome.friction.mu);
      }
    }
    g.runs = static_cast<long>(fits.size());
    g.friction = analysis::friction_over_floors(fits, settings.friction);
    every_speed_twice = every_speed_twice && g.friction.measured >= 2;
    r.finished += g.runs;
    r.trusted_speeds += g.friction.trusted ? 1 : 0;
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
  const analysis::FrictionFit& m = r.outcome.friction;
  f.field("v0", r.v0, "length/time", "initial speed");
  f.field("seed", static_cast<double>(r.seed), "1", "seed of the floor");
  f.field("mu", m.mu, "1", "friction coefficient: mu_impulse, or mu_deceleration without the impulse");
  f.field("mu_error", m.mu_error, "1", "its standard error (block jackknife; 0 without an error estimate)");
  f.field("mu_impulse", m.impulse.value, "1", "-F_t/F_n from the floor's impulses");
  f.field("mu_deceleration", m.deceleration.value, "1", "-a/g from the fit of v_slide(t)");
  f.field("normal_force_ratio", m.normal_force_ratio(), "1", "F_n/(M g) over the phase");
  f.field("error_dof", m.dof, "1", "degrees of freedom of the error (0: none)");
  f.field("sliding_time", m.t_end - m.t_begin, "time", "duration of the decelerating phase");
  f.field("creep_time", r.outcome.phases.creep_duration, "time", "duration of the creep after the deceleration");
  f.field("trusted", m.trusted ? 1.0 : 0.0, "1", "1 if this run's mu is trusted on its own");
}

/// One speed of the sweep (springs/io/describe.hpp).
template <class F>
void describe(F& f, const SweepGroup& g) {
  f.field("v0", g.v0, "length/time", "initial speed");
  f.field("finished_runs", g.runs, "1", "finished runs of this speed");
  describe(f, g.friction);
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
  f.list("by_v0", r.groups, "per speed: mu over its floors, with how many runs were measured and trusted");
  f.field("trusted_speeds", r.trusted_speeds, "1", "speeds whose mu over the floors is trusted");
  f.group("velocity_dependence", [&r](auto& g) {
    const auto when_fit = [&r](auto x) { return r.has_dependence ? std::optional<decltype(x)>(x) : std::nullopt; };
    g.field("slope_dmu_dv0", when_fit(r.dependence.slope), "time/length", "b of the fit mu = a + b v0");
    g.field("ci95", r.has_dependence ? std::vector<double>{r.dependence.low, r.dependence.high} : std::vector<double>{},
            "time/length", "its 95 % confidence interval (empty without a fit)");
    g.field("points", when_fit(r.dependence_points), "1", "measured runs in the fit");
    g.field("significant", when_fit(r.dependence.excludes_zero()), "", "the interval excludes zero");
    g.answer("answer", r.answer, "", "the answer in words");
  }, "is mu velocity dependent? a straight-line fit of mu against v0");
  f.field("failed_runs", r.failed, "1", "runs that blew up");
  f.field("untrusted_runs", r.untrusted, "1", "finished runs whose own mu is not trusted (they still count in by_v0)");
}

}  // namespace springs::experiments
