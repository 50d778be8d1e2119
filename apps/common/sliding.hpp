#pragma once
/// \file sliding.hpp
/// What ex3_micro and ex4_macro share: the options of the sliding object, the choice of time
/// step against the stability limit, one slide with its CSV, friction fit and energy bookkeeping,
/// and its summary.

#include "frames.hpp"
#include "parameters.hpp"
#include "time_step.hpp"
#include "tolerance.hpp"

#include <springs/analysis/friction.hpp>
#include <springs/diagnostics.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/io/csv_writer.hpp>
#include <springs/io/json.hpp>
#include <springs/scenes/sliding_object.hpp>
#include <springs/simulation.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace springs::app {

/// How a slide is run and judged. Defaults are exercise 3's.
struct SlideSettings {
  TimeStep dt{0.002};        ///< time step asked for, or auto; the output is sampled at this step [time]
  std::string integrator = "leapfrog";  ///< integrator name (integrator_names())
  double tol = default_tolerance;       ///< --tol of the adaptive integrators [1]
  bool force = false;        ///< run even when dt/substeps is not below the stability limit
  double t_end = 100.0;      ///< longest simulated time; most runs end earlier [time]
  long sample_every = 10;    ///< CSV row every this many steps of dt
  long substeps = 0;         ///< integrator steps per dt; 0 = as few as keep dt/substeps stable
  double stop_speed = 0.05;  ///< the object has stopped when |v_cm| falls below this [length/time]
  double fit_skip = 0.0;     ///< time after the first contact left out of the friction fit [time]
};

/// Registers every parameter of the object, the surface and the run (names as in the issue:
/// --v0, --seed, --rows, --cols, --circles, --R, --ks, --kd, --g, --dt, --t-end, ...).
inline void add_slide_options(Parameters& p, scenes::SlidingObjectDefinition& d, SlideSettings& s) {
  p.add("rows", d.rows, "Nr, particle rows of the object", "particles", Range::closed(1, 1000));
  p.add("cols", d.cols, "Nc, particle columns of the object", "particles", Range::closed(1, 1000));
  p.add("mass", d.mass, "m, mass of each particle", "mass", Range::positive());
  p.add("L", d.spacing, "horizontal and vertical spring rest length (diagonals sqrt(2) L)", "length",
        Range::positive());
  p.add("ks", d.ks, "spring constant", "force/length", Range::positive());
  p.add("kd", d.kd, "spring damping constant", "force time/length", Range::non_negative());
  p.add("g", d.g, "gravitational acceleration along -y", "length/time^2", Range::non_negative());
  p.add("circles", d.surface.count, "C, number of circles of the surface", "circles", Range::closed(1, 1e6));
  p.add("R", d.surface.radius, "circle radius", "length", Range::positive());
  p.add("pitch", d.surface.pitch, "mean distance between circle centres, in units of R", "1", Range::positive(10));
  p.add("noise", d.surface.noise, "standard deviation of each centre gap, in units of R", "1",
        Range::non_negative(1));
  p.add_seed(d.surface.seed);
  p.add("v0", d.v0, "initial vx of every particle", "length/time", Range::closed(-1000, 1000));
  p.add("vy0", d.vy0, "initial vy of every particle", "length/time", Range::closed(-1000, 1000));
  p.add("spin", d.spin, "initial angular velocity about the centre of mass (counter-clockwise)", "1/time",
        Range::closed(-1000, 1000));
  p.add("drop-height", d.drop_height, "start this high above the resting position", "length",
        Range::non_negative(1e4));
  p.add("clearance", d.clearance, "gap between the bottom row and the circle tops at rest", "length",
        Range::non_negative(1));
  p.add_time_step("dt", s.dt, "time step (output sampling step)", "time", Range::positive(1));
  p.add("integrator", s.integrator, "integrator", integrator_names());
  add_tolerance_option(p, s.tol);
  p.add_flag("force", s.force, "run even when dt/substeps is not below the integrator's stability limit");
  p.add("substeps", s.substeps, "integrator steps per dt; 0 = as few as the stability limit allows", "steps",
        Range::closed(0, 1e5));
  p.add("t-end", s.t_end, "longest simulated time (the run ends earlier when the object leaves or stops)", "time",
        Range::positive(1e6));
  p.add("sample-every", s.sample_every, "write a CSV row every this many steps of dt", "steps",
        Range::closed(1, 1e9));
  p.add("stop-speed", s.stop_speed, "the object has stopped when its centre-of-mass speed falls below this",
        "length/time", Range::non_negative());
  p.add("fit-skip", s.fit_skip, "time after the first contact left out of the friction fit", "time",
        Range::non_negative());
}

