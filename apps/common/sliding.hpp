#pragma once
/// \file sliding.hpp
/// What ex3_micro, ex4_macro and bonus1_slide3d share around the library's slide experiment
/// (springs/experiments/slide.hpp): the options, the time step, the frames, one slide and the
/// sweep inside a Run.

#include "app.hpp"
#include "energy_drift.hpp"
#include "frames.hpp"
#include "memory.hpp"
#include "parameters.hpp"
#include "run.hpp"
#include "tolerance.hpp"

#include <springs/colliders/sphere_floor.hpp>
#include <springs/experiments/slide.hpp>
#include <springs/experiments/slide_ensemble.hpp>
#include <springs/experiments/slide_sweep.hpp>
#include <springs/io/csv_writer.hpp>
#include <springs/io/describe.hpp>
#include <springs/scenes/sliding_object.hpp>

#include <algorithm>
#include <iostream>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace springs::app {

/// The options that are text on the command line, turned into the experiment's settings by
/// apply_slide_options.
struct SlideOptionText {
  TimeStep dt{0.002};                   ///< --dt, a number or auto
  std::string integrator = "leapfrog";  ///< --integrator
  std::string layout = "gaps";          ///< --layout
  std::string contact = contact_rule_name(default_contact_rule);  ///< --contact
  TimeStep start_x{0.0, true};          ///< --start-x, a number or auto (as far back as the floor allows)
  DriftOptions drift;                   ///< --drift-tolerance, --allow-drift
  double max_memory = 0.0;              ///< --max-memory [GiB]; 0 = the memory available
};

/// Registers every parameter of the object, the floor and the run (--v0, --seed, --rows, --cols,
/// --circles, --R, --ks, --kd, --g, --dt, --t-end, --start-x, --contact, --drift-tolerance, ...);
/// with dim = 3 also --layers and --floor-depth.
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
  p.add_number_or_auto("start-x", text.start_x,
                       "x of the object's rear" + std::string(dim == 3 ? "-centre point" : " bottom particle") +
                           " at t = 0 (every particle must start over the floor)",
                       "length", Range{}, "as far back as the floor allows");
  add_contact_option(p, text.contact, dim == 3 ? "the floor" : "the circles");
  add_drift_options(p, text.drift);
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
  p.add("mu-tolerance", s.friction.max_relative_half_width,
        "mu is trusted when its 95 % interval is within +- this share of mu", "1",
        Range::positive(1));
  add_memory_option(p, text.max_memory);
}

/// --seeds: the floors (seeds seed, seed+1, ...) mu is measured over (experiments::EnsemblePolicy).
inline void add_floors_option(Parameters& p, TimeStep& seeds) {
  p.add_integer_or_auto("seeds", seeds,
                        "floors (random surfaces of seeds seed, seed+1, ...) the friction coefficient is measured "
                        "over; 1 = this run's floor alone",
                        "floors", Range::closed(1, 4096),
                        "this floor alone if its mu is trusted, else 8, 16, ..., 256 floors until it is");
}

inline experiments::EnsemblePolicy ensemble_policy(const TimeStep& seeds) {
  experiments::EnsemblePolicy policy;
  policy.automatic = seeds.automatic;
  policy.floors = seeds.automatic ? 1 : static_cast<long>(seeds.value);
  return policy;
}

