#pragma once
/// \file slide.hpp
/// The slide experiment of exercises 3 and 4 and bonus exercise 1, for any Dim and floor: the
/// time step, the run with its CSV and observers, the end of the slide, the energy bookkeeping,
/// the friction coefficient over the decelerating phase by its two estimators, and the creep after it.
/// Apps and tests call the same run_slide.

#include <springs/analysis/friction.hpp>
#include <springs/diagnostics.hpp>
#include <springs/energy_ledger.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/io/csv_writer.hpp>
#include <springs/io/describe.hpp>
#include <springs/scenes/sliding_object.hpp>
#include <springs/simulation.hpp>
#include <springs/time_step.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace springs::experiments {

/// How a slide is run and judged. Defaults are exercise 3's.
struct SlideSettings {
  TimeStepRequest step = default_step();  ///< dt (the output sampling step), substeps, force
  IntegratorKind integrator = IntegratorKind::leapfrog;
  double tolerance = 1e-6;   ///< atol = rtol of the adaptive integrators (dopri5, tsit5) [1]
  double t_end = 100.0;      ///< longest simulated time; most runs end earlier [time]
  long sample_every = 10;    ///< CSV row every this many steps of dt
  double stop_speed = 0.05;  ///< the object has stopped when |v_cm| falls below this [length/time]
  double fit_skip = 0.0;     ///< time after the first contact left out of the friction fit [time]
  analysis::PhaseCriteria phases;  ///< when a slow tail is a creep, left out of the fit
  analysis::FrictionCriteria friction;  ///< when mu is trusted (--mu-tolerance sets its interval width)
  double drift_tolerance = default_drift_tolerance;   ///< relative energy drift the ledger allows (EnergyLedger) [1]
  bool stop_on_drift = false;      ///< end the slide at the first sample beyond drift_tolerance

  static TimeStepRequest default_step() {
    TimeStepRequest r;
    r.dt = 0.002;
    r.substeps = 0;  // as few as keep dt/substeps stable
    r.has_substeps = true;
    r.fallback = 0.002;
    return r;
  }
};

/// The samples a slide keeps for its analysis (t, v_slide, J.u, J_y at every dt): one per step
/// of dt and the start, at most 2^24 (a longer run keeps its first 2^24 steps of dt: 537 MB).
inline std::size_t slide_series_capacity(long steps) {
  return static_cast<std::size_t>(std::min(steps + 1, 1L << 24));
}

/// The time step of the slide for a built sliding object: the stability estimate of its
/// springs, then plan_time_step. Throws std::invalid_argument for a refused step.
template <class SlidingModel>
TimeStepPlan plan_slide_time_step(const SlidingModel& model, const SlideSettings& s) {
  TimeStepRequest request = s.step;
  request.duration = s.t_end;
  return plan_time_step(s.integrator, scenes::sliding_object_stability(model), request);
}

/// The same, building the object from its definition.
template <int Dim, class Floor>
TimeStepPlan plan_slide_time_step(const scenes::SlidingObjectDefinition& d, const SlideSettings& s) {
  return plan_slide_time_step(scenes::make_sliding_object<Dim, Floor>(d), s);
}

/// One sample of the slide, at the instant of the positions.
template <int Dim>
struct SlideSample {
  double t = 0.0;              ///< [time]
  Energies energies;
  double internal = 0.0;       ///< kinetic energy relative to the centre of mass [energy]
  Vector<Dim> x_cm = Vector<Dim>::Zero();
  Vector<Dim> v_cm = Vector<Dim>::Zero();
  double v_slide = 0.0;        ///< v_cm . u, u the direction of travel [length/time]
  double contacts = 0.0;       ///< reflections so far
  double angle = 0.0;          ///< pitch of the bottom edge in the plane of u and e_y, unwrapped [rad]
};

