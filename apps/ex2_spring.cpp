/// ex2_spring: exercise 2 (section 3.2), two particles and one spring, parts a to d.
///   a) the motion;  b) energies, and the largest dt with < 1 % energy variation per oscillation;
///   c) damped: time for the amplitude to fall to 10 %, numeric for several dt and analytic;
///   d) rotating spring: angular momentum, length, angular velocity, equilibrium length.
/// The experiment is the library's (springs/experiments/spring_pair.hpp).

#include "common/app.hpp"
#include "common/frames.hpp"
#include "common/run.hpp"
#include "common/tolerance.hpp"

#include <springs/experiments/spring_pair.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/scenes/two_body.hpp>
#include <springs/time_step.hpp>

#include <chrono>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

using namespace springs;

namespace {

/// Everything ex2 can be told. Defaults are the exercise's values.
struct Ex2Definition {
  scenes::TwoBodyDefinition body;
  experiments::SpringPairSettings run;
  std::string part = "all";                 ///< a, b, c, d or all
  std::string integrator = "leapfrog";      ///< for the time series of every part
  app::TimeStep dt{1e-3};                   ///< time step of the time series [time], or auto
  bool force = false;                       ///< run the time series even above the stability limit
  std::string decay_dts = "0.001,0.002,0.005,0.01,0.02,0.05";  ///< part c: dt values [time]
  std::uint64_t seed = 1;                   ///< ex2 draws no random numbers; recorded for uniformity
  std::string out = "out/ex2_spring";
  app::FrameOptions frames;                 ///< --frames: one folder per part, frames_a ... frames_d
};

/// Part c's time steps, each in (0, 1).
const app::Range decay_dt_range{0.0, 1.0, true, true};

/// Draws a part's time series into OUT/frames_<part> (none without --frames).
struct PartFrames {
  app::FrameRecorder* recorder = nullptr;
  double particle_radius = 0.06;  ///< [length]
  void operator()(double t, const scenes::TwoBodyModel& m) const {
    if (!recorder) return;
    app::SceneView2D view;
    view.x = &m.system.x;
    view.springs = &m.forces.get<SpringForce>().springs;
    view.particle_radius = particle_radius;
    recorder->capture(t, view);
  }
};
PartFrames part_frames(app::Run& run, const Ex2Definition& d, const std::string& part) {
  PartFrames f;
  f.particle_radius = 0.06 * d.body.rest_length;
  if (!d.frames.enabled) return f;
  app::CameraPlan2D plan;
  plan.margin = 0.4 * d.body.rest_length;
  f.recorder = run.frames(std::make_unique<app::FrameRecorder>(d.frames, run.folder() / ("frames_" + part), plan), part);
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  return app::run_main("ex2_spring", [&]() -> int {
    Ex2Definition d;
    app::Parameters p("ex2_spring",
                      "Exercise 2 (section 3.2): two particles and one spring, in normalised units.\n"
                      "Parts: a) motion, b) energies and the largest dt with < 1 % energy variation per "
                      "oscillation (leap-frog and explicit Euler), c) damped decay to 10 % vs the analytic "
                      "time, d) rotating spring: angular momentum, length, angular velocity, equilibrium "
                      "length. Writes CSV files and summary.json to --out.");
    p.add("part", d.part, "which part to run", {"a", "b", "c", "d", "all"});
    p.add("mass", d.body.mass, "mass of each particle", "mass", app::Range::positive());
    p.add("ks", d.body.ks, "spring constant", "force/length", app::Range::positive());
    p.add("kd", d.body.kd, "damping constant in parts a, b and d", "force time/length", app::Range::non_negative());
    p.add("damped-kd", d.run.damped_kd, "damping constant in part c", "force time/length", app::Range::positive());
    p.add("L", d.body.rest_length, "spring rest length", "length", app::Range::positive());
    p.add("separation", d.body.separation, "initial distance between the particles (x1 = 0)", "length",
          app::Range::positive());
    p.add("speed", d.body.speed, "initial speed perpendicular to the spring in parts a-c", "length/time",
          app::Range::non_negative());
    p.add("rotation-speed", d.run.rotation_speed, "initial speed of each mass in part d (opposite directions)",
          "length/time", app::Range::non_negative());
    p.add_time_step("dt", d.dt, "time step of the time series (part b's sweep and part c's --decay-dts are not "
                    "limited)", "time", app::Range::positive(1.0));
    p.add_flag("force", d.force, "run the time series even with --dt above the integrator's stability limit");
    p.add("t-end", d.run.t_end, "simulated time of each part", "time", app::Range::positive(1e6));
    p.add("sample-every", d.run.sample_every, "write a CSV row every this many steps", "steps", app::Range::closed(1, 1e9));
    p.add("integrator", d.integrator, "integrator for the time series", integrator_names());
    app::add_tolerance_option(p, d.run.tolerance);
    p.add("tolerance", d.run.energy_tolerance, "part b: allowed relative energy variation per oscillation", "1",
          app::Range::positive(1.0));
    p.add("sweep-periods", d.run.sweep_periods, "part b: oscillations simulated per dt of the sweep", "periods",
          app::Range::closed(2, 1e4));
    p.add("fraction", d.run.fraction, "part c: amplitude fraction whose time is measured", "1", {0.0, 1.0, true, true});
    p.add_text("decay-dts", d.decay_dts, "part c: comma-separated time steps to measure the decay time with [" + p.unit("time") + "]",
               [](const std::string& text) { app::number_list(text, decay_dt_range); });
    p.add_seed(d.seed);
    p.add_text("out", d.out, "output folder");
    app::add_frame_options(p, d.frames);
    if (!p.parse(argc, argv)) return app::exit_ok;
    app::validate_frame_options(d.frames);
    auto& s = d.run;
    s.integrator = parse_integrator(d.integrator);
    s.decay_dts = app::parse_number_list(d.decay_dts, "decay-dts", decay_dt_range);
    const std::vector<char> parts = d.part == "all" ? std::vector<char>{'a', 'b', 'c', 'd'} : std::vector<char>{d.part[0]};
    for (char part : parts) {
      const auto body = part == 'c' ? experiments::damped_body(d.body, s)
                                    : part == 'd' ? experiments::rotating_body(d.body, s) : d.body;
      app::check_finite_start(scenes::make_two_body(body), "part " + std::string(1, part));
    }
    TimeStepRequest request;  // --dt (or auto), no substeps, --force
    request.dt = d.dt.value;
    request.automatic = d.dt.automatic;
    request.force = d.force;
    request.fallback = 1e-3;
    // --dt is checked against the lowest limit over the parts, every step count before any output.
    const auto step = experiments::plan_spring_pair(d.body, s, parts, request);
    s.dt = d.dt.value = step.dt;  // summary.json: the dt used
    std::cout << time_step_report(step) << "\n";

    app::Run run("ex2_spring", p, d.out);
    run.record("stability", step);
    for (char part : parts) {
      const std::string name(1, part);
      const auto frames = part_frames(run, d, name);
      const auto started = std::chrono::steady_clock::now();
      run.guard([&] {
        if (part == 'a') {
          run.part(name, experiments::run_motion(d.body, s, &run.table<experiments::MotionSample>("a_motion.csv"), frames));
        } else if (part == 'b') {
          auto r = experiments::run_energy(d.body, s, &run.table<experiments::PairEnergySample>("b_energy.csv"), frames);
          for (const auto* sweep : {&r.leapfrog, &r.euler}) {
            auto& csv = run.table<experiments::DtSweepPoint>("b_dt_sweep_" + sweep->integrator + ".csv");
            for (const auto& point : sweep->points) io::write_row(csv, point);
          }
          run.part(name, r);
        } else if (part == 'c') {
          auto& series = run.table<experiments::DampedSample>("c_damped.csv");
          run.part(name, experiments::run_decay(d.body, s, &series, &run.table<experiments::DecayPoint>("c_decay.csv"), frames));
        } else {
          run.part(name, experiments::run_rotation(d.body, s, &run.table<experiments::RotationSample>("d_rotation.csv"), frames));
        }
      }, name);
      run.finish_frames(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    }
    return run.finish();
  });
}
