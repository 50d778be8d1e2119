/// bonus2_marble: bonus exercise 2 (section 3.7), a marble dropped into an elastic net with a
/// fixed border: two-way contact, momentum and energy ledgers, the bounces, the largest sag, the
/// time to settle, and the final sag against the static equilibrium.

#include "common/app.hpp"
#include "common/frames.hpp"
#include "common/tolerance.hpp"

#include <springs/experiments/marble_drop.hpp>
#include <springs/time_step.hpp>
#include <springs/io/csv_writer.hpp>
#include <springs/stability.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

using namespace springs;
using springs::io::CsvWriter;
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
  std::string out = "out/bonus2_marble";
};

Json settings_json(const scenes::NetDefinition& d) {
  Json j = Json::object();
  j["n"] = d.n;
  j["spacing"] = d.spacing;
  j["particle_mass"] = d.particle_mass;
  j["ks"] = d.ks;
  j["kd"] = d.kd;
  j["drag"] = d.drag;
  j["pretension"] = d.pretension;
  j["g"] = d.g;
  j["marble_mass"] = d.marble_mass;
  j["marble_radius"] = d.marble_radius;
  j["drop_height"] = d.drop_height;
  j["offset_x"] = d.offset_x;
  j["offset_z"] = d.offset_z;
  j["restitution"] = d.restitution;
  return j;
}

#if SPRINGS_HAVE_RENDER
/// 3D frames of the drop: a perspective view from above at an angle, the net's springs coloured
/// by strain, the marble a shaded sphere. Drawn at the frame clock's times; PNG encoding runs on
/// the sink's worker thread (FrameOutput, as for every app: PNG frames or --video).
class MarbleFrames {
 public:
  MarbleFrames(const app::FrameOptions& o, const std::filesystem::path& dir, const scenes::NetDefinition& d)
      : renderer_(app::renderer_settings(o)), output_(o, dir) {
    const double half = 0.5 * static_cast<double>(d.n - 1) * d.spacing;
    camera_.eye = Vector3(1.9 * half, 1.3 * half, 2.3 * half);
    camera_.target = Vector3(0.0, -0.15 * half, 0.0);
    camera_.up = Vector3(0.0, 1.0, 0.0);
    camera_.vertical_fov_degrees = 40.0;
    camera_.far_distance = 20.0 * half;
    radius_ = d.marble_radius;
  }
  void capture(double t, const ParticleSystem<3>& s, const SpringList& springs, Index marble) {
    const long long due = output_.due_frames(t);
    if (due == 0) return;
    renderer_.begin_frame(camera_);
    renderer_.draw_springs(s.x, springs, 1.5);
    marble_ = s.x.row(marble);
    renderer_.draw_particles(marble_, radius_, render::Colour{210, 120, 40});  // an orange marble
    output_.push(renderer_.end_frame(), due, renderer_.last_frame_milliseconds());
  }
  Json finish(double run_seconds) { return output_.finish(run_seconds); }

 private:
  render::Renderer<3> renderer_;
  app::FrameOutput output_;
  render::Camera3D camera_;
  Matrix3 marble_ = Matrix3::Zero(1, 3);
  double radius_ = 0.0;
};
#else
/// Without OSMesa validate_frame_options() refuses --frames, so this is never constructed.
class MarbleFrames {
 public:
  MarbleFrames(const app::FrameOptions&, const std::filesystem::path&, const scenes::NetDefinition&) {}
  void capture(double, const ParticleSystem<3>&, const SpringList&, Index) {}
  Json finish(double) { return Json(); }
};
#endif

Json nan_as_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

}  // namespace