/// The slide's CSV columns (springs/io/describe.hpp), one row per sample.
template <class F, int Dim>
void describe(F& f, const SlideSample<Dim>& s) {
  f.field("t", s.t, "time", "time of the sample");
  describe(f, s.energies);
  f.field("E_internal", s.internal, "energy", "kinetic energy relative to the centre of mass (part of E_k)");
  f.field("x_cm", s.x_cm[0], "length", "centre of mass, x");
  f.field("y_cm", s.x_cm[1], "length", "centre of mass, y (height)");
  if constexpr (Dim == 3) f.field("z_cm", s.x_cm[2], "length", "centre of mass, z");
  f.field("vx_cm", s.v_cm[0], "length/time", "centre-of-mass velocity, x");
  f.field("vy_cm", s.v_cm[1], "length/time", "centre-of-mass velocity, y");
  if constexpr (Dim == 3) f.field("vz_cm", s.v_cm[2], "length/time", "centre-of-mass velocity, z");
  f.field("v_slide", s.v_slide, "length/time", "centre-of-mass velocity along the direction of travel");
  f.field("contacts", s.contacts, "1", "reflections off the floor so far");
  f.field("angle", s.angle, "rad", "pitch of the bottom edge since t = 0, unwrapped");
}

/// One slide and what was measured.
template <int Dim>
struct SlideOutcome {
  TimeStepPlan step;
  RunResult run;
  std::optional<AdaptiveStatistics> adaptive;  ///< an adaptive integrator's steps; empty for fixed-step ones
  std::string end = "t_end";        ///< left_surface, stopped, t_end, energy_drift or interrupted
  Vector<Dim> travel = Vector<Dim>::Zero();  ///< u, the unit direction of travel (sign of v0 times e)
  double first_contact_time = -1.0; ///< time of the first reflection; -1 if none [time]
  double last_contact_time = -1.0;  ///< time of the last reflection; -1 if none [time]
  analysis::SlidingPhases phases;   ///< deceleration, and the creep after it
  analysis::FrictionFit friction;   ///< mu over the deceleration: from v_slide(t) and from the floor's impulse
  long contacts = 0;                ///< reflections
  long contact_fallbacks = 0;       ///< contacts the rule handed to a simpler one (the floor's fallbacks)
  std::string contact_rule;         ///< the floor's contact rule (contact_rule.hpp)
  Vector<Dim> impulse = Vector<Dim>::Zero();  ///< impulse the floor gave over the whole run [mass length/time]
  Energies initial, final;
  double internal_initial = 0.0, internal_final = 0.0;            ///< internal kinetic energy [energy]
  double translational_initial = 0.0, translational_final = 0.0;  ///< 1/2 M V_cm^2 [energy]
  double max_energy_drift = 0.0;    ///< max |E_tot(t) - E_tot(0)| over the samples [energy]
  double angle_final = 0.0;         ///< pitch of the bottom edge since t = 0, unwrapped [rad]
  double angle_max = 0.0;           ///< largest |pitch| reached [rad]; above pi/2 it tumbled
  bool damped = false;              ///< the springs are damped (kd > 0): energy leaves the object
  EnergyLedger ledger;              ///< the energy books, kept at every dt: E(t) - E(0), with damping + its work
  double wall_seconds = 0.0;        ///< run time of the simulation and its analysis [s]

  bool tumbled() const { return angle_max > 0.5 * 3.14159265358979323846; }
  /// Sliding kinetic energy lost: 1/2 M V_cm^2 at the start minus at the end [energy].
  double translational_lost() const { return translational_initial - translational_final; }
  /// Internal energy gained (kinetic relative to the centre of mass, plus spring) [energy].
  double internal_gained() const { return (internal_final + final.spring) - (internal_initial + initial.spring); }
  /// The rest of the total energy lost: what the damping dissipated (0 up to the integrator's error when kd = 0) [energy].
  double dissipated() const { return initial.total() - final.total(); }
};

/// Does nothing at each step of dt (no frames).
struct NoSlideObserver {
  template <class M>
  void operator()(double, const M&) const {}
};

