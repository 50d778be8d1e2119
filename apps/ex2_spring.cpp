/// ex2_spring: exercise 2 (section 3.2), two particles and one spring, parts a to d.
///   a) the motion;  b) energies, and the largest dt with < 1 % energy variation per oscillation;
///   c) damped: time for the amplitude to fall to 10 %, numeric for several dt and analytic;
///   d) rotating spring: angular momentum, length, angular velocity, equilibrium length.

#include "common/app.hpp"
#include "common/frames.hpp"
#include "common/tolerance.hpp"

#include <springs/analysis/oscillation.hpp>
#include <springs/analysis/rotating_spring.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/io/csv_writer.hpp>
#include <springs/scenes/two_body.hpp>
#include <springs/simulation.hpp>
#include <springs/stability.hpp>
#include <springs/time_step.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <cstdio>
#include <iostream>
#include <sstream>

using namespace springs;
using springs::io::CsvWriter;
using springs::app::Json;

namespace {

/// Everything ex2 can be told. Defaults are the exercise's values.
struct Ex2Definition {
  scenes::TwoBodyDefinition body;
  std::string part = "all";                 ///< a, b, c, d or all
  std::string integrator = "leapfrog";      ///< for the time series of every part
  double tol = 1e-6;                        ///< --tol of the adaptive integrators (dopri5, tsit5) [1]
  app::TimeStep dt{1e-3};                   ///< time step of the time series [time], or auto
  bool force = false;                       ///< run the time series even above the stability limit
  double t_end = 10.0;                      ///< length of each part's time series [time]
  long sample_every = 10;                   ///< CSV row every this many steps
  double damped_kd = 0.5;                   ///< kd of part c [force time/length]
  double rotation_speed = 5.0;              ///< speed of each mass in part d [length/time]
  double tolerance = 0.01;                  ///< part b: allowed energy variation per oscillation [1]
  long sweep_periods = 20;                  ///< part b: oscillations simulated per dt
  double fraction = 0.1;                    ///< part c: amplitude fraction to reach [1]
  std::string decay_dts = "0.001,0.002,0.005,0.01,0.02,0.05";  ///< part c: dt values [time]
  std::uint64_t seed = 1;                   ///< ex2 draws no random numbers; recorded for uniformity
  std::string out = "out/ex2_spring";
  app::FrameOptions frames;                 ///< --frames: one folder per part, frames_a ... frames_d
};

/// Part c's time steps, each in (0, 1).
const app::Range decay_dt_range{0.0, 1.0, true, true};
std::vector<double> decay_time_steps(const Ex2Definition& d) {
  return app::parse_number_list(d.decay_dts, "decay-dts", decay_dt_range);
}

/// Part c runs for t_end or 1.5 times the analytic decay time, whichever is longer [time].
double part_c_duration(const Ex2Definition& d) {
  return std::max(d.t_end, 1.5 * analysis::damped_spring_decay_time(d.body.mass, d.damped_kd, d.fraction));
}

/// Frames of one part's time series in OUT/frames_<part>, or none without --frames.
std::unique_ptr<app::FrameRecorder> part_frames(const Ex2Definition& d, const std::filesystem::path& out,
                                                const std::string& part) {
  if (!d.frames.enabled) return nullptr;
  app::CameraPlan2D plan;
  plan.margin = 0.4 * d.body.rest_length;
  return std::make_unique<app::FrameRecorder>(d.frames, out / ("frames_" + part), plan);
}

/// Runs the two-body system with `kind` (at --tol `tol` if adaptive) and calls sample(t, model, v_n) every `every` steps.
/// run() checks the energy (EnergyGuard): the system is closed, so runaway growth means the
/// integrator is unstable at this dt, and the run stops with SimulationError.
template <class Sample>
RunResult simulate(const scenes::TwoBodyDefinition& body, IntegratorKind kind, double tol, double dt, double t_end, long every,
                   Sample&& sample, app::FrameRecorder* frames = nullptr) {
  return with_integrator(kind, [&](auto integrator) {
    set_tolerance(integrator, tol);
    auto model = scenes::make_two_body(body);
    const auto est = estimate_stability(model.system, model.forces.get<SpringForce>().springs);
    RunSettings rs;
    rs.dt = dt;
    rs.steps = app::step_count(t_end, dt, "--t-end");
    rs.sample_every = every;
    rs.stability_limit = stable_time_step<decltype(integrator)>(est.omega_max, est.damping_rate);
    app::SceneView2D view;
    view.x = &model.system.x;
    view.springs = &model.forces.template get<SpringForce>().springs;
    view.particle_radius = 0.06 * body.rest_length;
    const RunResult r = run_synchronized(model, integrator, rs, [&](long, double t, const Matrix2& v) {
      sample(t, model, v);
      if (frames) frames->capture(t, view);
      return true;
    });
    if (r.status == RunStatus::interrupted) throw app::Interrupted{};
    return r;
  });
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double spring_length(const scenes::TwoBodyModel& m) { return (m.system.x.row(1) - m.system.x.row(0)).norm(); }

const std::vector<std::string> energy_columns = {"E_k [energy]", "E_p [energy]", "E_spring [energy]", "E_tot [energy]"};

// ---- part a: the motion ------------------------------------------------------------------------
Json part_a(const Ex2Definition& d, IntegratorKind kind, const std::filesystem::path& out) {
  CsvWriter csv((out / "a_motion.csv").string(),
                {"t [time]", "x1 [length]", "y1 [length]", "x2 [length]", "y2 [length]", "spring_length [length]"});
  std::vector<double> t, len;
  double x_cm_drift = 0.0;
  const double x_cm0 = 0.5 * d.body.separation;
  auto frames = part_frames(d, out, "a");
  const auto wall = std::chrono::steady_clock::now();
  simulate(d.body, kind, d.tol, d.dt.value, d.t_end, 1, [&](double time, const scenes::TwoBodyModel& m, const Matrix2&) {
    t.push_back(time);
    len.push_back(spring_length(m));
    x_cm_drift = std::max(x_cm_drift, std::abs(m.system.centre_of_mass()[0] - x_cm0));
    if ((t.size() - 1) % static_cast<std::size_t>(d.sample_every) == 0) {
      const auto& x = m.system.x;
      csv.row({time, x(0, 0), x(0, 1), x(1, 0), x(1, 1), len.back()});
    }
  }, frames.get());
  csv.close();
  const auto extrema = analysis::find_extrema(t, len);
  const double period = analysis::mean_period(extrema);
  const double analytic = scenes::two_body_period(d.body);
  Json j;
  if (frames) j["frames"] = frames->finish(seconds_since(wall));
  j["csv"] = "a_motion.csv";
  j["period_numeric"] = period;
  j["period_analytic"] = analytic;
  j["length_min"] = *std::min_element(len.begin(), len.end());
  j["length_max"] = *std::max_element(len.begin(), len.end());
  j["centre_of_mass_max_drift"] = x_cm_drift;
  std::ostringstream a;
  a << "The particles, released at rest with the spring stretched by " << d.body.separation - d.body.rest_length
    << ", oscillate symmetrically about their fixed centre of mass (x = " << x_cm0
    << ", drift " << x_cm_drift << "): the length swings between " << j["length_min"].get<double>() << " and "
    << j["length_max"].get<double>() << " with period " << period << " (analytic 2 pi / sqrt(2 ks/m) = " << analytic << ").";
  j["answer"] = a.str();
  std::cout << "(a) " << a.str() << "\n";
  return j;
}

// ---- part b: energies and the largest dt under the tolerance ----------------------------------
/// Largest relative energy variation per oscillation at dt, or +inf if the run blew up.
double energy_variation(const scenes::TwoBodyDefinition& body, IntegratorKind kind, double tol, double dt, long periods) {
  const double period = scenes::two_body_period(body);
  std::vector<double> t, e;
  try {
    simulate(body, kind, tol, dt, periods * period, 1, [&](double time, const scenes::TwoBodyModel& m, const Matrix2& v) {
      t.push_back(time);
      e.push_back(m.energies(v).total());
    });
  } catch (const SimulationError&) {
    return std::numeric_limits<double>::infinity();
  }
  const double var = analysis::max_variation_per_period(t, e, period);
  return std::isnan(var) ? std::numeric_limits<double>::infinity() : var;
}

Json dt_sweep(const Ex2Definition& d, IntegratorKind kind, const std::filesystem::path& out) {
  const std::string name = integrator_name(kind);
  const double omega = scenes::two_body_omega(d.body);
  CsvWriter csv((out / ("b_dt_sweep_" + name + ".csv")).string(),
                {"dt [time]", "omega_dt [1]", "energy_variation_per_oscillation [1]"});
  // A geometric grid from 1e-5 to 2.2/omega (just past the leap-frog limit 2/omega), then
  // bisection between the last dt that passed and the first that failed.
  double last_pass = 0.0, first_fail = 0.0;
  const int points = 36;
  const double lo = 1e-5, hi = 2.2 / omega;
  for (int i = 0; i < points; ++i) {
    const double dt = lo * std::pow(hi / lo, static_cast<double>(i) / (points - 1));
    const double var = energy_variation(d.body, kind, d.tol, dt, d.sweep_periods);
    csv.row({dt, omega * dt, var});
    if (var < d.tolerance) {
      last_pass = dt;
    } else if (first_fail == 0.0 && last_pass > 0.0) {
      first_fail = dt;
    }
  }
  Json j;
  j["csv"] = "b_dt_sweep_" + name + ".csv";
  csv.close();
  if (last_pass > 0.0 && first_fail > 0.0) {
    double a = last_pass, b = first_fail;
    for (int it = 0; it < 30 && (b - a) > 1e-4 * a; ++it) {
      const double mid = std::sqrt(a * b);
      (energy_variation(d.body, kind, d.tol, mid, d.sweep_periods) < d.tolerance ? a : b) = mid;
    }
    j["largest_dt"] = a;
    j["omega_dt"] = omega * a;
  } else {
    j["largest_dt"] = nullptr;
  }
  return j;
}

Json part_b(const Ex2Definition& d, IntegratorKind kind, const std::filesystem::path& out) {
  CsvWriter csv((out / "b_energy.csv").string(), [] {
    std::vector<std::string> c{"t [time]"};
    c.insert(c.end(), energy_columns.begin(), energy_columns.end());
    return c;
  }());
  const double period = scenes::two_body_period(d.body);
  std::vector<double> t, e;
  long n = 0;
  auto frames = part_frames(d, out, "b");
  const auto wall = std::chrono::steady_clock::now();
  simulate(d.body, kind, d.tol, d.dt.value, d.t_end, 1, [&](double time, const scenes::TwoBodyModel& m, const Matrix2& v) {
    const Energies en = m.energies(v);
    t.push_back(time);
    e.push_back(en.total());
    if (n++ % d.sample_every == 0) csv.row({time, en.kinetic, en.potential, en.spring, en.total()});
  }, frames.get());
  csv.close();
  auto model = scenes::make_two_body(d.body);
  const auto est = estimate_stability(model.system, model.forces.get<SpringForce>().springs);
  Json j;
  if (frames) j["frames"] = frames->finish(seconds_since(wall));
  j["csv"] = "b_energy.csv";
  j["energy_initial"] = e.front();
  j["energy_variation_per_oscillation"] = analysis::max_variation_per_period(t, e, period);
  j["leapfrog_stability_limit_dt"] = est.leapfrog_dt;
  j["tolerance"] = d.tolerance;
  Json sweep;
  sweep["leapfrog"] = dt_sweep(d, IntegratorKind::leapfrog, out);
  sweep["euler"] = dt_sweep(d, IntegratorKind::euler, out);
  j["largest_dt_under_tolerance"] = sweep;
  std::ostringstream a;
  const auto& lf = sweep["leapfrog"]["largest_dt"];
  const auto& eu = sweep["euler"]["largest_dt"];
  // What the energy did is said from the run, not assumed: a symplectic method keeps it in a
  // bounded band, any other may drift; the change over the run is printed for both.
  const bool symplectic = with_integrator(kind, [](auto i) { return decltype(i)::symplectic; });
  const double change = (e.back() - e.front()) / e.front();
  j["energy_change_over_run"] = change;
  a << "With " << integrator_name(kind) << " at dt = " << d.dt.value << " the total energy " << e.front()
    << " varies by " << j["energy_variation_per_oscillation"].get<double>() * 100 << " % per oscillation and changes by "
    << change * 100 << " % over the run"
    << (symplectic ? ": a symplectic method, its error stays bounded (no drift)"
                   : ": the method is not symplectic, so its energy error can grow with time")
    << ". The largest dt with less than "
    << d.tolerance * 100 << " % variation per oscillation is "
    << (lf.is_number() ? std::to_string(lf.get<double>()) : "not found") << " for leap-frog (omega dt = "
    << (lf.is_number() ? std::to_string(lf.get<double>() * scenes::two_body_omega(d.body)) : "-")
    << "; it blows up above dt = " << est.leapfrog_dt << " = 2/omega) and "
    << (eu.is_number() ? std::to_string(eu.get<double>()) : "not found")
    << " for explicit Euler, whose energy grows every step.";
  j["answer"] = a.str();
  std::cout << "(b) " << a.str() << "\n";
  return j;
}

// ---- part c: damping ---------------------------------------------------------------------------
Json part_c(const Ex2Definition& d, IntegratorKind kind, const std::filesystem::path& out) {
  scenes::TwoBodyDefinition body = d.body;
  body.kd = d.damped_kd;
  const double analytic = analysis::damped_spring_decay_time(body.mass, body.kd, d.fraction);
  const double t_end = part_c_duration(d);
  Json frames_json;
  {
    std::vector<std::string> c{"t [time]"};
    c.insert(c.end(), energy_columns.begin(), energy_columns.end());
    c.push_back("spring_length [length]");
    CsvWriter csv((out / "c_damped.csv").string(), c);
    auto frames = part_frames(d, out, "c");
    const auto wall = std::chrono::steady_clock::now();
    simulate(body, kind, d.tol, d.dt.value, t_end, d.sample_every, [&](double time, const scenes::TwoBodyModel& m, const Matrix2& v) {
      const Energies en = m.energies(v);
      csv.row({time, en.kinetic, en.potential, en.spring, en.total(), spring_length(m)});
    }, frames.get());
    csv.close();
    if (frames) frames_json = frames->finish(seconds_since(wall));
  }
  CsvWriter csv((out / "c_decay.csv").string(),
                {"dt [time]", "decay_time_numeric [time]", "decay_time_analytic [time]", "relative_error [1]",
                 "decay_rate_numeric [1/time]"});
  Json rows = Json::array();
  std::ostringstream per_dt;
  for (double dt : decay_time_steps(d)) {
    std::vector<double> t, r;
    simulate(body, kind, d.tol, dt, t_end, 1, [&](double time, const scenes::TwoBodyModel& m, const Matrix2&) {
      t.push_back(time);
      r.push_back(spring_length(m));
    });
    const auto m = analysis::measure_decay(t, r, body.rest_length, d.fraction);
    const double rel = (m.time_to_fraction - analytic) / analytic;
    csv.row({dt, m.time_to_fraction, analytic, rel, m.decay_rate});
    Json row;
    row["dt"] = dt;
    row["decay_time"] = m.time_to_fraction;
    row["relative_error"] = rel;
    row["decay_rate"] = m.decay_rate;
    rows.push_back(row);
    per_dt << (per_dt.tellp() > 0 ? ", " : "") << m.time_to_fraction << " (dt = " << dt << ")";
  }
  csv.close();
  Json j;
  if (d.frames.enabled) j["frames"] = frames_json;
  j["csv"] = "c_damped.csv";
  j["decay_csv"] = "c_decay.csv";
  j["kd"] = body.kd;
  j["fraction"] = d.fraction;
  j["decay_time_analytic"] = analytic;
  j["decay_rate_analytic"] = body.kd / body.mass;
  j["by_dt"] = rows;
  std::ostringstream a;
  a << "With kd = " << body.kd << " the amplitude |r| = ||x1 - x2| - L| falls to " << d.fraction * 100
    << " % of its start after t = " << per_dt.str() << ". Analytically r'' + 2(kd/m) r' + 2(ks/m) r = 0 gives "
    << "turning points decaying as exp(-(kd/m) t), so t = ln(" << 1.0 / d.fraction << ") m/kd = " << analytic
    << ". The times differ with dt: leap-frog takes the damping force from the velocity half a step back, an "
       "O(dt) error in the decay rate, so they converge to the analytic value as dt shrinks.";
  j["answer"] = a.str();
  std::cout << "(c) " << a.str() << "\n";
  return j;
}

// ---- part d: the rotating spring ---------------------------------------------------------------
Json part_d(const Ex2Definition& d, IntegratorKind kind, const std::filesystem::path& out) {
  scenes::TwoBodyDefinition body = d.body;
  body.speed = d.rotation_speed;
  std::vector<std::string> c{"t [time]", "angular_momentum [mass length^2/time]",
                             "angular_momentum_half_step [mass length^2/time]", "spring_length [length]",
                             "angular_velocity [1/time]"};
  c.insert(c.end(), energy_columns.begin(), energy_columns.end());
  CsvWriter csv((out / "d_rotation.csv").string(), c);
  std::vector<double> t, len;
  double j_min = std::numeric_limits<double>::infinity(), j_max = -j_min, j0 = 0.0, e0 = 0.0;
  double w_min = j_min, w_max = -j_min;
  long n = 0;
  auto frames = part_frames(d, out, "d");
  const auto wall = std::chrono::steady_clock::now();
  simulate(body, kind, d.tol, d.dt.value, d.t_end, 1, [&](double time, const scenes::TwoBodyModel& m, const Matrix2& v) {
    const Vector2 r = m.system.x.row(1) - m.system.x.row(0);
    const Vector2 rdot = v.row(1) - v.row(0);
    const double omega = (r[0] * rdot[1] - r[1] * rdot[0]) / r.squaredNorm();  // (r x rdot)/|r|^2
    const double jn = m.system.angular_momentum(v);
    if (n == 0) {
      j0 = jn;
      e0 = m.energies(v).total();
    }
    j_min = std::min(j_min, jn);
    j_max = std::max(j_max, jn);
    w_min = std::min(w_min, omega);
    w_max = std::max(w_max, omega);
    t.push_back(time);
    len.push_back(r.norm());
    if (n++ % d.sample_every == 0) {
      const Energies en = m.energies(v);
      csv.row({time, jn, m.system.angular_momentum(), r.norm(), omega, en.kinetic, en.potential, en.spring, en.total()});
    }
  }, frames.get());
  csv.close();
  analysis::RotatingSpring rot{body.mass, body.ks, body.rest_length, j0};
  const double l_eq = rot.equilibrium_length();
  // The centre of mass is at rest, so all of E0 is in the relative motion: U(l) = E0 at the turning points.
  const auto [l_lo, l_hi] = rot.turning_points(e0);
  // Numerically, l'' = 0 exactly where U'(l) = 0: interpolate l where the second difference of
  // the sampled length changes sign.
  double sum = 0.0;
  int crossings = 0;
  for (std::size_t i = 2; i + 1 < len.size(); ++i) {
    const double a0 = len[i] - 2 * len[i - 1] + len[i - 2];
    const double a1 = len[i + 1] - 2 * len[i] + len[i - 1];
    if ((a0 < 0) != (a1 < 0)) {
      const double w = a0 / (a0 - a1);
      sum += len[i - 1] + w * (len[i] - len[i - 1]);
      ++crossings;
    }
  }
  const double l_eq_numeric = crossings > 0 ? sum / crossings : std::numeric_limits<double>::quiet_NaN();
  const auto extrema = analysis::find_extrema(t, len);
  double num_lo = std::numeric_limits<double>::infinity(), num_hi = -num_lo;
  for (const auto& e : extrema) {
    num_lo = std::min(num_lo, e.value);
    num_hi = std::max(num_hi, e.value);
  }
  num_lo = std::min(num_lo, len.front());
  double mean_length = 0.0;
  for (double l : len) mean_length += l;
  mean_length /= static_cast<double>(len.size());
  Json j;
  if (frames) j["frames"] = frames->finish(seconds_since(wall));
  j["csv"] = "d_rotation.csv";
  j["angular_momentum_initial"] = j0;
  j["angular_momentum_relative_variation"] = (j_max - j_min) / std::abs(j0);
  j["angular_velocity_min"] = w_min;
  j["angular_velocity_max"] = w_max;
  j["equilibrium_length_numeric"] = l_eq_numeric;
  j["equilibrium_length_analytic"] = l_eq;
  j["equilibrium_angular_velocity"] = rot.angular_velocity(l_eq);
  j["turning_points_numeric"] = std::vector<double>{num_lo, num_hi};
  j["turning_points_analytic"] = std::vector<double>{l_lo, l_hi};
  j["mean_length"] = mean_length;
  std::ostringstream a;
  a << "The spring rotates about the centre of mass with angular momentum J = " << j0 << " (relative variation "
    << j["angular_momentum_relative_variation"].get<double>() << " with synchronised velocities; exactly conserved in the "
    << "half-step form). Its length oscillates between " << num_lo << " and " << num_hi << " (analytic turning points "
    << l_lo << " and " << l_hi << ") while the angular velocity swings between " << w_min << " and " << w_max
    << ". The equilibrium length, where the length's acceleration vanishes, is " << l_eq_numeric
    << " (analytic " << l_eq << ", from J^2/(mu l^3) = ks (l - L) with mu = m/2). It is longer than L = "
    << body.rest_length << " because the rotating masses need a centripetal force, m omega^2 l/2, which only a "
    << "stretched spring provides.";
  j["answer"] = a.str();
  std::cout << "(d) " << a.str() << "\n";
  return j;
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
    p.add("damped-kd", d.damped_kd, "damping constant in part c", "force time/length", app::Range::positive());
    p.add("L", d.body.rest_length, "spring rest length", "length", app::Range::positive());
    p.add("separation", d.body.separation, "initial distance between the particles (x1 = 0)", "length",
          app::Range::positive());
    p.add("speed", d.body.speed, "initial speed perpendicular to the spring in parts a-c", "length/time",
          app::Range::non_negative());
    p.add("rotation-speed", d.rotation_speed, "initial speed of each mass in part d (opposite directions)",
          "length/time", app::Range::non_negative());
    p.add_time_step("dt", d.dt, "time step of the time series (part b's sweep and part c's --decay-dts are not "
                    "limited)", "time", app::Range::positive(1.0));
    p.add_flag("force", d.force, "run the time series even with --dt above the integrator's stability limit");
    p.add("t-end", d.t_end, "simulated time of each part", "time", app::Range::positive(1e6));
    p.add("sample-every", d.sample_every, "write a CSV row every this many steps", "steps", app::Range::closed(1, 1e9));
    p.add("integrator", d.integrator, "integrator for the time series", integrator_names());
    app::add_tolerance_option(p, d.tol);
    p.add("tolerance", d.tolerance, "part b: allowed relative energy variation per oscillation", "1",
          app::Range::positive(1.0));
    p.add("sweep-periods", d.sweep_periods, "part b: oscillations simulated per dt of the sweep", "periods",
          app::Range::closed(2, 1e4));
    p.add("fraction", d.fraction, "part c: amplitude fraction whose time is measured", "1", {0.0, 1.0, true, true});
    p.add_text("decay-dts", d.decay_dts, "part c: comma-separated time steps to measure the decay time with [time]",
               [](const std::string& text) { app::number_list(text, decay_dt_range); });
    p.add_seed(d.seed);
    p.add_text("out", d.out, "output folder");
    app::add_frame_options(p, d.frames);
    if (!p.parse(argc, argv)) return app::exit_ok;
    app::validate_frame_options(d.frames);
    const IntegratorKind kind = parse_integrator(d.integrator);
    // The stiffest mode over the parts that run (part c has its own damping); --dt is checked
    // against the lowest limit among them.
    const bool all = d.part == "all";
    StabilityEstimate est;
    double lowest = std::numeric_limits<double>::infinity();
    for (const std::string part : {"a", "b", "c", "d"}) {
      if (!all && d.part != part) continue;
      scenes::TwoBodyDefinition body = d.body;
      if (part == "c") body.kd = d.damped_kd;
      const auto model = scenes::make_two_body(body);
      app::check_finite_start(model, "part " + std::string(part));
      const auto e = estimate_stability(model.system, model.forces.get<SpringForce>().springs);
      if (!(e.omega_max > 0.0)) {  // a spring always has a mode: the estimate overflowed
        throw app::UsageError("part " + std::string(part) + ": the stability estimate overflows (ks/m = " +
                              io::format_number(body.ks / body.mass) + "): the parameters are too extreme to simulate");
      }
      const double limit = stable_time_step(kind, e);
      if (limit < lowest || lowest == std::numeric_limits<double>::infinity()) {
        lowest = limit;
        est = e;
      }
    }
    TimeStepRequest request;  // --dt (or auto), no substeps, --force
    request.dt = d.dt.value;
    request.automatic = d.dt.automatic;
    request.force = d.force;
    request.fallback = 1e-3;
    const auto step = plan_time_step(kind, est, request);
    d.dt.value = step.dt;  // summary.json: the dt used
    std::cout << time_step_report(step) << "\n";
    // Too few steps, or so many they overflow, are refused before any output: every time series
    // at --dt, and part c's decay runs at each of --decay-dts.
    for (const std::string part : {"a", "b", "c", "d"}) {
      if (d.part == "all" || d.part == part) app::step_count(part == std::string("c") ? part_c_duration(d) : d.t_end,
                                                             d.dt.value, "--t-end");
    }
    if (d.part == "all" || d.part == "c") {
      for (double dt : decay_time_steps(d)) app::step_count(part_c_duration(d), dt, "part c's duration with --decay-dts");
    }

    const auto out = app::make_output_dir(d.out);
    Json summary = app::summary_head("ex2_spring", p);
    summary["stability"] = app::time_step_json(step);
    summary["note"] = "ex2 draws no random numbers; the seed is recorded for uniformity";
    Json& results = summary["results"];
    try {
      if (all || d.part == "a") results["a"] = part_a(d, kind, out);
      if (all || d.part == "b") results["b"] = part_b(d, kind, out);
      if (all || d.part == "c") results["c"] = part_c(d, kind, out);
      if (all || d.part == "d") results["d"] = part_d(d, kind, out);
      summary["status"] = "completed";
    } catch (const SimulationError& e) {
      app::record_failure(summary, e);
      app::save_summary(out, summary);
      throw;
    } catch (const app::Interrupted&) {
      summary["status"] = "interrupted";
      app::save_summary(out, summary);
      throw;
    }
    app::save_summary(out, summary);
    std::cout << "wrote " << (out / "summary.json").string() << "\n";
    return app::exit_ok;
  });
}