/// The memory of `at_once` slides side by side (a sweep's workers; 1 for a single run) and of
/// the frames, from the sizes alone (memory.hpp).
template <int Dim, class Floor>
MemoryEstimate slide_memory(const scenes::SlidingObjectDefinition& d, long at_once, const FrameOptions* frames) {
  MemoryEstimate e;
  const double runs = static_cast<double>(std::max(1L, at_once));
  const double particles = static_cast<double>(d.rows) * d.cols * (Dim == 3 ? d.layers : 1);
  e.add(runs * particles, Dim == 3 ? memory_cost::object_particle_3d : memory_cost::object_particle_2d, "particles");
  e.options = Dim == 3 ? "--rows/--cols/--layers" : "--rows/--cols";
  if (Dim == 3 && std::is_same_v<Floor, SphereFloor>) {
    e.add(runs * static_cast<double>(d.surface.count) * d.floor_depth, memory_cost::floor_sphere, "floor spheres");
    e.options += "/--circles/--floor-depth";
  } else {
    e.add(runs * static_cast<double>(d.surface.count), memory_cost::circle, "circles");
    e.options += "/--circles";
  }
  if (at_once > 1) e.options += "/--threads";
  if (frames && frames->enabled) {
    e.bytes += memory_cost::frames(true, frames->width, frames->height, frames->supersample);
    e.options += "/--size/--supersample";
  }
  return e;
}

/// Moves the text options into the settings and the definition (after parsing).
inline void apply_slide_options(const SlideOptionText& text, scenes::SlidingObjectDefinition& d,
                                experiments::SlideSettings& s) {
  s.step.dt = text.dt.value;
  s.step.automatic = text.dt.automatic;
  s.integrator = parse_integrator(text.integrator);
  d.surface.layout = text.layout == "positions" ? FloorLayout::positions : FloorLayout::gaps;
  d.surface.contact = parse_contact_rule(text.contact);
  d.start_x = text.start_x.automatic ? std::numeric_limits<double>::quiet_NaN() : text.start_x.value;
  s.drift_tolerance = text.drift.tolerance;
  s.stop_on_drift = !text.drift.allow;
}

