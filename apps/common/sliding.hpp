#pragma once
/// \file sliding.hpp
/// What ex3_micro, ex4_macro and bonus1_slide3d share around the library's slide experiment
/// (springs/experiments/slide.hpp): the options, the summary and the printed report.

#include "app.hpp"
#include "frames.hpp"
#include "parameters.hpp"
#include "tolerance.hpp"

#include <springs/experiments/slide.hpp>
#include <springs/experiments/slide_sweep.hpp>
#include <springs/io/csv_writer.hpp>
#include "json.hpp"
#include <springs/scenes/sliding_object.hpp>

#include <filesystem>
#include <iostream>
#include <sstream>
#include <thread>
#include <string>
#include <vector>

namespace springs::app {

/// The options that are text on the command line, turned into the experiment's settings by
/// apply_slide_options.
struct SlideOptionText {
  TimeStep dt{0.002};                   ///< --dt, a number or auto
  std::string integrator = "leapfrog";  ///< --integrator
  std::string layout = "gaps";          ///< --layout
};

/// Registers every parameter of the object, the floor and the run (--v0, --seed, --rows, --cols,
/// --circles, --R, --ks, --kd, --g, --dt, --t-end, ...); with dim = 3 also --layers and
/// --floor-depth.
inline void add_slide_options(Parameters& p, scenes::SlidingObjectDefinition& d, experiments::SlideSettings& s,
                              SlideOptionText& text, int dim = 2) {
  p.add("rows", d.rows, "Nr, particle rows of the object (height, along y)", "particles", Range::closed(1, 1000));
  p.add("cols", d.cols, "Nc, particle columns of the object (length, along the slide direction)", "particles",
        Range::closed(1, 1000));
  if (dim == 3) {
    p.add("layers", d.layers, "Nz, particle layers of the object (depth, across the slide direction)", "particles",
          Range::closed(1, 1000));
  }
  p.add("mass", d.mass, "m, mass of each particle", "mass", Range::positive());
  p.add("L", d.spacing, "spring rest length along an axis (diagonals sqrt(2) L" + std::string(dim == 3 ? ", sqrt(3) L)" : ")"),
        "length", Range::positive());
  p.add("ks", d.ks, "spring constant", "force/length", Range::positive());
  p.add("kd", d.kd, "spring damping constant", "force time/length", Range::non_negative());
  p.add("g", d.g, "gravitational acceleration along -y", "length/time^2", Range::non_negative());
  p.add("circles", d.surface.count,
        dim == 3 ? "spheres (or cylinders) of the floor along x" : "C, number of circles of the surface", "circles",
        Range::closed(1, 1e6));
  if (dim == 3) p.add("floor-depth", d.floor_depth, "spheres of the floor along z", "spheres", Range::closed(1, 1e5));
  p.add("R", d.surface.radius, dim == 3 ? "sphere (cylinder) radius" : "circle radius", "length", Range::positive());
  p.add("pitch", d.surface.pitch, "mean distance between neighbouring centres, in units of R", "1", Range::positive(10));
  p.add("noise", d.surface.noise, "standard deviation of each centre gap (or position, see --layout), in units of R",
        "1", Range::non_negative(1));
  p.add("layout", text.layout,
        "what the noise jitters: gaps (c_{k+1} = c_k + R (pitch + noise N)) or positions (c_k = k R pitch + R noise N)",
        {"gaps", "positions"});
  p.add_seed(d.surface.seed);
  p.add("direction", d.direction,
        dim == 3 ? "slide direction in the floor plane, degrees from +x towards +z"
                 : "slide direction: 0 (towards +x) or 180 (towards -x)",
        "deg", Range::closed(-360, 360));
  p.add("v0", d.v0, "initial speed of every particle along the direction", "length/time", Range::closed(-1000, 1000));
  p.add("vy0", d.vy0, "initial vy of every particle", "length/time", Range::closed(-1000, 1000));
  p.add("spin", d.spin,
        dim == 3 ? "initial angular velocity about the horizontal axis across the direction" :
                   "initial angular velocity about the centre of mass (counter-clockwise)",
        "1/time", Range::closed(-1000, 1000));
  p.add("drop-height", d.drop_height, "start this high above the resting position", "length",
        Range::non_negative(1e4));
  p.add("clearance", d.clearance, "gap between the bottom of the object and the floor tops at rest", "length",
        Range::non_negative(1));
  p.add_time_step("dt", text.dt, "time step (output sampling step)", "time", Range::positive(1));
  p.add("integrator", text.integrator, "integrator", integrator_names());
  add_tolerance_option(p, s.tolerance);
  p.add_flag("force", s.step.force, "run even when dt/substeps is not below the integrator's stability limit");
  p.add("substeps", s.step.substeps, "integrator steps per dt; 0 = as few as the stability limit allows", "steps",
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

/// Moves the text options into the settings and the definition (after parsing).
inline void apply_slide_options(const SlideOptionText& text, scenes::SlidingObjectDefinition& d,
                                experiments::SlideSettings& s) {
  s.step.dt = text.dt.value;
  s.step.automatic = text.dt.automatic;
  s.integrator = parse_integrator(text.integrator);
  d.surface.layout = text.layout == "positions" ? FloorLayout::positions : FloorLayout::gaps;
}

/// Plans the time step (--dt auto, substeps, refusal) and writes the dt used back into `text`
/// (for summary.json); call before any output. Refuses a start that is not finite, a stability
/// estimate that under- or overflows, and too few (or overflowing) steps.
template <int Dim, class Floor>
TimeStepPlan plan_slide(const scenes::SlidingObjectDefinition& d, experiments::SlideSettings& s, SlideOptionText& text) {
  const auto model = scenes::make_sliding_object<Dim, Floor>(d);
  check_finite_start(model, "the sliding object");
  const TimeStepPlan plan = experiments::plan_slide_time_step(model, s);  // the object built once
  if (!model.forces.template get<SpringForce>().springs.empty() && !(plan.estimate.omega_max > 0.0)) {
    throw UsageError("the sliding object: the stability estimate underflows: the parameters (--ks, --kd, --mass) are "
                     "too extreme to simulate");
  }
  step_count(s.t_end, plan.dt_used, "--t-end");  // refuses too few steps, or so many they overflow
  s.step.dt = plan.dt;
  s.step.automatic = false;
  text.dt.value = plan.dt;
  return plan;
}

/// A 2D camera that follows the object along x and shows the circles whole and the object's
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

/// The on_step observer of a 2D slide that draws frames (none without a recorder).
struct SlideFrames2D {
  FrameRecorder* recorder = nullptr;
  double particle_radius = 0.1;  ///< drawn radius [length]

  void operator()(double t, const scenes::SlidingObjectModel& m) const {
    if (!recorder) return;
    const auto& surface = m.colliders.get<CircleSurface>();
    SceneView2D view;
    view.x = &m.system.x;
    view.particle_radius = particle_radius;
    view.springs = &m.forces.get<SpringForce>().springs;
    view.circle_x = &surface.centre_x;
    view.circle_y = surface.centre_y;
    view.circle_radius = surface.radius;
    recorder->capture(t, view);
  }
};

inline Json friction_json(const analysis::FrictionFit& f) {
  Json j = Json::object();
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

inline Json phases_json(const analysis::SlidingPhases& p) {
  Json j = Json::object();
  j["t_begin"] = p.t_begin;
  j["deceleration_end"] = p.t_break;
  j["t_end"] = p.t_end;
  j["creeping"] = p.creeping;
  j["deceleration_slope"] = p.deceleration_slope;
  j["creep_slope"] = p.creep_slope;
  j["creep_mean_speed"] = p.creep_mean_speed;
  j["creep_duration"] = p.creep_duration;
  return j;
}

inline Json energies_json(const Energies& e, double internal, double translational) {
  Json j = Json::object();
  j["kinetic"] = e.kinetic;
  j["translational_kinetic"] = translational;
  j["internal_kinetic"] = internal;
  j["potential"] = e.potential;
  j["spring"] = e.spring;
  j["total"] = e.total();
  return j;
}

template <int Dim>
std::vector<double> to_list(const Vector<Dim>& v) {
  return std::vector<double>(v.data(), v.data() + Dim);
}

/// The results of one slide for summary.json.
template <int Dim>
Json slide_json(const experiments::SlideOutcome<Dim>& o, const scenes::SlidingObjectDefinition& d) {
  Json j = Json::object();
  j["end"] = o.end;
  j["time_reached"] = o.run.time;
  j["first_contact_time"] = o.first_contact_time;
  j["direction_of_travel"] = to_list<Dim>(o.travel);
  j["stability"] = time_step_json(o.step);
  if (o.adaptive) j["adaptive"] = adaptive_json(*o.adaptive, o.tolerance);
  j["phases"] = phases_json(o.phases);
  j["friction"] = friction_json(o.friction);
  j["mu_from_impulse"] = o.mu_from_impulse;
  j["contacts"] = o.contacts;
  j["rotation_final"] = o.angle_final;
  j["rotation_max"] = o.angle_max;
  j["tumbled"] = o.tumbled();
  j["impulse"] = to_list<Dim>(o.impulse);
  Json en = Json::object();
  en["initial"] = energies_json(o.initial, o.internal_initial, o.translational_initial);
  en["final"] = energies_json(o.final, o.internal_final, o.translational_final);
  en["max_total_drift"] = o.max_energy_drift;
  const double scale = o.translational_initial > 0.0 ? o.translational_initial : 1.0;
  en["max_total_drift_relative_to_initial_kinetic"] = o.max_energy_drift / scale;
  en["translational_kinetic_lost"] = o.translational_lost();
  en["heat_gained"] = o.internal_gained();
  en["dissipated"] = o.dissipated();
  en["damped"] = d.kd > 0.0;
  j["energy"] = en;
  j["wall_seconds"] = o.wall_seconds;
  return j;
}

/// A few lines for stdout: stability, how the run ended, mu, the creep, the energy bookkeeping.
template <int Dim>
std::string slide_report(const experiments::SlideOutcome<Dim>& o, const scenes::SlidingObjectDefinition& d) {
  std::ostringstream s;
  s << time_step_report(o.step) << "\n";
  s << "end: " << o.end << " at t = " << o.run.time << " (" << o.contacts << " contacts); rotation "
    << o.angle_final << " rad, largest " << o.angle_max << " rad" << (o.tumbled() ? " (it tumbled)" : "") << "\n";
  const auto& f = o.friction;
  s << "friction: mu = " << f.mu << " +- " << f.mu_error << " (fit of v_cm along the slide over t in [" << f.t_begin
    << ", " << f.t_end << "], " << f.fit.points << " points, R^2 = " << f.fit.r_squared << "; "
    << (f.trusted ? "trusted" : "NOT trusted: " + f.verdict) << "); from the impulses -J.u/J_y = "
    << o.mu_from_impulse << "\n";
  if (o.phases.creeping) {
    s << "creep: the deceleration ended at t = " << o.phases.t_break << "; then " << o.phases.creep_duration
      << " time units at a mean speed of " << o.phases.creep_mean_speed << " (slope " << o.phases.creep_slope
      << " against " << o.phases.deceleration_slope << " before), left out of the fit\n";
  }
  s << "energy: E_tot " << o.initial.total() << " -> " << o.final.total() << " (max drift " << o.max_energy_drift
    << "); sliding kinetic energy lost " << o.translational_lost() << ", internal (kinetic + spring) gained "
    << o.internal_gained() << ", potential change " << o.final.potential - o.initial.potential << ", dissipated "
    << o.dissipated();
  if (d.kd > 0.0) s << " (by the damping, kd > 0)";
  s << "\n";
  return s.str();
}

/// The columns of sweep.csv, one row per finished run.
template <int Dim>
const std::vector<experiments::CsvColumn<experiments::SweepRun<Dim>>>& sweep_columns() {
  using R = experiments::SweepRun<Dim>;
  static const std::vector<experiments::CsvColumn<R>> columns = {
      {"v0 [length/time]", [](const R& r) { return r.v0; }},
      {"seed [1]", [](const R& r) { return static_cast<double>(r.seed); }},
      {"mu [1]", [](const R& r) { return r.outcome.friction.mu; }},
      {"mu_error [1]", [](const R& r) { return r.outcome.friction.mu_error; }},
      {"r_squared [1]", [](const R& r) { return r.outcome.friction.fit.r_squared; }},
      {"mu_from_impulse [1]", [](const R& r) { return r.outcome.mu_from_impulse; }},
      {"sliding_time [time]", [](const R& r) { return r.outcome.friction.t_end - r.outcome.friction.t_begin; }},
      {"creep_time [time]", [](const R& r) { return r.outcome.phases.creep_duration; }},
      {"trusted [1]", [](const R& r) { return r.outcome.friction.trusted ? 1.0 : 0.0; }},
  };
  return columns;
}

/// Runs the sweep (experiments::run_slide_sweep), writes OUT/sweep.csv (finished runs only) and
/// summary.json, prints the answer. An interrupted sweep is marked partial, reports what
/// finished and draws a conclusion only where every speed kept at least two runs.
template <int Dim, class Floor>
int slide_sweep_main(const scenes::SlidingObjectDefinition& d, const experiments::SlideSettings& s,
                     const TimeStepPlan& plan, const std::vector<double>& speeds, long surfaces, long threads_option,
                     const std::filesystem::path& out, Json summary) {
  const unsigned threads =
      threads_option > 0 ? static_cast<unsigned>(threads_option) : std::max(1U, std::thread::hardware_concurrency());
  const auto r = experiments::run_slide_sweep<Dim, Floor>(d, s, plan, speeds, surfaces, threads);
  const auto& columns = sweep_columns<Dim>();
  io::CsvWriter csv((out / "sweep.csv").string(), experiments::csv_header(columns));
  std::vector<double> row(columns.size());
  for (const auto& run : r.runs) {
    if (!run.finished) continue;
    for (std::size_t c = 0; c < columns.size(); ++c) row[c] = columns[c].value(run);
    csv.row(row);
  }
  csv.close();
  std::cout << time_step_report(plan) << "\n";
  std::cout << "sweep: " << surfaces << " floors per v0, " << r.threads << " threads, " << r.wall_seconds << " s; "
            << r.finished << " of " << r.runs.size() << " runs finished" << (r.partial ? " (PARTIAL: interrupted)" : "")
            << "\n";
  Json groups = Json::array();
  for (const auto& g : r.groups) {
    Json j = Json::object();
    j["v0"] = g.v0;
    j["runs"] = g.runs;
    if (g.runs == 0) {  // interrupted before any run of this speed finished: no statistics
      groups.push_back(j);
      std::cout << "  v0 = " << g.v0 << ": no finished run\n";
      continue;
    }
    j["mu_mean"] = g.mu_mean;
    j["mu_sd"] = g.mu_sd;
    j["mu_mean_error"] = g.mu_mean_error;
    groups.push_back(j);
    std::cout << "  v0 = " << g.v0 << ": mu = " << g.mu_mean << " (sd " << g.mu_sd << " over " << g.runs
              << " floors, standard error of the mean " << g.mu_mean_error << ")\n";
  }
  Json dep = Json::object();
  std::ostringstream answer;
  if (r.has_dependence) {
    const auto& ci = r.dependence;
    dep["slope_dmu_dv0"] = ci.slope;
    dep["ci95"] = std::vector<double>{ci.low, ci.high};
    dep["points"] = r.dependence_points;
    dep["significant"] = ci.excludes_zero();
    answer << (r.partial ? "Partial sweep: " : "") << "Fitting mu = a + b v0 over the " << r.dependence_points
           << " finished runs gives b = dmu/dv0 = " << ci.slope << " per unit speed, 95 % confidence interval ["
           << ci.low << ", " << ci.high << "]: the friction coefficient " << (ci.excludes_zero() ? "IS" : "is NOT")
           << " significantly velocity dependent at the 95 % level.";
  } else {
    answer << "No conclusion on a velocity dependence: it needs at least two speeds with two finished runs each"
           << (r.partial ? " (the sweep was interrupted)" : "") << ".";
  }
  dep["answer"] = answer.str();
  std::cout << answer.str() << "\n";

  Json& res = summary["results"];
  res["mode"] = "sweep";
  res["csv"] = "sweep.csv";
  res["surfaces"] = surfaces;
  res["threads"] = static_cast<long>(r.threads);
  res["wall_seconds"] = r.wall_seconds;
  res["stability"] = time_step_json(plan);
  res["planned_runs"] = static_cast<long>(r.runs.size());
  res["finished_runs"] = r.finished;
  res["partial"] = r.partial;
  res["by_v0"] = groups;
  res["velocity_dependence"] = dep;
  res["failed_runs"] = r.failed;
  res["untrusted_fits"] = r.untrusted;
  summary["status"] = r.partial ? "interrupted" : "completed";
  app::save_summary(out, summary);
  std::cout << "wrote " << (out / "sweep.csv").string() << " and " << (out / "summary.json").string() << "\n";
  return r.partial ? exit_interrupted : exit_ok;
}

}  // namespace springs::app
