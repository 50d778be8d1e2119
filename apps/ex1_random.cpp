/// ex1_random: exercise 1 (section 3.1), three particles under a random force and linear drag,
///   F = 0.5 (0.5 - rand(NP, 2)) - 0.1 V,
/// stepped by leap-frog (Eqs. 32-33) for 1500 steps of dt = 0.1.

#include "common/app.hpp"
#include "common/frames.hpp"
#include "common/run.hpp"

#include <springs/experiments/random_walk.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/scenes/three_particles.hpp>
#include <springs/time_step.hpp>

#include <iostream>
#include <memory>
#include <utility>
#include <vector>

using namespace springs;

namespace {

struct Ex1Definition {
  scenes::ThreeParticlesDefinition scene;
  std::string distribution = "uniform";  ///< uniform (MATLAB rand) or normal (the text's "Gaussian")
  std::string integrator = "leapfrog";
  app::TimeStep dt{0.1};  ///< time step [time], or auto
  bool force = false;     ///< run even above the stability limit
  long steps = 1500;      ///< number of steps
  long sample_every = 1;  ///< CSV row every this many steps
  std::string out = "out/ex1_random";
  app::FrameOptions frames;  ///< --frames; 10 time units per second of video by default
};

}  // namespace

int main(int argc, char** argv) {
  return app::run_main("ex1_random", [&]() -> int {
    Ex1Definition d;
    app::Parameters p("ex1_random",
                      "Exercise 1 (section 3.1): three particles, no springs, under the random force\n"
                      "  F = amplitude*(offset - rand(NP,2)) - drag*V = 0.5*(0.5 - rand) - 0.1*V.\n"
                      "The exercise's formula uses MATLAB's rand, which is uniform on [0,1): that is the default\n"
                      "(--distribution uniform, a zero-mean force). The text calls the numbers Gaussian:\n"
                      "--distribution normal uses N(0,1) in the same formula, a force with mean amplitude*offset\n"
                      "= 0.25 per component, so the particles drift. Writes CSV and summary.json to --out.");
    p.add("L", d.scene.length, "initial size: x1 = (-L/2,0), x2 = (L/2,0), x3 = (0,L/2)", "length",
          app::Range::positive());
    p.add("v-ini", d.scene.v_ini, "initial speed scale: v1 = (v,0), v2 = (0,-v), v3 = (-v/2,-v/2)", "length/time",
          app::Range::non_negative());
    p.add("mass", d.scene.mass, "mass of each particle", "mass", app::Range::positive());
    p.add("amplitude", d.scene.amplitude, "random force scale", "force", app::Range::non_negative());
    p.add("offset", d.scene.offset, "number subtracted from each random draw", "1", app::Range{});
    p.add("drag", d.scene.drag, "linear drag coefficient", "mass/time", app::Range::non_negative());
    p.add("distribution", d.distribution, "what rand draws", {"uniform", "normal"});
    p.add_time_step("dt", d.dt, "time step", "time", app::Range::positive(10.0));
    p.add("steps", d.steps, "number of time steps", "steps", app::Range::closed(2, 1e9));
    p.add("sample-every", d.sample_every, "write a CSV row every this many steps", "steps", app::Range::closed(1, 1e9));
    // The random force is drawn afresh at every evaluation: no error control (dopri5, tsit5) can work.
    p.add("integrator", d.integrator, "integrator", fixed_step_integrator_names());
    p.add_flag("force", d.force, "run even with --dt above the integrator's stability limit");
    p.add_seed(d.scene.seed);
    p.add_text("out", d.out, "output folder");
    d.frames.speed = 10.0;
    app::add_frame_options(p, d.frames);
    if (!p.parse(argc, argv)) return app::exit_ok;
    app::validate_frame_options(d.frames);
    d.scene.distribution = d.distribution == "normal" ? RandomDistribution::normal : RandomDistribution::uniform;
    const IntegratorKind kind = parse_integrator(d.integrator);
    // No springs: the only rate is the drag's, c = drag/m (an overdamped mode with omega = 0).
    StabilityEstimate est;
    est.damping_rate = d.scene.drag / d.scene.mass;
    app::check_finite_start(scenes::make_three_particles(d.scene), "the three particles");
    TimeStepRequest request;  // --dt (or auto), no substeps, --force
    request.dt = d.dt.value;
    request.automatic = d.dt.automatic;
    request.force = d.force;
    request.fallback = 0.1;
    const auto step = plan_time_step(kind, est, request);
    d.dt.value = step.dt;  // summary.json: the dt used
    std::cout << time_step_report(step) << "\n";

    app::Run run("ex1_random", p, d.out);
    run.record("stability", step);
    // Frames: the particles and the lines 1-2, 2-3, 3-1 of the exercise's plot.
    auto* frames = run.frames(d.frames.enabled ? std::make_unique<app::FrameRecorder>(d.frames, run.folder() / "frames",
                                                                                        app::CameraPlan2D{})
                                               : nullptr);
    const std::vector<std::pair<Index, Index>> triangle{{0, 1}, {1, 2}, {2, 0}};
    io::CsvWriter& csv = run.table<experiments::RandomWalkSample>("ex1_positions.csv");
    experiments::RandomWalkSettings settings;
    settings.steps = d.steps;
    settings.sample_every = d.sample_every;
    const auto r = run.guard([&] {
      return experiments::run_random_walk(d.scene, step, settings, &csv, [&](double t, const scenes::ThreeParticlesModel& m) {
        if (!frames) return;
        app::SceneView2D view;
        view.x = &m.system.x;
        view.particle_radius = 0.03 * d.scene.length;
        view.edges = &triangle;
        frames->capture(t, view);
      });
    });
    run.set_status(r.run);
    run.results(r);
    return run.finish(r.wall_seconds);
  });
}