/// The time step actually integrated with, and why.
struct TimeStepChoice {
  StabilityEstimate estimate;  ///< of the object's springs at rest
  IntegratorKind integrator = IntegratorKind::leapfrog;
  double limit = 0.0;          ///< the integrator's largest stable dt (stability.hpp) [time]
  long substeps = 1;           ///< integrator steps per dt
  double dt_used = 0.0;        ///< dt / substeps [time]
};

/// The integrator is stable while dt/substeps < its limit (stable_time_step, stability.hpp).
/// With --substeps 0 the step is split into the fewest equal substeps below 0.9 of the limit
/// (a margin for the contacts and for the estimate's linearisation); an explicit --substeps
/// that leaves dt/substeps at or above the limit is refused, since the run would only write
/// growing garbage, unless --force.
inline TimeStepChoice choose_time_step(const scenes::SlidingObjectModel& m, const SlideSettings& s) {
  TimeStepChoice c;
  c.estimate = scenes::sliding_object_stability(m);
  c.integrator = parse_integrator(s.integrator);
  c.limit = stable_time_step(c.integrator, c.estimate);
  const double limit = c.limit;
  if (s.substeps == 0 && limit > 0.0) {
    c.substeps = std::isfinite(limit) ? std::max(1L, static_cast<long>(std::ceil(s.dt.value / (0.9 * limit)))) : 1L;
  } else {
    c.substeps = std::max(1L, s.substeps);
    if (!(s.dt.value / static_cast<double>(c.substeps) < limit) && !s.force) {
      std::ostringstream msg;
      msg << "dt/substeps = " << s.dt.value / static_cast<double>(c.substeps) << " is not below the "
          << s.integrator << " stability limit " << limit << " of the springs (omega_max = " << c.estimate.omega_max
          << "/time, damping rate " << c.estimate.damping_rate << "/time), so the run would blow up; ";
      if (limit > 0.0) {
        const long need = static_cast<long>(std::ceil(s.dt.value / (0.9 * limit)));
        msg << "use --substeps " << need << " (or 0 for automatic), or --dt "
            << 0.9 * limit * static_cast<double>(c.substeps) << " or less, or --dt auto";
      } else {
        msg << "choose another --integrator";
      }
      msg << ", or --force to run anyway";
      throw UsageError(msg.str());
    }
  }
  c.dt_used = s.dt.value / static_cast<double>(c.substeps);
  return c;
}

/// Resolves --dt auto (auto_safety_fraction of the integrator's limit, time_step.hpp) into
/// s.dt.value, then checks the step as choose_time_step does: call before any output.
inline TimeStepChoice resolve_slide_time_step(const scenes::SlidingObjectModel& m, SlideSettings& s) {
  if (s.dt.automatic) {
    resolve_time_step(s.dt, parse_integrator(s.integrator), scenes::sliding_object_stability(m), s.force, 0.002);
  }
  return choose_time_step(m, s);
}

