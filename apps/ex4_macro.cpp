/// ex4_macro: exercise 4 (section 3.4), a macroscopic 2D object: the ex3 lattice with damped
/// springs standing for many atoms each.
///   a) kd = 5, dt = 0.01, v0 = 5: energies, centre-of-mass velocity, mu at v = 5;
///   b) m = 1, g = 10, ks = 1000, kd = 50, L = 1, R = 0.75 L, v0 = 10, dt = 0.005 (at the
///      leap-frog stability limit of the damped springs: split into substeps, or refused);
///   c) dropped from a height with spin, so that it can tumble.
///   --sweep: mu against v0 over many floors for part a and/or b.

#include "common/app.hpp"
#include "common/sliding.hpp"

#include <springs/experiments/slide.hpp>
#include <springs/interrupt.hpp>
#include <springs/scenes/sliding_object.hpp>

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

using namespace springs;

namespace {

/// A part's value for one parameter, used where the parameter was left at its default.
struct PartDefault {
  const char* name;
  double* target;
  double value;
  long* count = nullptr;  ///< set instead of target for an integer parameter
};

std::vector<PartDefault> part_defaults(const std::string& part, scenes::SlidingObjectDefinition& d,
                                       app::SlideOptionText& s) {
  if (part == "a") return {{"kd", &d.kd, 5.0}, {"dt", &s.dt.value, 0.01}, {"v0", &d.v0, 5.0}};
  if (part == "b") {
    return {{"mass", &d.mass, 1.0}, {"g", &d.g, 10.0}, {"ks", &d.ks, 1000.0}, {"kd", &d.kd, 50.0},
            {"L", &d.spacing, 1.0}, {"R", &d.surface.radius, 0.75}, {"v0", &d.v0, 10.0}, {"dt", &s.dt.value, 0.005}};
  }
  return {{"kd", &d.kd, 5.0},         {"dt", &s.dt.value, 0.01},    {"v0", &d.v0, 4.0},
          {"drop-height", &d.drop_height, 3.0}, {"spin", &d.spin, 2.0}, {"vy0", &d.vy0, 0.0},
          {"circles", nullptr, 60.0, &d.surface.count}};
}

}  // namespace

