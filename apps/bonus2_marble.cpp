/// bonus2_marble: bonus exercise 2 (section 3.7), a marble dropped into an elastic net with a
/// fixed border: two-way contact, momentum and energy ledgers, the bounces, the largest sag, the
/// time to settle, and the final sag against the static equilibrium.

#include "common/app.hpp"
#include "common/memory.hpp"
#include "common/energy_drift.hpp"
#include "common/frames.hpp"
#include "common/tolerance.hpp"

#include "common/run.hpp"

#include <springs/experiments/marble_drop.hpp>
#include <springs/io/describe.hpp>
#include <springs/time_step.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

using namespace springs;
using springs::app::Json;

namespace {

struct Options {
  scenes::NetDefinition net;
  app::TimeStep dt{0.0, true};
  std::string integrator = "leapfrog";
  double tol = 1e-6;  ///< --tol of the adaptive integrators [1]
  bool force = false;
  double t_end = 20.0;
  double sample_interval = 0.005;
  bool static_solve = true;
  std::string contact = contact_rule_name(default_contact_rule);
  app::DriftOptions drift;
  double max_memory = 0.0;  ///< --max-memory [GiB]
  std::string out = "out/bonus2_marble";
};

/// 3D frames of the drop: a perspective view from above at an angle, the net's springs coloured
/// by strain (its particles are not drawn), the marble a shaded orange sphere.
class MarbleFrames {
 public:
  MarbleFrames(const app::FrameOptions& o, const std::filesystem::path& dir, const scenes::NetDefinition& d)
      : recorder_(o, dir) {
    const double half = 0.5 * static_cast<double>(d.n - 1) * d.spacing;
    camera_.eye = Vector3(1.9 * half, 1.3 * half, 2.3 * half);
    camera_.target = Vector3(0.0, -0.15 * half, 0.0);
    camera_.up = Vector3(0.0, 1.0, 0.0);
    camera_.vertical_fov_degrees = 40.0;
    camera_.far_distance = 20.0 * half;
    view_.particle_radius = 0.0;
    view_.spring_width = 1.5;
    view_.spheres = &marble_;
    view_.sphere_radius = d.marble_radius;
    view_.sphere_colour = render::Colour{210, 120, 40};
  }
  void capture(double t, const ParticleSystem<3>& s, const SpringList& springs, Index marble) {
    const long long due = recorder_.due_frames(t);
    if (due == 0) return;
    view_.x = &s.x;
    view_.springs = &springs;
    marble_ = s.x.row(marble);
    recorder_.draw(view_, camera_, due);
  }
  render::FramesReport finish(double run_seconds) { return recorder_.finish(run_seconds); }

 private:
  app::FrameRecorder3D recorder_;
  render::Camera3D camera_;
  app::SceneView3D view_;
  Matrix3 marble_ = Matrix3::Zero(1, 3);
};

}  // namespace