/// One slide and what was measured.
struct SlideOutcome {
  TimeStepChoice step;
  RunResult run;
  io::Json adaptive;                ///< adaptive integrators' step statistics (tolerance.hpp); null otherwise
  std::string end = "t_end";        ///< left_surface, stopped, t_end or interrupted
  double first_contact_time = -1.0; ///< time of the first reflection; -1 if none [time]
  analysis::FrictionFit friction;
  long contacts = 0;                ///< reflections
  Vector2 impulse = Vector2::Zero();///< impulse the surface gave [mass length/time]
  double mu_from_impulse = 0.0;     ///< -J_x/J_y: tangential over normal impulse [1]
  Energies initial, final;
  double internal_initial = 0.0, internal_final = 0.0;            ///< internal kinetic energy [energy]
  double translational_initial = 0.0, translational_final = 0.0;  ///< 1/2 M V_cm^2 [energy]
  double max_energy_drift = 0.0;    ///< max |E_tot(t) - E_tot(0)| over the samples [energy]
  double angle_final = 0.0;         ///< rotation of the bottom edge since t = 0, unwrapped, ccw [rad]
  double angle_max = 0.0;           ///< largest |rotation| reached [rad]; above pi/2 it tumbled
  double wall_seconds = 0.0;        ///< run time of the simulation and its analysis [s]
};

inline const std::vector<std::string>& slide_csv_columns() {
  static const std::vector<std::string> columns = {
      "t [time]",        "E_k [energy]",          "E_p [energy]",          "E_spring [energy]",
      "E_tot [energy]",  "E_internal [energy]",   "x_cm [length]",         "y_cm [length]",
      "vx_cm [length/time]", "vy_cm [length/time]", "contacts [1]", "angle [rad]"};
  return columns;
}

/// A camera that follows the object along x and shows the circles whole and the object's
/// highest start (drop height included), with a margin of one spacing.
inline CameraPlan2D slide_camera(const scenes::SlidingObjectDefinition& d) {
  CameraPlan2D plan;
  plan.follow_x = true;
  const double bottom = d.surface.height - d.surface.radius;
  const double top = d.surface.height + d.surface.radius + d.clearance + d.drop_height +
                     static_cast<double>(d.rows - 1) * d.spacing;
  plan.centre = Vector2(0.0, 0.5 * (bottom + top));
  plan.half_height = 0.5 * (top - bottom) + d.spacing;
  return plan;
}