/// Runs one slide with the planned step until the object leaves the floor, stops, or t_end (or,
/// with stop_on_drift, the energy books first leave drift_tolerance: end "energy_drift");
/// writes a CSV row (the columns of describe(SlideSample)) every sample_every steps of dt and at
/// the end when `csv` is given; calls on_step(t, model) at every dt (frames). Samples v_slide and
/// the floor's cumulative impulse (J.u, J_y) at every dt for the phase split and the two friction
/// estimators (buffers reserved up front, so the loop does not allocate). Keeps the energy books
/// (EnergyLedger) at every dt: without damping E(t) - E(0); with kd > 0 also the damping's power
/// dissipation_rate (Eq. 5's kd (r^ . dv)^2 per spring, at the synchronised velocities),
/// integrated by the trapezoid rule over dt.
/// Throws SimulationError if the state stops being finite.
template <int Dim, class Floor, class OnStep = NoSlideObserver>
SlideOutcome<Dim> run_slide(const scenes::SlidingObjectDefinition& d, const SlideSettings& s, const TimeStepPlan& plan,
                            io::CsvWriter* csv = nullptr, OnStep&& on_step = OnStep{}) {
  const auto wall_start = std::chrono::steady_clock::now();
  SlideOutcome<Dim> out;
  out.step = plan;
  auto model = scenes::make_sliding_object<Dim, Floor>(d);
  const auto& floor = model.colliders.template get<Floor>();
  const SpringList& springs = model.forces.template get<SpringForce>().springs;
  out.damped = d.kd > 0.0;
  out.ledger = EnergyLedger(s.drift_tolerance, out.damped);
  bool drifted = false;
  const long k = plan.substeps;
  const long user_steps = plan.steps;
  RunSettings rs;
  rs.dt = plan.dt_used;
  rs.steps = plan.integrator_steps;
  rs.sample_every = k;
  rs.stability_limit = plan.limit;
  out.travel = scenes::slide_direction<Dim>(d.direction) * (d.v0 < 0.0 ? -1.0 : 1.0);
  const Vector<Dim> u = out.travel;

  std::vector<double> t_series, v_series, jt_series, jn_series;
  const std::size_t capacity = slide_series_capacity(user_steps);
  for (auto* series : {&t_series, &v_series, &jt_series, &jn_series}) series->reserve(capacity);
  // The object's pitch: the angle of its bottom edge (particle 0 to particle Nc-1, or to particle
  // Nc in a single column) in the plane of u and e_y, unwrapped from sample to sample.
  const Index edge_end = d.cols > 1 ? d.cols - 1 : (d.rows > 1 ? d.cols : 0);
  auto edge_angle = [&] {
    const Vector<Dim> e = model.system.x.row(edge_end) - model.system.x.row(0);
    return edge_end > 0 ? std::atan2(e[1], e.dot(u)) : 0.0;
  };
  double previous_angle = edge_angle();
  double angle = 0.0;
  bool moving = false;
  scenes::SlideState state = scenes::SlideState::sliding;
  SlideSample<Dim> sample;
  long contacts_seen = 0;
  // The samples just before the first and the last contact: the decelerating phase runs from
  // one to the other, so that it holds the first kick from the floor and leaves out the flight
  // off the floor's end after the last one (no force on the object then but gravity).
  double previous_t = 0.0, before_first_contact = 0.0, before_last_contact = 0.0;
  const auto observe = [&](long step, double t, const Matrix<Dim>& v) {
    on_step(t, model);
    const long n = step / k;
    const Vector<Dim> vcm = model.system.centre_of_mass_velocity(v);
    if (floor.contacts > contacts_seen) {
      if (contacts_seen == 0) {
        out.first_contact_time = t;
        before_first_contact = previous_t;
      }
      contacts_seen = floor.contacts;
      out.last_contact_time = t;
      before_last_contact = previous_t;
    }
    previous_t = t;
    if (t_series.size() < capacity) {
      const Vector<Dim> j = scenes::floor_impulse<Dim>(floor);
      t_series.push_back(t);
      v_series.push_back(vcm.dot(u));
      jt_series.push_back(j.dot(u));
      jn_series.push_back(j[1]);
    }
    const double a = edge_angle();
    angle += std::remainder(a - previous_angle, 2.0 * 3.14159265358979323846);
    previous_angle = a;
    out.angle_final = angle;
    out.angle_max = std::max(out.angle_max, std::abs(angle));
    const Energies e = model.energies(v);
    const double power = out.damped ? dissipation_rate(model.system, springs, v) : 0.0;
    if (step == 0) {
      out.initial = e;
      out.internal_initial = internal_kinetic_energy(model.system, v);
      out.translational_initial = translational_kinetic_energy(model.system, v);
      out.ledger.start(t, e.total(), 0.0, power);
    } else {
      out.ledger.record(t, e.total(), power);
    }
    out.max_energy_drift = std::max(out.max_energy_drift, std::abs(e.total() - out.initial.total()));
    state = scenes::slide_state(model, vcm, s.stop_speed, moving);
    drifted = s.stop_on_drift && !out.ledger.kept();
    const bool last = state != scenes::SlideState::sliding || drifted || step == rs.steps;
    if (last) {
      out.final = e;
      out.internal_final = internal_kinetic_energy(model.system, v);
      out.translational_final = translational_kinetic_energy(model.system, v);
    }
    if (csv && (n % s.sample_every == 0 || last)) {
      sample.t = t;
      sample.energies = e;
      sample.internal = last ? out.internal_final : internal_kinetic_energy(model.system, v);
      sample.x_cm = model.system.centre_of_mass();
      sample.v_cm = vcm;
      sample.v_slide = vcm.dot(u);
      sample.contacts = static_cast<double>(floor.contacts);
      sample.angle = angle;
      io::write_row(*csv, sample);
    }
    return state == scenes::SlideState::sliding && !drifted;
  };
  out.run = with_integrator(plan.integrator, [&](auto integrator) {
    set_tolerance(integrator, s.tolerance);
    const RunResult r = run_synchronized(model, integrator, rs, observe);
    if constexpr (is_adaptive_v<decltype(integrator)>) {
      out.adaptive = integrator.statistics();
    }
    return r;
  });
  if (out.run.status == RunStatus::interrupted) {
    out.end = "interrupted";
  } else if (state != scenes::SlideState::sliding) {
    out.end = scenes::slide_state_name(state);
  } else if (drifted) {
    out.end = "energy_drift";
  }
  out.contacts = floor.contacts;
  out.contact_fallbacks = floor.fallbacks;
  out.contact_rule = contact_rule_name(floor.rule);
  out.impulse = scenes::floor_impulse<Dim>(floor);
  const double t_fit = out.first_contact_time >= 0.0 ? before_first_contact + s.fit_skip : out.run.time + 1.0;
  out.phases = analysis::split_sliding_phases(t_series, v_series, t_fit, s.phases);
  // The decelerating phase ends at the creep, or just before the last contact: after it the
  // object flies off the floor's end with no force on it but gravity, which is no sliding.
  const double t_last = std::min(out.phases.t_break, out.last_contact_time >= 0.0 ? before_last_contact : out.run.time);
  out.friction = analysis::estimate_friction(t_series, v_series, jt_series, jn_series, d.g, t_fit, t_last, s.friction);
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
}

