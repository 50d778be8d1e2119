/// ex3_micro: exercise 3 (section 3.3), a microscopic 2D object of Nr x Nc particles sliding
/// over a row of rigid circles; the friction coefficient from the centre-of-mass velocity.
/// --sweep: mu for several v0 over many random surfaces, and whether it depends on v0.

#include "common/app.hpp"
#include "common/sliding.hpp"

#include <springs/analysis/friction.hpp>
#include <springs/io/csv_writer.hpp>
#include <springs/scenes/sliding_object.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

using namespace springs;
using springs::io::CsvWriter;
using springs::app::Json;

namespace {

/// The sweep's initial speeds: at least two, each in (0, 1000].
std::vector<double> parse_speeds(const std::string& text) {
  return app::parse_number_list(text, "sweep-v0", {0.0, 1000.0, true, false}, 2);
}

/// One run of the sweep.
struct SweepRun {
  double v0 = 0.0;
  std::uint64_t seed = 0;
  app::SlideOutcome outcome;
  std::string error;  ///< non-empty if the run blew up
};

/// Every (v0, surface) pair, the surfaces seed, seed+1, ..., the same set for each v0 (so the
/// speeds are compared on identical surfaces). Runs are independent: `threads` workers take them
/// in turn from an atomic counter; each writes only its own slot.
std::vector<SweepRun> run_sweep(const scenes::SlidingObjectDefinition& base, const app::SlideSettings& settings,
                                const std::vector<double>& speeds, long surfaces, unsigned threads) {
  std::vector<SweepRun> runs;
  for (double v0 : speeds) {
    for (long k = 0; k < surfaces; ++k) runs.push_back(SweepRun{v0, base.surface.seed + static_cast<std::uint64_t>(k), {}, {}});
  }
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < runs.size(); i = next++) {
      scenes::SlidingObjectDefinition d = base;
      d.v0 = runs[i].v0;
      d.surface.seed = runs[i].seed;
      try {
        runs[i].outcome = app::run_slide(d, settings);
      } catch (const SimulationError& e) {
        runs[i].error = e.what();
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned w = 1; w < threads; ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return runs;
}

int sweep_main(const scenes::SlidingObjectDefinition& d, const app::SlideSettings& s, const std::string& speeds_text,
               long surfaces, long threads_option, const std::filesystem::path& out, Json summary) {
  const auto speeds = parse_speeds(speeds_text);
  const unsigned threads =
      threads_option > 0 ? static_cast<unsigned>(threads_option) : std::max(1U, std::thread::hardware_concurrency());
  const auto wall_start = std::chrono::steady_clock::now();
  const auto runs = run_sweep(d, s, speeds, surfaces, threads);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  CsvWriter csv((out / "sweep.csv").string(),
                {"v0 [length/time]", "seed [1]", "mu [1]", "mu_error [1]", "r_squared [1]", "mu_from_impulse [1]",
                 "sliding_time [time]", "trusted [1]"});
  std::vector<double> x, y;
  Json per_speed = Json::array();
  long failed = 0, untrusted = 0;
  std::cout << "sweep: " << surfaces << " surfaces per v0, " << threads << " threads, " << wall << " s\n";
  for (double v0 : speeds) {
    std::vector<double> mus;
    for (const auto& r : runs) {
      if (r.v0 != v0) continue;
      if (!r.error.empty()) {
        ++failed;
        continue;
      }
      const auto& f = r.outcome.friction;
      csv.row({v0, static_cast<double>(r.seed), f.mu, f.mu_error, f.fit.r_squared, r.outcome.mu_from_impulse,
               f.t_end - f.t_begin, f.trusted ? 1.0 : 0.0});
      untrusted += f.trusted ? 0 : 1;
      mus.push_back(f.mu);
      x.push_back(v0);
      y.push_back(f.mu);
    }
    double mean = 0.0, var = 0.0;
    for (double m : mus) mean += m;
    mean /= static_cast<double>(std::max<std::size_t>(1, mus.size()));
    for (double m : mus) var += (m - mean) * (m - mean);
    const double sd = mus.size() > 1 ? std::sqrt(var / static_cast<double>(mus.size() - 1)) : 0.0;
    Json j;
    j["v0"] = v0;
    j["runs"] = static_cast<long>(mus.size());
    j["mu_mean"] = mean;
    j["mu_sd"] = sd;
    j["mu_mean_error"] = mus.empty() ? 0.0 : sd / std::sqrt(static_cast<double>(mus.size()));
    per_speed.push_back(j);
    std::cout << "  v0 = " << v0 << ": mu = " << mean << " (sd " << sd << " over " << mus.size()
              << " surfaces, standard error of the mean " << j["mu_mean_error"].get<double>() << ")\n";
  }
  const auto fit = analysis::fit_line(x, y);
  const auto ci = analysis::slope_interval_95(fit);
  Json dep;
  dep["slope_dmu_dv0"] = ci.slope;
  dep["ci95"] = std::vector<double>{ci.low, ci.high};
  dep["points"] = fit.points;
  dep["significant"] = ci.excludes_zero();
  std::ostringstream answer;
  answer << "Fitting mu = a + b v0 over all " << fit.points << " runs gives b = dmu/dv0 = " << ci.slope
         << " per unit speed, 95 % confidence interval [" << ci.low << ", " << ci.high << "]: the friction coefficient "
         << (ci.excludes_zero() ? "IS" : "is NOT") << " significantly velocity dependent at the 95 % level.";
  dep["answer"] = answer.str();
  std::cout << answer.str() << "\n";

  Json& res = summary["results"];
  res["mode"] = "sweep";
  res["csv"] = "sweep.csv";
  res["surfaces"] = surfaces;
  res["threads"] = static_cast<long>(threads);
  res["wall_seconds"] = wall;
  res["by_v0"] = per_speed;
  res["velocity_dependence"] = dep;
  res["failed_runs"] = failed;
  res["untrusted_fits"] = untrusted;
  summary["status"] = interrupt_requested() ? "interrupted" : "completed";
  csv.close();
  app::save_summary(out, summary);
  std::cout << "wrote " << (out / "summary.json").string() << "\n";
  return interrupt_requested() ? app::exit_interrupted : app::exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  return app::run_main("ex3_micro", [&]() -> int {
    scenes::SlidingObjectDefinition d;
    app::SlideSettings s;
    bool sweep = false;
    std::string sweep_speeds = "3,5,7";
    long surfaces = 20, threads = 0;
    std::string out_dir = "out/ex3_micro";
    app::Parameters p("ex3_micro",
                      "Exercise 3 (section 3.3): a microscopic Nr x Nc particle-spring object slides over C rigid "
                      "circles, in normalised units. Prints the friction coefficient mu = -a/g from a straight-line "
                      "fit of vx_cm(t), and the energy bookkeeping. Writes ex3.csv and summary.json to --out. "
                      "--sweep: mu for several v0 over many surfaces.");
    app::add_slide_options(p, d, s);
    p.add_flag("sweep", sweep, "sweep v0 over --surfaces random surfaces instead of a single run");
    p.add_text("sweep-v0", sweep_speeds, "comma-separated initial speeds of the sweep [length/time]",
               [](const std::string& text) { app::number_list(text, {0.0, 1000.0, true, false}, 2); });
    p.add("surfaces", surfaces, "random surfaces (seeds seed, seed+1, ...) per speed in the sweep", "surfaces",
          app::Range::closed(2, 1e6));
    p.add("threads", threads, "worker threads of the sweep; 0 = one per core", "threads", app::Range::closed(0, 256));
    p.add_text("out", out_dir, "output folder");
    app::FrameOptions frames;
    frames.speed = 0.25;
    app::add_frame_options(p, frames);
    if (!p.parse(argc, argv)) return app::exit_ok;
    app::validate_frame_options(frames);
    if (sweep && frames.enabled) throw app::UsageError("option --frames: not available with --sweep (frames are of a single run)");
    if (sweep) parse_speeds(sweep_speeds);  // validate before any output
    const auto step = app::resolve_slide_time_step(scenes::make_sliding_object(d), s);  // --dt auto; refuse an unstable dt
    if (sweep) {
      std::cout << "stability: omega_max = " << step.estimate.omega_max << "/time, damping rate "
                << step.estimate.damping_rate << "/time, " << s.integrator << " limit dt < " << step.limit
                << "; dt = " << s.dt.value << " in " << step.substeps << " substep(s)\n";
    }

    const auto out = app::make_output_dir(out_dir);
    Json summary = app::summary_head("ex3_micro", p);
    if (sweep) return sweep_main(d, s, sweep_speeds, surfaces, threads, out, summary);

    CsvWriter csv((out / "ex3.csv").string(), app::slide_csv_columns());
    std::unique_ptr<app::FrameRecorder> recorder;
    if (frames.enabled) recorder = std::make_unique<app::FrameRecorder>(frames, out / "frames", app::slide_camera(d));
    app::SlideOutcome o;
    try {
      o = app::run_slide(d, s, &csv, recorder.get());
    } catch (const SimulationError& e) {
      csv.close();
      if (recorder) recorder->finish(0.0);
      app::record_failure(summary, e);
      app::save_summary(out, summary);
      throw;
    }
    csv.close();
    app::record_status(summary, o.run);
    summary["results"] = app::slide_json(o, d);
    summary["results"]["csv"] = "ex3.csv";
    if (recorder) summary["results"]["frames"] = recorder->finish(o.wall_seconds);
    std::cout << app::slide_report(o, d);
    app::save_summary(out, summary);
    std::cout << "wrote " << csv.path() << " and " << (out / "summary.json").string() << " (" << o.wall_seconds
              << " s)\n";
    return o.run.status == RunStatus::interrupted ? app::exit_interrupted : app::exit_ok;
  });
}