/// Runs one slide with the chosen integrator until the object leaves the surface, stops, or t_end; writes a
/// CSV row every sample_every steps of dt when `csv` is given. Samples vx_cm at every dt for the
/// friction fit (buffers reserved up front, so the loop does not allocate) and E_tot for the
/// drift; draws frames at every dt when `frames` is given. Throws SimulationError if the state
/// stops being finite.
inline SlideOutcome run_slide(const scenes::SlidingObjectDefinition& d, const SlideSettings& s,
                              io::CsvWriter* csv = nullptr, FrameRecorder* frames = nullptr) {
  const auto wall_start = std::chrono::steady_clock::now();
  SlideOutcome out;
  auto model = scenes::make_sliding_object(d);
  out.step = choose_time_step(model, s);
  auto& surface = model.colliders.get<CircleSurface>();
  const long k = out.step.substeps;
  const long user_steps = std::max(1L, static_cast<long>(std::llround(s.t_end / s.dt.value)));
  RunSettings rs;
  rs.dt = out.step.dt_used;
  rs.steps = user_steps * k;
  rs.sample_every = k;
  rs.stability_limit = out.step.limit;

  std::vector<double> t_series, vx_series;
  const std::size_t capacity = static_cast<std::size_t>(std::min(user_steps + 1, 1L << 24));
  t_series.reserve(capacity);
  vx_series.reserve(capacity);
  double row[12];
  // The object's orientation: the angle of its bottom edge (particle 0 to particle Nc-1, or to
  // particle Nc in a single column), unwrapped from sample to sample.
  const Index edge_end = d.cols > 1 ? d.cols - 1 : (d.rows > 1 ? d.cols : 0);
  auto edge_angle = [&] {
    const Vector2 e = model.system.x.row(edge_end) - model.system.x.row(0);
    return edge_end > 0 ? std::atan2(e[1], e[0]) : 0.0;
  };
  double previous_angle = edge_angle();
  double angle = 0.0;
  bool moving = false;
  scenes::SlideState state = scenes::SlideState::sliding;
  SceneView2D view;
  view.x = &model.system.x;
  view.particle_radius = 0.1 * d.spacing;
  view.springs = &model.forces.get<SpringForce>().springs;
  view.circle_x = &surface.centre_x;
  view.circle_y = surface.centre_y;
  view.circle_radius = surface.radius;
  const auto observe = [&](long step, double t, const Matrix2& v) {
    if (frames) frames->capture(t, view);
    const long n = step / k;
    const Vector2 vcm = model.system.centre_of_mass_velocity(v);
    if (out.first_contact_time < 0.0 && surface.contacts > 0) out.first_contact_time = t;
    if (t_series.size() < capacity) {
      t_series.push_back(t);
      vx_series.push_back(vcm[0]);
    }
    const double a = edge_angle();
    angle += std::remainder(a - previous_angle, 2.0 * 3.14159265358979323846);
    previous_angle = a;
    out.angle_final = angle;
    out.angle_max = std::max(out.angle_max, std::abs(angle));
    const Energies e = model.energies(v);
    if (step == 0) {
      out.initial = e;
      out.internal_initial = internal_kinetic_energy(model.system, v);
      out.translational_initial = translational_kinetic_energy(model.system, v);
    }
    out.max_energy_drift = std::max(out.max_energy_drift, std::abs(e.total() - out.initial.total()));
    state = scenes::slide_state(model, vcm, s.stop_speed, moving);
    const bool last = state != scenes::SlideState::sliding || step == rs.steps;
    if (last) {
      out.final = e;
      out.internal_final = internal_kinetic_energy(model.system, v);
      out.translational_final = translational_kinetic_energy(model.system, v);
    }
    if (csv && (n % s.sample_every == 0 || last)) {
      const Vector2 xcm = model.system.centre_of_mass();
      row[0] = t;
      row[1] = e.kinetic;
      row[2] = e.potential;
      row[3] = e.spring;
      row[4] = e.total();
      row[5] = last ? out.internal_final : internal_kinetic_energy(model.system, v);
      row[6] = xcm[0];
      row[7] = xcm[1];
      row[8] = vcm[0];
      row[9] = vcm[1];
      row[10] = static_cast<double>(surface.contacts);
      row[11] = angle;
      csv->row(row, 12);
    }
    return state == scenes::SlideState::sliding;
  };
  out.run = with_integrator(out.step.integrator, [&](auto integrator) {
    set_tolerance(integrator, s.tol);
    const RunResult r = run_synchronized(model, integrator, rs, observe);
    out.adaptive = adaptive_json(integrator);
    return r;
  });
  if (out.run.status == RunStatus::interrupted) {
    out.end = "interrupted";
  } else if (state != scenes::SlideState::sliding) {
    out.end = scenes::slide_state_name(state);
  }
  out.contacts = surface.contacts;
  out.impulse = surface.impulse;
  out.mu_from_impulse = out.impulse[1] > 0.0 ? -out.impulse[0] / out.impulse[1] : 0.0;
  const double t_fit = out.first_contact_time >= 0.0 ? out.first_contact_time + s.fit_skip : out.run.time + 1.0;
  out.friction = analysis::estimate_friction(t_series, vx_series, d.g, t_fit);
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
}

inline io::Json friction_json(const analysis::FrictionFit& f) {
  io::Json j = io::Json::object();
  j["mu"] = f.mu;
  j["mu_error"] = f.mu_error;
  j["mu_error_independent_samples"] = f.fit.slope_error / (f.g > 0.0 ? f.g : 1.0);
  j["slope"] = f.fit.slope;
  j["intercept"] = f.fit.intercept;
  j["r_squared"] = f.fit.r_squared;
  j["residual_sd"] = f.fit.residual_sd;
  j["lag1_autocorrelation"] = f.fit.lag1_autocorrelation;
  j["points"] = f.fit.points;
  j["t_begin"] = f.t_begin;
  j["t_end"] = f.t_end;
  j["trusted"] = f.trusted;
  j["verdict"] = f.verdict;
  return j;
}

inline io::Json energies_json(const Energies& e, double internal, double translational) {
  io::Json j = io::Json::object();
  j["kinetic"] = e.kinetic;
  j["translational_kinetic"] = translational;
  j["internal_kinetic"] = internal;
  j["potential"] = e.potential;
  j["spring"] = e.spring;
  j["total"] = e.total();
  return j;
}

