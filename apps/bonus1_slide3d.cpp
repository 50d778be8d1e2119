/// bonus1_slide3d: bonus exercise 1 (section 3.6), the sliding object of exercises 3 and 4 in
/// 3D: an Nc x Nr x Nz lattice sliding over rigid spheres on a jittered square grid (or over the
/// 2D circles extended along z as cylinders), in any direction of the floor plane. The same
/// library experiment as ex3_micro and ex4_macro: friction from the centre-of-mass velocity over
/// the decelerating phase, the impulse ratio, the energy bookkeeping; --sweep over many floors.

#include "common/app.hpp"
#include "common/frames3d.hpp"
#include "common/sliding.hpp"

#include <springs/colliders/circle_surface.hpp>
#include <springs/colliders/sphere_floor.hpp>
#include <springs/experiments/slide.hpp>
#include <springs/scenes/sliding_object.hpp>

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

using namespace springs;

namespace {

struct Bonus1Options {
  bool sweep = false;
  std::string sweep_speeds = "5";
  long surfaces = 20, threads = 0;
  app::TimeStep seeds{0.0, true};
  std::string out_dir = "out/bonus1_slide3d";
  app::FrameOptions frames;
};

/// Plans, checks and runs on floor type Floor; everything is validated before any output.
template <class Floor>
int run_on(const app::Parameters& p, scenes::SlidingObjectDefinition& d, experiments::SlideSettings& s,
           app::SlideOptionText& text, const Bonus1Options& o, const std::string& floor_name) {
  std::vector<double> speeds;
  if (o.sweep) speeds = app::parse_number_list(o.sweep_speeds, "sweep-v0", {0.0, 1000.0, true, false}, 1);
  const auto policy = app::ensemble_policy(o.seeds);
  const long at_once = std::min<long>(app::sweep_threads(o.threads),
                                      o.sweep ? static_cast<long>(speeds.size()) * o.surfaces
                                              : (policy.automatic ? policy.max_floors : policy.floors));
  const TimeStepPlan plan = app::plan_slide<3, Floor>(d, s, text, at_once, &o.frames);

  app::Run run("bonus1_slide3d", p, o.out_dir);
  if (o.sweep) return app::slide_sweep<3, Floor>(run, d, s, plan, speeds, o.surfaces, o.threads);
  const double size = d.spacing * static_cast<double>(std::max({d.cols, d.rows, d.layers}));
  auto* recorder =
      run.frames(o.frames.enabled ? std::make_unique<app::FrameRecorder3D>(o.frames, run.folder() / "frames") : nullptr);
  std::cout << "object " << d.cols << " x " << d.rows << " x " << d.layers << " (" << d.cols * d.rows * d.layers
            << " particles) on " << floor_name << ", direction " << d.direction << " deg\n";
  const auto r = app::slide_into<3, Floor>(run, "slide3d.csv", d, s, plan,
                                          app::SlideFrames3D(recorder, size, 0.15 * d.spacing));
  run.results(r);
  run.set_status(r.run);
  app::slide_floors<3, Floor>(run, d, s, plan, r, policy, o.threads);
  return run.finish(r.wall_seconds);
}

}  // namespace

int main(int argc, char** argv) {
  return app::run_main("bonus1_slide3d", [&]() -> int {
    scenes::SlidingObjectDefinition d;  // exercise 4a's object, 8 long, 4 high, 4 deep
    d.layers = 4;
    d.kd = 5.0;
    d.floor_depth = 8;
    experiments::SlideSettings s;
    app::SlideOptionText text;
    text.dt = app::TimeStep{0.01};
    Bonus1Options o;
    o.frames.speed = 0.5;
    std::string floor = "spheres";
    app::Parameters p("bonus1_slide3d",
                      "Bonus exercise 1 (section 3.6): the sliding object in 3D. An Nc x Nr x Nz particle-spring "
                      "object (length along --direction, height along y, depth across) slides over rigid spheres on a "
                      "jittered square grid, or with --floor cylinders over the 2D circles extended along z. Defaults: "
                      "exercise 4a's parameters (m = 1, ks = 100, kd = 5, g = 1, dt = 0.01, v0 = 5) on 16 x 8 spheres "
                      "of R = L. Prints mu over the decelerating phase (the floor's impulse ratio -F_t/F_n, and -a/g "
                      "from the centre-of-mass velocity), over more random floors until it is trusted (--seeds), and "
                      "the energy bookkeeping. Writes slide3d.csv (the run of --seed) and summary.json to --out. "
                      "--sweep: mu over many floors for several v0.");
    app::add_slide_options(p, d, s, text, 3);
    p.add("floor", floor, "the rough floor", {"spheres", "cylinders"});
    p.add_flag("sweep", o.sweep, "run --surfaces random floors for each --sweep-v0 instead of a single run");
    p.add_text("sweep-v0", o.sweep_speeds, "comma-separated initial speeds of the sweep [" + p.unit("length/time") + "]",
               [](const std::string& text) { app::number_list(text, {0.0, 1000.0, true, false}, 1); });
    p.add("surfaces", o.surfaces, "random floors (seeds seed, seed+1, ...) per speed in the sweep", "floors",
          app::Range::closed(2, 1e6));
    app::add_floors_option(p, o.seeds);
    p.add("threads", o.threads, "worker threads of the sweep and of the floors; 0 = one per core", "threads",
          app::Range::closed(0, 256));
    p.add_text("out", o.out_dir, "output folder");
    app::add_frame_options(p, o.frames);
    if (!p.parse(argc, argv)) return app::exit_ok;
    app::validate_frame_options(o.frames);
    app::apply_slide_options(text, d, s);
    if (o.sweep && o.frames.enabled) {
      throw app::UsageError("option --frames: not available with --sweep (frames are of a single run)");
    }
    if (floor == "cylinders") return run_on<CircleSurface>(p, d, s, text, o, floor);
    return run_on<SphereFloor>(p, d, s, text, o, floor);
  });
}