int main(int argc, char** argv) {
  return app::run_main("bonus2_marble", [&]() -> int {
    Options o;
    scenes::NetDefinition& d = o.net;
    app::Parameters p("bonus2_marble",
                      "Bonus exercise 2 (section 3.7): a marble dropped into an elastic net with a fixed border.\n"
                      "Units read as SI (m, kg, s). Writes marble.csv and summary.json to --out.",
                      io::UnitSystem::si);
    p.add("n", d.n, "particles along each side of the net (n x n)", "particles", app::Range::closed(3, 1001));
    p.add("spacing", d.spacing, "h, distance between neighbouring net particles as built", "length", app::Range::positive());
    p.add("particle-mass", d.particle_mass, "mass of each net particle", "mass", app::Range::positive());
    p.add("ks", d.ks, "spring constant of every spring", "force/length", app::Range::positive());
    p.add("kd", d.kd, "spring damping constant", "force time/length", app::Range::non_negative());
    p.add("drag", d.drag, "air drag on every free particle, f = -c v", "mass/time", app::Range::non_negative());
    p.add("pretension", d.pretension, "rest length = (1 - pretension) x built length", "1", app::Range{0.0, 1.0, false, true});
    p.add("g", d.g, "gravitational acceleration along -y", "length/time^2", app::Range::non_negative());
    p.add("marble-mass", d.marble_mass, "M, mass of the marble", "mass", app::Range::positive());
    p.add("marble-radius", d.marble_radius, "R, radius of the marble (at least the spacing)", "length", app::Range::positive());
    p.add("drop-height", d.drop_height, "height of the marble's lowest point above the net", "length", app::Range::non_negative());
    p.add("offset-x", d.offset_x, "marble's x offset from the net centre", "length", app::Range{});
    p.add("offset-z", d.offset_z, "marble's z offset from the net centre", "length", app::Range{});
    p.add("restitution", d.restitution, "e of each marble-particle contact (1 elastic)", "1", app::Range::closed(0, 1));
    app::add_contact_option(p, o.contact, "the marble");
    app::add_drift_options(p, o.drift);
    p.add_time_step("dt", o.dt, "time step; auto also keeps the first impact below 1 % of R per step", "time",
                    app::Range::positive(1.0));
    p.add("integrator", o.integrator, "integrator", integrator_names());
    app::add_tolerance_option(p, o.tol);
    p.add_flag("force", o.force, "run even with --dt above the stability or the no-tunnelling limit");
    p.add("t-end", o.t_end, "simulated time", "time", app::Range::positive(1e5));
    p.add("sample-interval", o.sample_interval, "time between CSV rows", "time", app::Range::positive(1e3));
    p.add_flag("static", o.static_solve, "solve the static equilibrium and compare the final sag with it");
    app::add_memory_option(p, o.max_memory);
    p.add_text("out", o.out, "output folder");
    app::FrameOptions frame_options;
    frame_options.speed = 0.5;
    app::add_frame_options(p, frame_options);
    if (!p.parse(argc, argv)) return app::exit_ok;
    app::validate_frame_options(frame_options);
    d.contact = parse_contact_rule(o.contact);
    try {
      scenes::validate(d);
    } catch (const std::invalid_argument& e) {
      throw app::UsageError(e.what());
    }
    app::MemoryEstimate memory;  // the net, and the static solve's factor when it runs
    memory.options = o.static_solve ? "--n/--static" : "--n";
    memory.add(static_cast<double>(d.n) * static_cast<double>(d.n),
               o.static_solve ? app::memory_cost::net_particle_static : app::memory_cost::net_particle, "net particles");
    memory.bytes += app::memory_cost::frames(frame_options.enabled, frame_options.width, frame_options.height,
                                             frame_options.supersample);
    app::check_memory(memory, o.max_memory);

    // Time step: the stability limit of the springs, then the no-tunnelling limit of the contact.
    const IntegratorKind kind = parse_integrator(o.integrator);
    experiments::MarbleDropSettings settings;
    settings.integrator = kind;
    settings.t_end = o.t_end;
    settings.sample_interval = o.sample_interval;
    settings.drift_tolerance = o.drift.tolerance;
    settings.stop_on_drift = !o.drift.allow;
    auto scene = experiments::make_marble_drop(d, settings);
    TimeStepRequest request;  // --dt (or auto), no substeps, --force
    request.dt = o.dt.value;
    request.automatic = o.dt.automatic;
    request.force = o.force;
    request.fallback = 1e-3;
    request.duration = o.t_end;
    const auto plan = experiments::plan_marble_drop(scene, d, kind, request);
    o.dt.value = settings.dt = plan.step.dt;  // summary.json: the dt used
    std::cout << time_step_report(plan.step, p.units()) << "; no-tunnelling dt <= " << plan.no_tunnelling_limit << " (auto "
              << plan.no_tunnelling_auto << ")\n";

    app::Run run("bonus2_marble", p, o.out);
    run.record("stability", plan);
    run.record("settings", d);
    io::CsvWriter& csv = run.table<experiments::MarbleSample>("marble.csv");
    auto* frames = run.frames(frame_options.enabled ? std::make_unique<MarbleFrames>(frame_options, run.folder() / "frames", d)
                                                    : nullptr);
    const auto r = run.guard([&] {
      return with_integrator(kind, [&](auto integrator) {
        set_tolerance(integrator, o.tol);
        return experiments::run_marble_study(scene, d, integrator, settings, o.static_solve,
                                             [&](const experiments::MarbleSample& m, const ParticleSystem<3>& sys, const Matrix3&) {
                                               if (frames) frames->capture(m.t, sys, scene.net.springs, scene.net.marble);
                                               io::write_row(csv, m);
                                             });
      });
    });
    run.energy_check(r.drop.energy, o.drift.allow, app::drift_cause(d.contact, plan.step));
    run.results(r);
    run.set_status(r.drop.run);
    return run.finish(r.drop.wall_seconds);
  });
}