/// The results of one slide for summary.json.
inline io::Json slide_json(const SlideOutcome& o, const scenes::SlidingObjectDefinition& d) {
  io::Json j = io::Json::object();
  j["end"] = o.end;
  j["time_reached"] = o.run.time;
  j["first_contact_time"] = o.first_contact_time;
  io::Json st = io::Json::object();
  st["omega_max"] = o.step.estimate.omega_max;
  st["damping_rate"] = o.step.estimate.damping_rate;
  st["leapfrog_dt_limit"] = o.step.estimate.leapfrog_dt;
  st["integrator"] = integrator_name(o.step.integrator);
  st["dt_limit"] = o.step.limit;
  st["substeps"] = o.step.substeps;
  st["dt_used"] = o.step.dt_used;
  j["stability"] = st;
  if (o.adaptive.kind() != io::Json::Kind::null) j["adaptive"] = o.adaptive;
  j["friction"] = friction_json(o.friction);
  j["mu_from_impulse"] = o.mu_from_impulse;
  j["contacts"] = o.contacts;
  j["rotation_final"] = o.angle_final;
  j["rotation_max"] = o.angle_max;
  j["tumbled"] = o.angle_max > 0.5 * 3.14159265358979323846;
  j["impulse"] = std::vector<double>{o.impulse[0], o.impulse[1]};
  io::Json en = io::Json::object();
  en["initial"] = energies_json(o.initial, o.internal_initial, o.translational_initial);
  en["final"] = energies_json(o.final, o.internal_final, o.translational_final);
  en["max_total_drift"] = o.max_energy_drift;
  const double scale = o.translational_initial > 0.0 ? o.translational_initial : 1.0;
  en["max_total_drift_relative_to_initial_kinetic"] = o.max_energy_drift / scale;
  en["translational_kinetic_lost"] = o.translational_initial - o.translational_final;
  en["heat_gained"] = (o.internal_final + o.final.spring) - (o.internal_initial + o.initial.spring);
  en["damped"] = d.kd > 0.0;
  j["energy"] = en;
  j["wall_seconds"] = o.wall_seconds;
  return j;
}

/// A few lines for stdout: stability, how the run ended, mu, the energy bookkeeping.
inline std::string slide_report(const SlideOutcome& o, const scenes::SlidingObjectDefinition& d) {
  std::ostringstream s;
  s << "stability: omega_max = " << o.step.estimate.omega_max << "/time, damping rate "
    << o.step.estimate.damping_rate << "/time, " << integrator_name(o.step.integrator) << " limit dt < "
    << o.step.limit << "; dt = "
    << o.step.dt_used * static_cast<double>(o.step.substeps) << " in " << o.step.substeps << " substep(s)\n";
  s << "end: " << o.end << " at t = " << o.run.time << " (" << o.contacts << " contacts); rotation "
    << o.angle_final << " rad, largest " << o.angle_max << " rad"
    << (o.angle_max > 0.5 * 3.14159265358979323846 ? " (it tumbled)" : "") << "\n";
  const auto& f = o.friction;
  s << "friction: mu = " << f.mu << " +- " << f.mu_error << " (fit of vx_cm(t) over t in [" << f.t_begin << ", "
    << f.t_end << "], " << f.fit.points << " points, R^2 = " << f.fit.r_squared << "; "
    << (f.trusted ? "trusted" : "NOT trusted: " + f.verdict) << "); from the impulses -J_x/J_y = "
    << o.mu_from_impulse << "\n";
  const double lost = o.translational_initial - o.translational_final;
  const double heat = (o.internal_final + o.final.spring) - (o.internal_initial + o.initial.spring);
  s << "energy: E_tot " << o.initial.total() << " -> " << o.final.total() << " (max drift " << o.max_energy_drift
    << "); sliding kinetic energy lost " << lost << ", internal (kinetic + spring) gained " << heat
    << ", potential change " << o.final.potential - o.initial.potential;
  if (d.kd > 0.0) s << "; kd > 0: the rest was dissipated by the damping";
  s << "\n";
  return s.str();
}

}  // namespace springs::app