int main(int argc, char** argv) {
  return app::run_main("ex4_macro", [&]() -> int {
    scenes::SlidingObjectDefinition base;
    experiments::SlideSettings base_settings;
    app::SlideOptionText base_text;
    std::string part = "all";
    std::string out_dir = "out/ex4_macro";
    app::TimeStep seeds{0.0, true};
    long threads = 0;
    bool sweep = false;
    std::string sweep_speeds;  // empty: each part's own (sweep_defaults)
    long surfaces = 100;
    app::Parameters p("ex4_macro",
                      "Exercise 4 (section 3.4): the ex3 object as a macroscopic body with damped springs.\n"
                      "Parts: a) kd = 5, dt = 0.01, v0 = 5;  b) m = 1, g = 10, ks = 1000, kd = 50, L = 1, "
                      "R = 0.75, v0 = 10, dt = 0.005;  c) kd = 5, dt = 0.01, v0 = 4, 60 circles, dropped from 3 "
                      "above the surface with spin 2/time. These part values replace the defaults shown below unless the "
                      "option is given. Parts a and b measure mu over more random floors until it is trusted (--seeds). "
                      "Writes <part>.csv (the run of --seed), <part>_floors.csv and summary.json to --out. --sweep: mu "
                      "for several v0 over many floors, for part a, b or both (<part>_sweep.csv).");
    p.add("part", part, "which part to run", {"a", "b", "c", "all"});
    app::add_slide_options(p, base, base_settings, base_text);
    app::add_floors_option(p, seeds);
    p.add_flag("sweep", sweep, "sweep v0 over --surfaces random floors for parts a and b instead of single runs");
    p.add_optional_text("sweep-v0", sweep_speeds,
                        "comma-separated initial speeds of the sweep [" + p.unit("length/time") + "]; default 3,5,7 for part a and "
                        "5,10,15 for part b",
                        [](const std::string& text) { app::number_list(text, {0.0, 1000.0, true, false}, 2); });
    p.add("surfaces", surfaces, "random floors (seeds seed, seed+1, ...) per speed in the sweep", "surfaces",
          app::Range::closed(2, 1e6));
    p.add("threads", threads, "worker threads of the floors and of the sweep; 0 = one per core", "threads",
          app::Range::closed(0, 256));
    p.add_text("out", out_dir, "output folder");
    app::FrameOptions frames;
    frames.speed = 0.5;
    app::add_frame_options(p, frames);
    if (!p.parse(argc, argv)) return app::exit_ok;
    app::validate_frame_options(frames);

    if (sweep && frames.enabled) throw app::UsageError("option --frames: not available with --sweep (frames are of a single run)");
    if (sweep && part == "c") {
      throw app::UsageError("option --sweep: part c asks whether the object tumbles, not for mu (allowed: --part a, b or all)");
    }
    const std::vector<std::string> parts =
        part == "all" ? (sweep ? std::vector<std::string>{"a", "b"} : std::vector<std::string>{"a", "b", "c"})
                      : std::vector<std::string>{part};
    // Every part's definition is made and checked (range, floor, stability) before any output.
    std::vector<scenes::SlidingObjectDefinition> defs;
    std::vector<experiments::SlideSettings> settings;
    std::vector<TimeStepPlan> plans;
    std::vector<std::vector<double>> speeds;  // each part's speeds of the sweep
    const auto policy = app::ensemble_policy(seeds);
    for (const auto& name : parts) {
      scenes::SlidingObjectDefinition d = base;
      experiments::SlideSettings s = base_settings;
      app::SlideOptionText text = base_text;
      for (const auto& pd : part_defaults(name, d, text)) {
        if (!p.is_default(pd.name)) continue;
        if (pd.count) {
          *pd.count = static_cast<long>(pd.value);
        } else {
          *pd.target = pd.value;
        }
      }
      app::apply_slide_options(text, d, s);
      const bool floors = name != "c";  // part c asks whether the object tumbles, not for mu
      if (sweep) {
        speeds.push_back(app::parse_number_list(sweep_speeds.empty() ? (name == "a" ? "3,5,7" : "5,10,15") : sweep_speeds,
                                                "sweep-v0", {0.0, 1000.0, true, false}, 2));
      }
      const long runs = sweep ? static_cast<long>(speeds.back().size()) * surfaces
                              : (policy.automatic ? policy.max_floors : policy.floors);
      const long at_once = floors ? std::min<long>(app::sweep_threads(threads), runs) : 1;
      plans.push_back(app::plan_slide<2, CircleSurface>(d, s, text, at_once, &frames));
      if (parts.size() == 1) {  // summary.json: the dt and start x used
        base_text.dt = text.dt;
        base_text.start_x = text.start_x;
      }
      defs.push_back(d);
      settings.push_back(s);
    }

    app::Run run("ex4_macro", p, out_dir);
    for (std::size_t k = 0; k < parts.size() && sweep; ++k) {
      app::slide_sweep_into<2, CircleSurface>(run, defs[k], settings[k], plans[k], speeds[k], surfaces, threads, parts[k]);
      if (interrupt_requested()) break;
    }
    for (std::size_t k = 0; k < parts.size() && !sweep; ++k) {
      std::cout << "(" << parts[k] << ")\n";
      auto* recorder =
          run.frames(frames.enabled ? std::make_unique<app::FrameRecorder>(frames, run.folder() / ("frames_" + parts[k]),
                                                                            app::slide_camera(defs[k]))
                                    : nullptr,
                     parts[k]);
      const auto o = app::slide_into<2, CircleSurface>(run, parts[k] + ".csv", defs[k], settings[k], plans[k],
                                                       app::SlideFrames2D{recorder, 0.1 * defs[k].spacing}, parts[k]);
      run.finish_frames(o.wall_seconds);
      run.part(parts[k], experiments::SlidePart<2>{o, defs[k], settings[k]});
      if (o.run.status == RunStatus::interrupted) {
        run.set_status(RunStatus::interrupted);
        break;
      }
      if (parts[k] != "c") app::slide_floors<2, CircleSurface>(run, defs[k], settings[k], plans[k], o, policy, threads, parts[k]);
      if (interrupt_requested()) break;
    }
    return run.finish();
  });
}