/// The slide's field table (springs/io/describe.hpp): the summary.json block of one slide.
template <class F, int Dim>
void describe(F& f, const SlideOutcome<Dim>& o) {
  f.answer("end", o.end, "", "how the slide ended: left_surface, stopped, t_end, energy_drift or interrupted");
  f.field("time_reached", o.run.time, "time", "simulated time at the end");
  f.field("first_contact_time", o.first_contact_time, "time", "time of the first reflection (-1: none)");
  f.field("last_contact_time", o.last_contact_time, "time", "time of the last reflection (-1: none)");
  f.field("direction_of_travel", o.travel, "1", "u, the unit direction of travel");
  f.group("stability", o.step, "the time step and the stability limit it was checked against");
  f.optional("adaptive", o.adaptive, "the adaptive integrator's steps (dopri5, tsit5 only)");
  f.group("phases", o.phases, "the decelerating phase the fit covers, and a slow creep after it");
  f.group("friction", o.friction,
          "the friction coefficient over the decelerating phase, from the centre-of-mass deceleration and from the "
          "floor's impulse");
  f.field("contacts", o.contacts, "1", "reflections off the floor");
  f.field("contact_rule", o.contact_rule, "", "how a contact with the floor was resolved (mirror, time-of-impact, split-step)");
  f.field("contact_fallbacks", o.contact_fallbacks, "1", "contacts the rule handed to a simpler one (past its cap)");
  f.field("rotation_final", o.angle_final, "rad", "pitch of the bottom edge at the end, unwrapped");
  f.field("rotation_max", o.angle_max, "rad", "largest |pitch| reached");
  f.answer("tumbled", o.tumbled(), "", "the object turned over (|pitch| above pi/2)");
  f.field("impulse", o.impulse, "mass length/time", "impulse the floor gave the object");
  f.group("energy", [&](auto& g) {
    const auto energies = [](const Energies& e, double internal, double translational) {
      return [&e, internal, translational](auto& h) {
        h.field("kinetic", e.kinetic, "energy", "kinetic energy");
        h.field("translational_kinetic", translational, "energy", "1/2 M V_cm^2, the sliding part of it");
        h.field("internal_kinetic", internal, "energy", "kinetic energy relative to the centre of mass");
        h.field("potential", e.potential, "energy", "potential energy in gravity");
        h.field("spring", e.spring, "energy", "spring energy");
        h.field("total", e.total(), "energy", "E_k + E_p + E_spring");
      };
    };
    g.group("initial", energies(o.initial, o.internal_initial, o.translational_initial), "at t = 0");
    g.group("final", energies(o.final, o.internal_final, o.translational_final), "at the end");
    g.field("max_total_drift", o.max_energy_drift, "energy", "largest |E_tot(t) - E_tot(0)| over the samples");
    g.field("max_total_drift_relative_to_initial_kinetic",
            o.max_energy_drift / (o.translational_initial > 0.0 ? o.translational_initial : 1.0), "1",
            "max_total_drift over the initial sliding kinetic energy");
    g.field("translational_kinetic_lost", o.translational_lost(), "energy", "sliding kinetic energy lost");
    g.answer("heat_gained", o.internal_gained(), "energy",
             "internal energy gained (kinetic relative to the centre of mass, plus spring): the heat of friction");
    g.field("dissipated", o.dissipated(), "energy", "total energy lost: by the damping, or the integrator's error when kd = 0");
    g.field("damped", o.damped, "", "the springs are damped (kd > 0)");
  }, "the energy bookkeeping of the slide");
  f.group("energy_ledger", o.ledger, "the energy books kept at every dt: did the run keep its energy");
  f.field("wall_seconds", o.wall_seconds, "s", "run time of the simulation and its analysis");
}