int main(int argc, char** argv) {
  return app::run_main("bonus2_marble", [&]() -> int {
    Options o;
    scenes::NetDefinition& d = o.net;
    app::Parameters p("bonus2_marble",
                      "Bonus exercise 2 (section 3.7): a marble dropped into an elastic net with a fixed border.\n"
                      "Units read as SI (m, kg, s). Writes marble.csv and summary.json to --out.");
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
    p.add_time_step("dt", o.dt, "time step; auto also keeps the first impact below 1 % of R per step", "time",
                    app::Range::positive(1.0));
    p.add("integrator", o.integrator, "integrator", integrator_names());
    app::add_tolerance_option(p, o.tol);
    p.add_flag("force", o.force, "run even with --dt above the stability or the no-tunnelling limit");
    p.add("t-end", o.t_end, "simulated time", "time", app::Range::positive(1e5));
    p.add("sample-interval", o.sample_interval, "time between CSV rows", "time", app::Range::positive(1e3));
    p.add_flag("static", o.static_solve, "solve the static equilibrium and compare the final sag with it");
    p.add_text("out", o.out, "output folder");
    app::FrameOptions frame_options;
    frame_options.speed = 0.5;
    app::add_frame_options(p, frame_options);
    if (!p.parse(argc, argv)) return app::exit_ok;
    app::validate_frame_options(frame_options);
    try {
      scenes::validate(d);
    } catch (const std::invalid_argument& e) {
      throw app::UsageError(e.what());
    }

    // Time step: the stability limit of the springs, then the no-tunnelling limit of the contact.
    const IntegratorKind kind = parse_integrator(o.integrator);
    experiments::MarbleDropSettings settings;
    settings.integrator = kind;
    settings.t_end = o.t_end;
    settings.sample_interval = o.sample_interval;
    auto scene = experiments::make_marble_drop(d, settings);
    const auto est = estimate_stability(scene.model.system, scene.net.springs);
    TimeStepRequest request;  // --dt (or auto), no substeps, --force
    request.dt = o.dt.value;
    request.automatic = o.dt.automatic;
    request.force = o.force;
    request.fallback = 1e-3;
    auto step = plan_time_step(kind, est, request);
    const double contact_auto = experiments::tunnelling_time_step(d);        // 1 % of R per step
    const double contact_limit = experiments::tunnelling_time_step(d, 0.1);  // 10 % of R per step
    if (step.automatic && step.dt > contact_auto) {
      step.dt = step.dt_used = contact_auto;
    } else if (!step.automatic && step.dt > contact_limit && !o.force) {
      std::ostringstream msg;
      msg << "--dt " << o.dt.value << " lets the first impact (speed " << std::sqrt(2.0 * d.g * d.drop_height)
          << ") close more than 10 % of the marble radius per step (limit " << contact_limit
          << "), so net particles could pass through the marble; use --dt auto, a smaller --dt, or --force";
      throw app::UsageError(msg.str());
    }
    o.dt.value = settings.dt = step.dt;  // summary.json: the dt used
    std::cout << time_step_report(step) << "; no-tunnelling dt <= " << contact_limit << " (auto "
              << contact_auto << ")\n";

    const auto out = app::make_output_dir(o.out);
    Json summary = app::summary_head("bonus2_marble", p);
    summary["stability"] = app::time_step_json(step);
    summary["stability"]["no_tunnelling_dt_limit"] = contact_limit;
    summary["stability"]["no_tunnelling_dt_auto"] = contact_auto;
    summary["settings"] = settings_json(d);
    CsvWriter csv((out / "marble.csv").string(),
                  {"t [time]", "y_marble [length]", "vy_marble [length/time]", "y_lowest_net [length]",
                   "touching [particles]", "E_k [energy]", "E_gravity [energy]", "E_spring [energy]",
                   "W_damping [energy]", "W_contact [energy]", "E_contact_discretisation [energy]",
                   "E_balance [energy]", "Px [mass length/time]",
                   "Py [mass length/time]", "Pz [mass length/time]", "Jy_gravity [mass length/time]",
                   "Jx_border [mass length/time]", "Jy_border [mass length/time]", "Jz_border [mass length/time]",
                   "Jy_drag [mass length/time]", "momentum_residual [mass length/time]", "Fy_border [force]"});
    std::unique_ptr<MarbleFrames> frames;
    if (frame_options.enabled) frames = std::make_unique<MarbleFrames>(frame_options, out / "frames", d);
    experiments::MarbleDropResult r;
    try {
      r = with_integrator(kind, [&](auto integrator) {
        set_tolerance(integrator, o.tol);
        return experiments::run_marble_drop(scene, integrator, settings, [&](const experiments::MarbleSample& m,
                                                                              const ParticleSystem<3>& sys,
                                                                              const Matrix3&) {
          if (frames) frames->capture(m.t, sys, scene.net.springs, scene.net.marble);
          csv.row({m.t, m.marble_y, m.marble_vy, m.lowest_net_y, static_cast<double>(m.touching), m.energies.kinetic,
                   m.energies.potential, m.energies.spring, m.damping_loss, m.contact_loss,
                   m.contact_discretisation, m.energy_balance(),
                   m.momentum[0], m.momentum[1], m.momentum[2], m.gravity_impulse[1], m.border_impulse[0],
                   m.border_impulse[1], m.border_impulse[2], m.drag_impulse[1], m.momentum_residual, m.border_force[1]});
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
    if (frames) summary["frames"] = frames->finish(r.wall_seconds);

    Json res = Json::object();
    res["largest_sag"] = r.largest_sag;
    res["largest_sag_time"] = r.largest_sag_time;
    Json bounces = Json::array();
    std::cout << "largest sag " << r.largest_sag << " at t = " << r.largest_sag_time << "\n";
    for (const auto& b : r.bounces) {
      Json j = Json::object();
      j["impact_time"] = b.impact_time;
      j["impact_vy"] = b.impact_vy;
      j["takeoff_time"] = b.takeoff_time;
      j["takeoff_vy"] = b.takeoff_vy;
      j["apex_height"] = b.apex_height;
      j["apparent_restitution"] = b.apparent_restitution();
      bounces.push_back(j);
      std::cout << "bounce at t = " << b.impact_time << ": impact vy " << b.impact_vy << ", take-off vy " << b.takeoff_vy
                << ", apparent restitution " << b.apparent_restitution() << ", apex " << b.apex_height << "\n";
    }
    res["bounces"] = bounces;
    res["bounce_count"] = static_cast<long>(r.bounces.size());
    res["settle_time"] = nan_as_null(r.settle_time);
    res["settled"] = std::isfinite(r.settle_time);
    res["final_marble_y"] = r.last.marble_y;
    res["final_lowest_net_y"] = r.last.lowest_net_y;
    res["final_sag"] = -r.last.lowest_net_y;
    res["tail_swing"] = r.tail_swing;
    const double weight = d.g * (d.marble_mass + d.particle_mass * static_cast<double>((d.n - 2) * (d.n - 2)));
    res["weight_free"] = weight;
    res["final_border_force_y"] = r.last.border_force[1];
    Json ledger = Json::object();
    ledger["max_momentum_residual"] = r.max_momentum_residual;
    ledger["momentum_scale"] = weight * r.run.time;
    ledger["exact_quadrature"] = r.ledger_exact;
    ledger["initial_energy"] = r.first.energy_balance();
    ledger["max_energy_residual"] = r.max_energy_residual;
    ledger["max_energy_residual_relative"] = r.max_energy_residual / std::abs(r.first.energy_balance());
    ledger["final_energy"] = r.last.energies.total();
    ledger["damping_loss"] = r.last.damping_loss;
    ledger["contact_loss"] = r.last.contact_loss;
    ledger["contact_discretisation_energy"] = r.last.contact_discretisation;
    res["ledgers"] = ledger;
    Json contact = Json::object();
    contact["impulses"] = r.impulses;
    contact["max_step_fraction"] = r.max_step_fraction;
    contact["max_sideways"] = r.max_sideways;
    res["contact"] = contact;
    res["wall_seconds"] = r.wall_seconds;
    res["steps"] = r.run.steps;
    std::cout << "settle time " << (std::isfinite(r.settle_time) ? std::to_string(r.settle_time) : "not settled")
              << "; final sag " << -r.last.lowest_net_y << ", marble centre at " << r.last.marble_y << "\n"
              << "momentum ledger closes to " << r.max_momentum_residual << " (of " << weight * r.run.time
              << "); energy ledger to " << r.max_energy_residual << " of " << r.first.energy_balance()
              << " (the discrete contact added " << r.last.contact_discretisation << ")\n";
    if (o.static_solve && r.run.status != RunStatus::interrupted) {
      const analysis::StaticEquilibrium st = experiments::static_rest(d);
      Json sj = Json::object();
      sj["converged"] = st.converged;
      sj["iterations"] = st.iterations;
      sj["marble_y"] = st.marble_y;
      sj["lowest_net_y"] = st.lowest_net_y;
      sj["sag"] = -st.lowest_net_y;
      sj["border_reaction_y"] = st.border_reaction_y;
      sj["max_penetration"] = st.max_penetration;
      // What the dynamics can reach: the marble still swings by tail_swing at the end, and the
      // penalty contact of the static solve leaves it max_penetration deeper.
      const double tolerance = r.tail_swing + st.max_penetration + 1e-4 * d.marble_radius;
      sj["marble_y_difference"] = r.last.marble_y - st.marble_y;
      sj["sag_difference"] = st.lowest_net_y - r.last.lowest_net_y;
      sj["tolerance"] = tolerance;
      sj["agree"] = std::abs(r.last.marble_y - st.marble_y) <= tolerance;
      res["static"] = sj;
      std::cout << "static equilibrium: marble centre at " << st.marble_y << ", sag " << -st.lowest_net_y
                << " (dynamics - static: " << r.last.marble_y - st.marble_y << ", tolerance " << tolerance << ")\n";
    }
    summary["results"] = res;
    app::record_status(summary, r.run);
    app::save_summary(out, summary);
    std::cout << "wrote " << (out / "marble.csv").string() << " and " << (out / "summary.json").string() << "\n";
    return r.run.status == RunStatus::interrupted ? app::exit_interrupted : app::exit_ok;
  });
}
