#pragma once
/// \file slide_ensemble.hpp
/// mu of one slide measured over many floors: the run of the given seed, then the same object on
/// the floors of seeds seed+1, seed+2, ... (independent random floors), run side by side, until
/// mu over the floors is trusted (or a fixed number of floors). On the exercise's 16 circles one
/// floor gives mu to about +-20 %, and where its circles lie moves the answer by as much: the
/// spread over independent floors is the honest error, and it shrinks as 1/sqrt(floors).

#include <springs/analysis/friction.hpp>
#include <springs/experiments/slide.hpp>
#include <springs/experiments/slide_sweep.hpp>
#include <springs/interrupt.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace springs::experiments {

/// How many floors: `floors` of them, or (automatic) the first alone when its mu is trusted,
/// else 8, 16, 32, ... up to max_floors, stopping at the first stage whose mu is trusted (or
/// after the first stage, when fewer than two of its floors had a phase long enough to measure).
/// Stopping at the first trusted stage makes the interval a little optimistic (a sequential
/// test); the stages double so that there are few looks at the data.
struct EnsemblePolicy {
  bool automatic = true;
  long floors = 1;        ///< with automatic = false: exactly this many floors (1: the given run alone)
  long first_stage = 8;   ///< floors of the first stage after the given run
  long max_floors = 256;  ///< the last stage
};

/// mu over the floors, and the runs behind it.
template <int Dim>
struct SlideEnsemble {
  EnsemblePolicy policy;
  std::vector<SweepRun<Dim>> runs;   ///< runs[0] is the given run (its seed), then seed+1, ...
  long floors = 0;                   ///< floors run (finished or not)
  long finished = 0, failed = 0;     ///< runs that ran to their end / blew up
  long drifted = 0;                  ///< finished runs whose energy books did not hold: left out of mu
  std::vector<long> stages;          ///< floors after each stage
  analysis::FrictionOverFloors friction;  ///< over the finished runs whose books held
  bool partial = false;              ///< interrupted before the planned floors finished
  unsigned threads = 1;
  double wall_seconds = 0.0;
  /// The headline: the given run's own estimate when it was the only floor, else the ensemble's.
  bool single() const { return floors <= 1; }
  bool trusted() const { return single() ? runs.front().outcome.friction.trusted : friction.trusted; }
  std::string verdict() const { return single() ? runs.front().outcome.friction.verdict : friction.verdict; }
};

/// Runs the ensemble around `first`, the outcome of the run with base's seed (already run, with
/// its CSV and frames). The other floors run without output, stop_on_drift off (each goes to its
/// end; a run whose books fail is counted and left out), on `threads` workers.
template <int Dim, class Floor>
SlideEnsemble<Dim> run_slide_ensemble(const scenes::SlidingObjectDefinition& base, const SlideSettings& settings,
                                      const TimeStepPlan& plan, const SlideOutcome<Dim>& first,
                                      const EnsemblePolicy& policy, unsigned threads) {
  const auto wall_start = std::chrono::steady_clock::now();
  SlideEnsemble<Dim> e;
  e.policy = policy;
  e.threads = std::max(1U, threads);
  SlideSettings each = settings;
  each.stop_on_drift = false;
  const long planned = policy.automatic ? policy.max_floors : std::max(1L, policy.floors);
  e.runs.resize(static_cast<std::size_t>(planned));
  for (long k = 0; k < planned; ++k) {
    e.runs[static_cast<std::size_t>(k)].v0 = base.v0;
    e.runs[static_cast<std::size_t>(k)].seed = base.surface.seed + static_cast<std::uint64_t>(k);
  }
  e.runs[0].outcome = first;
  e.runs[0].finished = first.run.status != RunStatus::interrupted;
  e.floors = 1;
  const auto judge = [&] {
    std::vector<const analysis::FrictionFit*> fits;
    e.finished = e.failed = e.drifted = 0;
    for (long k = 0; k < e.floors; ++k) {
      const auto& r = e.runs[static_cast<std::size_t>(k)];
      if (!r.error.empty()) ++e.failed;
      if (!r.finished) continue;
      ++e.finished;
      if (!r.outcome.ledger.kept()) {
        ++e.drifted;
        continue;
      }
      fits.push_back(&r.outcome.friction);
    }
    e.friction = analysis::friction_over_floors(fits, settings.friction);
    if (e.drifted > 0 && !e.single()) {
      e.friction.verdict += "; " + std::to_string(e.drifted) + " of the floors' runs did not keep their energy books "
                            "and are left out (a smaller --dt, or --contact split-step)";
    }
    e.stages.push_back(e.floors);
  };
  const auto grow = [&](long to) {
    run_slides<Dim, Floor>(base, each, plan, e.runs, static_cast<std::size_t>(e.floors), static_cast<std::size_t>(to),
                           e.threads);
    e.floors = to;
    judge();
  };
  judge();
  if (policy.automatic) {
    for (long stage = policy.first_stage; !first.friction.trusted && !interrupt_requested(); stage *= 2) {
      grow(std::min(stage, planned));
      // More floors narrow the interval; they cannot lengthen a phase too short to measure.
      if (e.friction.trusted || e.floors >= planned || e.friction.measured < 2) break;
    }
  } else if (planned > 1) {
    grow(planned);
  }
  e.partial = interrupt_requested() && e.finished + e.failed < e.floors;
  e.runs.resize(static_cast<std::size_t>(e.floors));
  e.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return e;
}

/// The ensemble's field table (springs/io/describe.hpp): summary.json's "floors" block.
template <class F, int Dim>
void describe(F& f, const SlideEnsemble<Dim>& e) {
  f.field("automatic", e.policy.automatic, "", "floors added in stages until mu is trusted (--seeds auto)");
  f.field("floors", e.floors, "1", "floors the object slid over (seeds seed, seed+1, ...)");
  f.field("stages", std::vector<double>(e.stages.begin(), e.stages.end()), "1", "floors after each stage");
  f.field("finished_runs", e.finished, "1", "runs that ran to their end");
  f.field("failed_runs", e.failed, "1", "runs that blew up");
  f.field("drifted_runs", e.drifted, "1", "finished runs whose energy books did not hold (left out of mu)");
  f.field("partial", e.partial, "", "interrupted before every planned floor finished");
  f.field("threads", static_cast<long>(e.threads), "1", "worker threads");
  f.field("wall_seconds", e.wall_seconds, "s", "run time of the other floors");
  describe(f, e.friction);
}

}  // namespace springs::experiments