/// One part of an exercise that slides with settings of its own (exercise 4's parts a, b, c):
/// the outcome with the values the part ran with.
template <int Dim>
struct SlidePart {
  SlideOutcome<Dim> outcome;
  scenes::SlidingObjectDefinition definition;
  SlideSettings settings;
};

/// The part's field table: the slide's, then the part's settings.
template <class F, int Dim>
void describe(F& f, const SlidePart<Dim>& p) {
  describe(f, p.outcome);
  const auto& d = p.definition;
  f.group("settings", [&](auto& g) {
    g.field("rows", d.rows, "1", "Nr, particle rows");
    g.field("cols", d.cols, "1", "Nc, particle columns");
    g.field("mass", d.mass, "mass", "mass of each particle");
    g.field("L", d.spacing, "length", "spring rest length along an axis");
    g.field("ks", d.ks, "force/length", "spring constant");
    g.field("kd", d.kd, "force time/length", "spring damping constant");
    g.field("g", d.g, "length/time^2", "gravitational acceleration");
    g.field("circles", d.surface.count, "1", "circles of the surface");
    g.field("R", d.surface.radius, "length", "circle radius");
    g.field("seed", std::to_string(d.surface.seed), "", "seed of the surface");
    g.field("v0", d.v0, "length/time", "initial speed along the direction");
    g.field("vy0", d.vy0, "length/time", "initial vy");
    g.field("spin", d.spin, "1/time", "initial angular velocity");
    g.field("drop_height", d.drop_height, "length", "start height above the resting position");
    g.field("direction", d.direction, "deg", "slide direction");
    g.field("layout", std::string(floor_layout_name(d.surface.layout)), "", "what the surface noise jitters");
    g.field("dt", p.settings.step.dt, "time", "time step");
    g.field("t_end", p.settings.t_end, "time", "longest simulated time");
  }, "the values this part ran with (its own defaults, unless given)");
}

}  // namespace springs::experiments
