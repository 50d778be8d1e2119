/// ex3_micro: exercise 3 (section 3.3), a microscopic 2D object of Nr x Nc particles sliding
/// over a row of rigid circles; the friction coefficient from the floor's impulse and the
/// centre-of-mass deceleration, over as many random floors as it takes to trust it (--seeds).
/// --sweep: mu for several v0 over many random surfaces, and whether it depends on v0.

#include "common/app.hpp"
#include "common/sliding.hpp"

#include <springs/scenes/sliding_object.hpp>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

using namespace springs;

int main(int argc, char** argv) {
  return app::run_main("ex3_micro", [&]() -> int {
    scenes::SlidingObjectDefinition d;
    experiments::SlideSettings s;
    app::SlideOptionText text;
    bool sweep = false;
    std::string sweep_speeds = "3,5,7";
    long surfaces = 100, threads = 0;
    app::TimeStep seeds{0.0, true};
    std::string out_dir = "out/ex3_micro";
    app::Parameters p("ex3_micro",
                      "Exercise 3 (section 3.3): a microscopic Nr x Nc particle-spring object slides over C rigid "
                      "circles, in normalised units. Prints the friction coefficient mu over the decelerating phase "
                      "(the floor's impulse ratio -F_t/F_n, with its 95 % interval, and -a/g from the centre-of-mass "
                      "velocity), over more random floors until it is trusted (--seeds), and the energy "
                      "bookkeeping. Writes ex3.csv (the run of --seed) and summary.json to --out. --sweep: mu for "
                      "several v0 over many surfaces.");
    app::add_slide_options(p, d, s, text);
    p.add_flag("sweep", sweep, "sweep v0 over --surfaces random surfaces instead of a single run");
    p.add_text("sweep-v0", sweep_speeds, "comma-separated initial speeds of the sweep [" + p.unit("length/time") + "]",
               [](const std::string& text) { app::number_list(text, {0.0, 1000.0, true, false}, 2); });
    p.add("surfaces", surfaces, "random surfaces (seeds seed, seed+1, ...) per speed in the sweep", "surfaces",
          app::Range::closed(2, 1e6));
    app::add_floors_option(p, seeds);
    p.add("threads", threads, "worker threads of the sweep and of the floors; 0 = one per core", "threads",
          app::Range::closed(0, 256));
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
    const auto policy = app::ensemble_policy(seeds);
    const long at_once = std::min<long>(app::sweep_threads(threads),
                                        sweep ? static_cast<long>(speeds.size()) * surfaces
                                              : (policy.automatic ? policy.max_floors : policy.floors));
    const TimeStepPlan plan = app::plan_slide<2, CircleSurface>(d, s, text, at_once, &frames);

    app::Run run("ex3_micro", p, out_dir);
    if (sweep) return app::slide_sweep<2, CircleSurface>(run, d, s, plan, speeds, surfaces, threads);
    auto* recorder = run.frames(frames.enabled ? std::make_unique<app::FrameRecorder>(frames, run.folder() / "frames",
                                                                                         app::slide_camera(d))
                                               : nullptr);
    const auto o = app::slide_into<2, CircleSurface>(run, "ex3.csv", d, s, plan,
                                                     app::SlideFrames2D{recorder, 0.1 * d.spacing});
    run.results(o);
    run.set_status(o.run);
    app::slide_floors<2, CircleSurface>(run, d, s, plan, o, policy, threads);
    return run.finish(o.wall_seconds);
  });
}
