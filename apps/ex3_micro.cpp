/// ex3_micro: exercise 3 (section 3.3), a microscopic 2D object of Nr x Nc particles sliding
/// over a row of rigid circles; the friction coefficient from the centre-of-mass velocity.
/// --sweep: mu for several v0 over many random surfaces, and whether it depends on v0.

#include "common/app.hpp"
#include "common/sliding.hpp"

#include <springs/experiments/slide.hpp>
#include <springs/io/csv_writer.hpp>
#include <springs/scenes/sliding_object.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

using namespace springs;
using springs::io::CsvWriter;
using springs::app::Json;

int main(int argc, char** argv) {
  return app::run_main("ex3_micro", [&]() -> int {
    scenes::SlidingObjectDefinition d;
    experiments::SlideSettings s;
    app::SlideOptionText text;
    bool sweep = false;
    std::string sweep_speeds = "3,5,7";
    long surfaces = 20, threads = 0;
    std::string out_dir = "out/ex3_micro";
    app::Parameters p("ex3_micro",
                      "Exercise 3 (section 3.3): a microscopic Nr x Nc particle-spring object slides over C rigid "
                      "circles, in normalised units. Prints the friction coefficient mu = -a/g from a straight-line "
                      "fit of vx_cm(t) over the decelerating phase, and the energy bookkeeping. Writes ex3.csv and "
                      "summary.json to --out. --sweep: mu for several v0 over many surfaces.");
    app::add_slide_options(p, d, s, text);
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
    app::apply_slide_options(text, d, s);
    if (sweep && frames.enabled) throw app::UsageError("option --frames: not available with --sweep (frames are of a single run)");
    std::vector<double> speeds;
    if (sweep) speeds = app::parse_number_list(sweep_speeds, "sweep-v0", {0.0, 1000.0, true, false}, 2);
    // --dt auto, substeps, refusal of an unstable dt; the object and its floor are checked: before any output.
    const TimeStepPlan plan = app::plan_slide<2, CircleSurface>(d, s, text);

    const auto out = app::make_output_dir(out_dir);
    Json summary = app::summary_head("ex3_micro", p);
    if (sweep) return app::slide_sweep_main<2, CircleSurface>(d, s, plan, speeds, surfaces, threads, out, summary);

    CsvWriter csv((out / "ex3.csv").string(), experiments::slide_csv_header<2>());
    std::unique_ptr<app::FrameRecorder> recorder;
    if (frames.enabled) recorder = std::make_unique<app::FrameRecorder>(frames, out / "frames", app::slide_camera(d));
    experiments::SlideOutcome<2> o;
    try {
      o = experiments::run_slide<2, CircleSurface>(d, s, plan, &csv, app::SlideFrames2D{recorder.get(), 0.1 * d.spacing});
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
