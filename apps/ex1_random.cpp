/// ex1_random: exercise 1 (section 3.1), three particles under a random force and linear drag,
///   F = 0.5 (0.5 - rand(NP, 2)) - 0.1 V,
/// stepped by leap-frog (Eqs. 32-33) for 1500 steps of dt = 0.1.

#include "common/app.hpp"
#include "common/frames.hpp"

#include <springs/integrators/integrator.hpp>
#include <springs/io/csv_writer.hpp>
#include <springs/scenes/three_particles.hpp>
#include <springs/simulation.hpp>
#include <springs/time_step.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>

using namespace springs;
using springs::io::CsvWriter;
using springs::app::Json;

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

/// Variance of one velocity component in the stationary state of
///   v_{n+1/2} = (1 - c dt/m) v_{n-1/2} + (dt/m) xi_n,   Var(xi) = sigma^2,
/// the leap-frog kick with drag c and a random force of variance sigma^2 (a discrete
/// Ornstein-Uhlenbeck process): Var(v) = sigma^2 dt / (m (2c - c^2 dt/m)) [length^2/time^2].
double stationary_velocity_variance(double sigma2, double c, double m, double dt) {
  return sigma2 * dt / (m * (2.0 * c - c * c * dt / m));
}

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

    const auto out = app::make_output_dir(d.out);
    Json summary = app::summary_head("ex1_random", p);
    summary["stability"] = app::time_step_json(step);
    CsvWriter csv((out / "ex1_positions.csv").string(),
                  {"t [time]", "x1 [length]", "y1 [length]", "x2 [length]", "y2 [length]", "x3 [length]",
                   "y3 [length]", "E_k [energy]"});
    // Statistics of the half-step velocities over the second half of the run (past ~7 drag
    // relaxation times m/c with the defaults), to compare with the stationary variance.
    double sum_v2 = 0.0, sum_vx = 0.0, sum_vy = 0.0;
    long count = 0;
    auto model = scenes::make_three_particles(d.scene);
    const Matrix2 x0 = model.system.x;
    // Frames: the particles and the lines 1-2, 2-3, 3-1 of the exercise's plot.
    std::optional<app::FrameRecorder> frames;
    if (d.frames.enabled) frames.emplace(d.frames, out / "frames", app::CameraPlan2D{});
    const std::vector<std::pair<Index, Index>> triangle{{0, 1}, {1, 2}, {2, 0}};
    app::SceneView2D view;
    view.x = &model.system.x;
    view.particle_radius = 0.03 * d.scene.length;
    view.edges = &triangle;
    const auto wall_start = std::chrono::steady_clock::now();
    RunResult result;
    try {
      result = with_integrator(kind, [&](auto integrator) {
        RunSettings rs;
        rs.dt = d.dt.value;
        rs.stability_limit = step.limit;
        rs.steps = d.steps;
        rs.sample_every = 1;
        return run_synchronized(model, integrator, rs, [&](long n, double t, const Matrix2& v) {
          const auto& x = model.system.x;
          if (n % d.sample_every == 0) csv.row({t, x(0, 0), x(0, 1), x(1, 0), x(1, 1), x(2, 0), x(2, 1), model.energies(v).kinetic});
          if (frames) frames->capture(t, view);
          if (2 * n >= d.steps) {
            sum_v2 += model.system.v.squaredNorm();
            sum_vx += model.system.v.col(0).sum();
            sum_vy += model.system.v.col(1).sum();
            count += 3;
          }
          return true;
        });
      });
    } catch (const SimulationError& e) {
      csv.close();
      if (frames) frames->finish(0.0);
      app::record_failure(summary, e);
      app::save_summary(out, summary);
      throw;
    }
    csv.close();
    if (frames) {
      summary["frames"] = frames->finish(std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
    }
    const bool uniform = d.scene.distribution == RandomDistribution::uniform;
    const double sigma2 = d.scene.amplitude * d.scene.amplitude * (uniform ? 1.0 / 12.0 : 1.0);
    const double mean_force = d.scene.amplitude * (d.scene.offset - (uniform ? 0.5 : 0.0));
    const double mean_vx = count ? sum_vx / count : 0.0, mean_vy = count ? sum_vy / count : 0.0;
    const double var_measured = count ? (sum_v2 / count - mean_vx * mean_vx - mean_vy * mean_vy) / 2.0 : 0.0;
    app::record_status(summary, result);
    Json r = Json::object();
    r["csv"] = "ex1_positions.csv";
    r["final_positions"] = std::vector<double>(model.system.x.data(), model.system.x.data() + model.system.x.size());
    r["displacement_rms"] = std::sqrt((model.system.x - x0).rowwise().squaredNorm().mean());
    r["random_force_mean_per_component"] = mean_force;
    r["random_force_variance_per_component"] = sigma2;
    r["velocity_mean_second_half"] = std::vector<double>{mean_vx, mean_vy};
    r["terminal_drift_velocity"] = d.scene.drag > 0 ? mean_force / d.scene.drag : std::nan("");
    r["velocity_variance_second_half"] = var_measured;
    if (d.scene.drag > 0) {
      r["velocity_variance_stationary"] = stationary_velocity_variance(sigma2, d.scene.drag, d.scene.mass, d.dt.value);
    }
    std::ostringstream a;
    a << "Three particles random-walk under the " << d.distribution << " random force and drag: rms displacement "
      << r["displacement_rms"].get<double>() << " after " << result.time << " time units. Over the second half the "
      << "velocity variance per component is " << var_measured;
    if (d.scene.drag > 0) {
      a << " against " << r["velocity_variance_stationary"].get<double>()
        << " for the stationary state of the leap-frog kick with drag (a discrete Ornstein-Uhlenbeck process)";
    }
    a << "; the mean velocity is (" << mean_vx << ", " << mean_vy << "), expected drift " << mean_force / d.scene.drag
      << " per component.";
    r["answer"] = a.str();
    summary["results"] = r;
    std::cout << a.str() << "\n";
    app::save_summary(out, summary);
    std::cout << "wrote " << (out / "summary.json").string() << "\n";
    return result.status == RunStatus::interrupted ? app::exit_interrupted : app::exit_ok;
  });
}