/// Plans the time step (--dt auto, substeps, refusal) and writes the dt used and the start x
/// back into `text` (for summary.json); call before any output. Refuses a start that is not finite, a stability
/// estimate that under- or overflows, and (plan_time_step) too few or too many steps.
/// The memory of `at_once` runs side by side (slide_memory) is checked first (--max-memory),
/// before the object is built, and again with the samples of the analysis once the step is known.
template <int Dim, class Floor>
TimeStepPlan plan_slide(const scenes::SlidingObjectDefinition& d, experiments::SlideSettings& s, SlideOptionText& text,
                        long at_once = 1, const FrameOptions* frames = nullptr) {
  check_memory(slide_memory<Dim, Floor>(d, at_once, frames), text.max_memory);
  const auto model = scenes::make_sliding_object<Dim, Floor>(d);
  check_finite_start(model, "the sliding object");
  throw_if_interrupted();
  const TimeStepPlan plan = experiments::plan_slide_time_step(model, s);  // the object built once
  if (!model.forces.template get<SpringForce>().springs.empty() && !(plan.estimate.omega_max > 0.0)) {
    throw UsageError("the sliding object: the stability estimate underflows: the parameters (--ks, --kd, --mass) are "
                     "too extreme to simulate");
  }
  // With the step known, the samples of the analysis (t, v_slide, J.u, J_y at every dt) join the estimate.
  MemoryEstimate memory = slide_memory<Dim, Floor>(d, at_once, frames);
  memory.add(static_cast<double>(std::max(1L, at_once)) * static_cast<double>(experiments::slide_series_capacity(plan.steps)),
             4.0 * sizeof(double), "samples of the analysis");
  memory.options += "/--t-end/--dt";
  check_memory(memory, text.max_memory);
  s.step.dt = plan.dt;
  s.step.automatic = false;
  text.dt.value = plan.dt;
  // The rear-centre point: midway between the rear bottom particles of the first and last layer.
  const Index last_layer = static_cast<Index>(d.cols * d.rows * (d.layers - 1));
  text.start_x.value = 0.5 * (model.system.x(0, 0) + model.system.x(last_layer, 0));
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

/// Runs one slide of `run` (its part `part`, if the run has parts), its time series in
/// OUT/csv_name, calling on_step(t, model) at every dt (frames); a blow-up ends the run through
/// Run::guard, energy books beyond their tolerance through Run::energy_check.
template <int Dim, class Floor, class OnStep>
experiments::SlideOutcome<Dim> slide_into(Run& run, const std::string& csv_name, const scenes::SlidingObjectDefinition& d,
                                          const experiments::SlideSettings& s, const TimeStepPlan& plan,
                                          OnStep&& on_step, const std::string& part = "") {
  std::cout << time_step_report(plan) << "\n";
  io::CsvWriter& csv = run.table<experiments::SlideSample<Dim>>(csv_name);
  auto o = run.guard([&] { return experiments::run_slide<Dim, Floor>(d, s, plan, &csv, std::forward<OnStep>(on_step)); },
                     part);
  run.energy_check(o.ledger, !s.stop_on_drift, drift_cause(d.surface.contact, plan), part);
  return o;
}

/// mu over many floors in one line: the value with its error and 95 % interval, -a/g and the
/// normal force it implies, how many floors were trusted alone, and the verdict; or that there is
/// no answer, and why.
inline std::string floors_summary(const analysis::FrictionOverFloors& f) {
  if (f.measured < 2) return "mu over " + std::to_string(f.runs) + " floors: no answer: " + f.verdict;
  const analysis::Estimate m = f.headline();
  return "mu over " + std::to_string(f.measured) + " floors: " + io::format_number(m.value, 4) + " +- " +
         io::format_number(m.error, 2) + " (95 % interval [" + io::format_number(m.low_95(), 4) + ", " +
         io::format_number(m.high_95(), 4) + "]); -a/g " + io::format_number(f.deceleration.value, 4) + " (F_n = " +
         io::format_number(f.normal_force_ratio(), 3) + " M g); " + std::to_string(f.trusted_runs) +
         " trusted alone; " + f.verdict;
}

/// "N of M runs blew up and are left out (v0 = .., seed ..: error; ...)": the failed runs of a
/// sweep or ensemble, the first three named with their error; empty when none failed.
template <int Dim>
std::string failed_runs_text(const std::vector<experiments::SweepRun<Dim>>& runs, const char* what) {
  std::string named;
  long failed = 0;
  for (const auto& x : runs) {
    if (x.error.empty()) continue;
    if (++failed <= 3) {
      named += (named.empty() ? "" : "; ") + ("v0 = " + io::format_number(x.v0) + ", seed " + std::to_string(x.seed) +
                                              ": " + x.error);
    }
  }
  if (failed == 0) return "";
  return std::to_string(failed) + " of " + std::to_string(runs.size()) + " " + what +
         " blew up and are left out of the answers (" + named + (failed > 3 ? "; ..." : "") + ")";
}

/// mu of the slide `first` over the floors --seeds asks for (experiments::run_slide_ensemble),
/// after the run itself. When more than one floor ran: the ensemble's block (results.floors, or
/// results.<part>_floors for a part of a run) and OUT/floors.csv (<part>_floors.csv; one row per
/// finished floor, the columns of sweep.csv). The run is distrusted (status "untrusted", exit 3)
/// when a floor blew up (naming it) or its headline mu is not trusted, with the reason and what
/// to change. A slide whose own
/// energy books failed, or that was interrupted, ends on its own status and runs no more floors.
template <int Dim, class Floor>
void slide_floors(Run& run, const scenes::SlidingObjectDefinition& d, const experiments::SlideSettings& s,
                  const TimeStepPlan& plan, const experiments::SlideOutcome<Dim>& first,
                  const experiments::EnsemblePolicy& policy, long threads_option, const std::string& part = "") {
  if (!first.ledger.kept() || first.run.status == RunStatus::interrupted) return;
  const auto e = experiments::run_slide_ensemble<Dim, Floor>(d, s, plan, first, policy, sweep_threads(threads_option));
  const std::string prefix = part.empty() ? "" : part + "_";
  if (!e.single()) {
    run.part(prefix + "floors", e,
             "mu over the floors of seeds seed, seed+1, ... (--seeds)" + (part.empty() ? "" : ", part " + part));
    io::CsvWriter& csv = run.table<experiments::SweepRun<Dim>>(prefix + "floors.csv");
    for (const auto& x : e.runs) {
      if (x.finished) io::write_row(csv, x);
    }
    std::cout << (part.empty() ? "" : "(" + part + ") ") << floors_summary(e.friction) << "\n";
  }
  if (e.partial) run.set_status(RunStatus::interrupted);
  if (const std::string failed = failed_runs_text(e.runs, "floors"); !failed.empty()) {
    run.distrust((part.empty() ? "" : part + ": ") + failed);
  }
  if (!e.trusted()) {
    const std::string verdict = e.verdict();
    const bool advised = verdict.find("--seeds") != std::string::npos;  // the verdict already says what to change
    run.distrust((part.empty() ? "" : part + ": ") + "mu " + (e.single() ? "of this floor" : "over the floors") +
                 ": " + verdict + (e.floors < 256 && !advised ? " (more floors: --seeds N or --seeds auto)" : ""));
  }
}

/// Runs the sweep (experiments::run_slide_sweep) of the run, or of its part `part`: OUT/sweep.csv
/// (<part>_sweep.csv; finished runs only), results (results.<part>), one line per speed. An
/// interrupted sweep is marked so and reports what finished; a run that blew up, or a speed whose
/// mu is not trusted, distrusts the run (status "untrusted", exit 3), naming it and why.
template <int Dim, class Floor>
void slide_sweep_into(Run& run, const scenes::SlidingObjectDefinition& d, const experiments::SlideSettings& s,
                      const TimeStepPlan& plan, const std::vector<double>& speeds, long surfaces, long threads_option,
                      const std::string& part = "") {
  const unsigned threads = sweep_threads(threads_option);
  const std::string label = part.empty() ? "" : "(" + part + ") ";
  std::cout << label << time_step_report(plan) << "\n";
  experiments::SlideSettings each = s;
  each.stop_on_drift = false;  // every run of the sweep goes to its end, as a single run with --allow-drift
  const auto r = experiments::run_slide_sweep<Dim, Floor>(d, each, plan, speeds, surfaces, threads);
  io::CsvWriter& csv = run.table<experiments::SweepRun<Dim>>(part.empty() ? "sweep.csv" : part + "_sweep.csv");
  for (const auto& x : r.runs) {
    if (x.finished) io::write_row(csv, x);
  }
  if (part.empty()) {
    run.results(r);
  } else {
    run.part(part, r, "part " + part + ": mu against v0 over the floors (--sweep)");
  }
  std::string untrusted;
  for (const auto& g : r.groups) {
    std::cout << label << "v0 = " << io::format_number(g.v0) << ": " << floors_summary(g.friction) << "\n";
    if (!g.friction.trusted) {
      untrusted += (untrusted.empty() ? "" : "; ") + ("v0 = " + io::format_number(g.v0) + ": " + g.friction.verdict);
    }
  }
  if (r.partial) run.set_status(RunStatus::interrupted);
  if (const std::string failed = failed_runs_text(r.runs, "runs"); !failed.empty()) {
    run.distrust((part.empty() ? "" : part + ": ") + failed);
  }
  if (!untrusted.empty()) {
    run.distrust((part.empty() ? "" : part + ": ") + "mu not trusted at " + untrusted + " (more floors: --surfaces N)");
  }
}

/// The sweep as the whole run (slide_sweep_into), ended: the summary, the answer, the exit code.
template <int Dim, class Floor>
int slide_sweep(Run& run, const scenes::SlidingObjectDefinition& d, const experiments::SlideSettings& s,
                const TimeStepPlan& plan, const std::vector<double>& speeds, long surfaces, long threads_option) {
  slide_sweep_into<Dim, Floor>(run, d, s, plan, speeds, surfaces, threads_option);
  return run.finish();
}

}  // namespace springs::app
