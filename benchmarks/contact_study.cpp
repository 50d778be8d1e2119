// The contact rules (colliders/contact_rule.hpp) measured: the energy one contact changes against
// dt, and what the rules do over the exercises' long runs. Every figure of docs/contacts.md comes
// from this program.
//
// Studies (--study NAME, or all):
//   one-contact  one contact with a circle of radius 1, for dt = 4e-3 ... 2.5e-4 and each rule:
//                a free particle, a particle under gravity, and a spring pair (ks = 100, L = 1,
//                g = 1) of which one particle hits. Over 16 contact phases (starting heights
//                3 dt k/16 higher: the approach speed is 3) the largest |E(T) - E(0)| and the mean E(T) - E(0), with E
//                from the synchronised velocity, and the same for leap-frog's modified energy
//                E~ = E + dt^2 (v.K v / 12 - |F|^2 / 24 m) (K the springs' stiffness matrix),
//                which a contact-free leap-frog run keeps to O(dt^4): its change is the
//                contact's own. Then the order log2(err(dt) / err(dt/2)).
//   cause        the long run's scene under the mirror for t_end 2000: the energy change of the
//                steps with a contact against those without, and by the phase of the contact
//                within its step.
//   long         exercise 3's object over 5000 circles (v0 = 5, kd = 0, no stop, started at
//                x = 2500), t_end 20000 by default, seeds 1..N, each rule side by side: the energy
//                ledger (largest relative drift, final drift, first time past 2 %), contacts,
//                fallbacks, wall and CPU time; the cost ratio to the mirror run of the same seed.
//                The energy of seed 1 every 100 time units goes to contact_long_series.csv.
//   order        the long run's scene for t_end 1000 (--order-t-end) at dt = 0.002, 0.001, 5e-4:
//                the largest relative drift against dt and its order.
//   friction     exercise 3's friction sweep (v0 = 3, 5, 7 over 20 floors, seeds 1..20, the
//                app's defaults) under each rule: mean mu, its standard error, untrusted fits.
//   marble       bonus exercise 2 with kd = 0, drag = 0, e = 1 (and e = 0.7 for the loss books),
//                dt = the app's auto step: the mechanical energy's largest relative drift from the
//                ledger, impulses, fallbacks, wall time.
//
// Usage: contact_study [RESULTS.csv] [--study NAME] [--out DIR] [--seeds N] [--t-end T]
//                      [--order-t-end T] [--quick]
// --quick shortens every study (a smoke run). Writes DIR/contact_<study>.csv (default DIR: .),
// or RESULTS.csv for a single study's main table.

#include <springs/analysis/modified_energy.hpp>
#include <springs/colliders/contact_rule.hpp>
#include <springs/energy_ledger.hpp>
#include <springs/experiments/marble_drop.hpp>
#include <springs/experiments/slide_sweep.hpp>
#include <springs/integrators/leapfrog.hpp>
#include <springs/scenes/sliding_object.hpp>
#include <springs/simulation.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

using namespace springs;
using Clock = std::chrono::steady_clock;

namespace {

struct Options {
  std::string csv;  ///< where the one study's main CSV goes (default DIR/contact_<study>.csv)
  std::string study = "all";
  std::string out = ".";
  long seeds = 4;
  double t_end = 20000.0;
  double order_t_end = 1000.0;
  bool quick = false;
};

std::FILE* open_csv(const Options& o, const std::string& name, const char* header, bool main = true) {
  const std::string path = main && !o.csv.empty() ? o.csv : o.out + "/contact_" + name + ".csv";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "contact_study: cannot write %s\n", path.c_str());
    std::exit(1);
  }
  std::fprintf(f, "%s\n", header);
  return f;
}

double order_of(double coarse, double fine) {
  return coarse > 0.0 && fine > 0.0 ? std::log2(coarse / fine) : std::nan("");
}

// ---- one contact ---------------------------------------------------------------------------

using PairModel = Model<2, ForceSet<SpringForce, Gravity>, ColliderSet<CircleSurface>>;

/// Leap-frog's modified energy at the synchronised v (analysis/modified_energy.hpp).
double modified_energy(const PairModel& m, const Matrix2& v, double dt) {
  return analysis::leapfrog_modified_energy(m.system, m.forces.get<SpringForce>().springs, v, m.energies(v).total(), dt);
}

struct OneContact {
  double max_error = 0.0, mean_error = 0.0, max_modified = 0.0;
  long contacts = 0;  ///< over all phases
};

/// scene 0: free particle; 1: under gravity; 2: spring pair under gravity.
OneContact one_contact(int scene, ContactRule rule, double dt, int phases) {
  OneContact r;
  for (int k = 0; k < phases; ++k) {
    PairModel m;
    const Index n = scene == 2 ? 2 : 1;
    m.system.resize(n, 1.0);
    const double lift = 3.0 * dt * k / phases;  // the contact falls k/phases of a step later
    m.system.x.row(0) << 0.2, 1.3 + lift;
    m.system.v.row(0) << 0.5, -3.0;
    if (n == 2) {
      m.system.x.row(1) << 1.1, 1.7 + lift;
      m.system.v.row(1) << 0.5, -3.0;
    }
    std::vector<Spring> springs;
    if (n == 2) springs.push_back(Spring{0, 1, 1.0, 100.0, 0.0});
    m.forces.get<SpringForce>().springs = SpringList::build(n, springs);
    m.forces.get<Gravity>().g = scene == 0 ? 0.0 : 1.0;
    CircleSurface& c = m.colliders.get<CircleSurface>();
    c.centre_x = {0.0};
    c.centre_y = 0.0;
    c.radius = 1.0;
    c.rule = rule;
    m.compute_forces();
    const Matrix2 v0 = m.system.v;
    const double e0 = m.energies(v0).total(), me0 = modified_energy(m, v0, dt);
    LeapFrog lf;
    RunSettings rs;
    rs.dt = dt;
    rs.steps = std::lround(0.25 / dt);
    rs.sample_every = rs.steps;
    double e1 = 0.0, me1 = 0.0;
    run_synchronized(m, lf, rs, [&](long step, double, const Matrix2& v) {
      if (step == rs.steps) {
        e1 = m.energies(v).total();
        me1 = modified_energy(m, v, dt);
      }
      return true;
    });
    r.max_error = std::max(r.max_error, std::abs(e1 - e0));
    r.mean_error += (e1 - e0) / phases;
    r.max_modified = std::max(r.max_modified, std::abs(me1 - me0));
    r.contacts += c.contacts;
  }
  return r;
}

void study_one_contact(const Options& o) {
  std::FILE* f = open_csv(o, "one_contact",
                          "scene,rule,dt [time],phases,max |dE| [energy],mean dE [energy],max |dE~| [energy],"
                          "order |dE|,order |dE~|,contacts");
  const char* scenes[] = {"free", "gravity", "spring-pair"};
  const std::vector<double> dts = o.quick ? std::vector<double>{2e-3, 1e-3}
                                          : std::vector<double>{4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4};
  const int phases = o.quick ? 4 : 16;
  std::printf("one contact (E(T) - E(0) over %d phases; E~ leap-frog's modified energy)\n", phases);
  std::printf("%-12s %-15s %9s %11s %11s %11s %7s %7s\n", "scene", "rule", "dt", "max|dE|", "mean dE", "max|dE~|",
              "order", "order~");
  for (int scene = 0; scene < 3; ++scene) {
    for (ContactRule rule : contact_rules()) {
      OneContact previous;
      for (std::size_t k = 0; k < dts.size(); ++k) {
        const OneContact r = one_contact(scene, rule, dts[k], phases);
        const double order = k > 0 ? order_of(previous.max_error, r.max_error) : std::nan("");
        const double order_m = k > 0 ? order_of(previous.max_modified, r.max_modified) : std::nan("");
        std::printf("%-12s %-15s %9.2e %11.3e %11.3e %11.3e %7.2f %7.2f\n", scenes[scene], contact_rule_name(rule),
                    dts[k], r.max_error, r.mean_error, r.max_modified, order, order_m);
        std::fprintf(f, "%s,%s,%.6g,%d,%.6e,%.6e,%.6e,%.4f,%.4f,%ld\n", scenes[scene], contact_rule_name(rule), dts[k],
                     phases, r.max_error, r.mean_error, r.max_modified, order, order_m, r.contacts);
        previous = r;
      }
    }
  }
  std::fclose(f);
}

// ---- the long slide ------------------------------------------------------------------------

scenes::SlidingObjectDefinition long_slide(ContactRule rule, std::uint64_t seed) {
  scenes::SlidingObjectDefinition d;
  d.surface.count = 5000;
  d.surface.seed = seed;
  d.surface.contact = rule;
  d.v0 = 5.0;
  d.kd = 0.0;
  d.start_x = 2500.0;
  return d;
}

struct LongRun {
  double e0 = 0.0, max_drift = 0.0, final_drift = 0.0, crossing = 0.0;
  long contacts = 0, fallbacks = 0, steps = 0;
  double wall = 0.0, cpu = 0.0;
};

/// The slide for t_end at dt, E sampled every `every` steps into the ledger; `series(t, drift)`
/// is called at every sample.
template <class Series>
LongRun run_long(const scenes::SlidingObjectDefinition& d, double dt, double t_end, long every, Series&& series) {
  auto model = scenes::make_sliding_object(d);
  LeapFrog lf;
  RunSettings rs;
  rs.dt = dt;
  rs.steps = std::lround(t_end / dt);
  rs.sample_every = every;
  EnergyLedger ledger(0.02);
  const auto wall0 = Clock::now();
  const std::clock_t cpu0 = std::clock();
  run_synchronized(model, lf, rs, [&](long step, double t, const Matrix2& v) {
    const double e = model.energies(v).total();
    if (step == 0) {
      ledger.start(t, e);
    } else {
      ledger.record(t, e);
    }
    series(t, ledger.relative_residual());
    return true;
  });
  LongRun r;
  r.cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  r.wall = std::chrono::duration<double>(Clock::now() - wall0).count();
  const auto& floor = model.colliders.get<CircleSurface>();
  r.e0 = ledger.initial();
  r.max_drift = ledger.max_relative_residual();
  r.final_drift = ledger.relative_residual();
  r.crossing = ledger.first_crossing_time();
  r.contacts = floor.contacts;
  r.fallbacks = floor.fallbacks;
  r.steps = rs.steps;
  return r;
}

void study_long(const Options& o) {
  const double t_end = o.quick ? 20.0 : o.t_end;
  const long seeds = o.quick ? 1 : o.seeds;
  const double dt = 0.002;
  std::FILE* f = open_csv(o, "long",
                          "rule,seed,dt [time],t_end [time],E0 [energy],max |drift|/E0 [1],final drift/E0 [1],"
                          "first past 2 % [time],contacts,fallbacks,steps,wall [s],cpu [s],cpu/cpu_mirror [1]");
  std::FILE* series = open_csv(o, "long_series", "rule,t [time],drift/E0 [1]", false);
  std::printf("long slide: 5000 circles, v0 = 5, kd = 0, start x = 2500, t_end = %g, dt = %g\n", t_end, dt);
  std::printf("%-15s %4s %11s %11s %10s %9s %9s %8s %8s %7s\n", "rule", "seed", "max|drift|", "final", "past 2%",
              "contacts", "fallback", "wall s", "cpu s", "cost");
  for (long seed = 1; seed <= seeds; ++seed) {
    double cpu_mirror = 0.0;
    for (ContactRule rule : contact_rules()) {
      double next_series = 0.0;
      const LongRun r = run_long(long_slide(rule, static_cast<std::uint64_t>(seed)), dt, t_end, 500,
                                 [&](double t, double drift) {
                                   if (seed != 1 || t < next_series) return;
                                   std::fprintf(series, "%s,%.6g,%.6e\n", contact_rule_name(rule), t, drift);
                                   next_series += t_end / 200.0;
                                 });
      if (rule == ContactRule::mirror) cpu_mirror = r.cpu;
      const double cost = cpu_mirror > 0.0 ? r.cpu / cpu_mirror : std::nan("");
      std::printf("%-15s %4ld %11.3e %11.3e %10.4g %9ld %9ld %8.2f %8.2f %7.3f\n", contact_rule_name(rule), seed,
                  r.max_drift, r.final_drift, r.crossing, r.contacts, r.fallbacks, r.wall, r.cpu, cost);
      std::fprintf(f, "%s,%ld,%.6g,%.6g,%.9g,%.6e,%.6e,%.6g,%ld,%ld,%ld,%.4f,%.4f,%.4f\n", contact_rule_name(rule), seed,
                   dt, t_end, r.e0, r.max_drift, r.final_drift, r.crossing, r.contacts, r.fallbacks, r.steps, r.wall,
                   r.cpu, cost);
      std::fflush(f);
    }
  }
  std::fclose(series);
  std::fclose(f);
}

void study_order(const Options& o) {
  const double t_end = o.quick ? 10.0 : o.order_t_end;
  std::FILE* f = open_csv(o, "order", "rule,seed,dt [time],t_end [time],max |drift|/E0 [1],order,contacts,fallbacks");
  std::printf("drift against dt: the long slide for t_end = %g, seed 1\n", t_end);
  std::printf("%-15s %9s %11s %7s %9s %9s\n", "rule", "dt", "max|drift|", "order", "contacts", "fallback");
  for (ContactRule rule : contact_rules()) {
    double previous = 0.0;
    for (double dt : {2e-3, 1e-3, 5e-4}) {
      const LongRun r = run_long(long_slide(rule, 1), dt, t_end, std::lround(1.0 / dt), [](double, double) {});
      const double order = previous > 0.0 ? order_of(previous, r.max_drift) : std::nan("");
      std::printf("%-15s %9.2e %11.3e %7.2f %9ld %9ld\n", contact_rule_name(rule), dt, r.max_drift, order, r.contacts,
                  r.fallbacks);
      std::fprintf(f, "%s,1,%.6g,%.6g,%.6e,%.4f,%ld,%ld\n", contact_rule_name(rule), dt, t_end, r.max_drift, order,
                   r.contacts, r.fallbacks);
      previous = r.max_drift;
    }
  }
  std::fclose(f);
}

// ---- the cause ------------------------------------------------------------------------------

/// CircleSurface with a record of the contacts of the current step: for each particle the mirror
/// finds inside, the phase t_c / dt of its entry along the drift's line (pair_contact_time).
struct PhaseRecorder {
  CircleSurface floor;
  int found = 0;        ///< contacts this step
  double phase = 0.0;   ///< of the first
  double speed = 0.0;   ///< its normal approach speed [length/time]
  void apply(ParticleSystem<2>& s, double dt) {
    for (Index i = 0; i < s.size(); ++i) apply_particle(s, i, dt);
  }
  void apply_particle(ParticleSystem<2>& s, Index i, double dt) {
    if (s.x(i, 1) < floor.top() && !s.is_fixed(i)) {
      const Index k = floor.deepest_circle(s.x(i, 0), s.x(i, 1));
      if (k >= 0) {
        const Vector2 v = s.v.row(i);
        const Vector2 start = Vector2(s.x.row(i)) - dt * v;
        const Vector2 d = floor.offset(start, k);
        const double t = event_driven::pair_contact_time(d, v, floor.radius);
        if (found++ == 0) {
          phase = std::min(1.0, t / dt);
          speed = -v.dot((d + t * v).normalized());
        }
      }
    }
    floor.apply_particle(s, i, dt);
  }
};

/// Exercise 3's long slide under the mirror for t_end (2000): the energy change of every step,
/// summed over the steps with a contact and those without, and over contact steps binned by the
/// phase of the step's first contact: which part of the step the contact falls in decides the
/// sign of the O(dt) error (late: gain), and whether the phases are uniform decides the mean.
void study_cause(const Options& o) {
  const double t_end = o.quick ? 20.0 : 2000.0, dt = 0.002;
  auto built = scenes::make_sliding_object(long_slide(ContactRule::mirror, 1));
  Model<2, ForceSet<SpringForce, Gravity>, ColliderSet<PhaseRecorder>> m;
  m.system = built.system;
  m.forces = built.forces;
  m.colliders.get<PhaseRecorder>().floor = built.colliders.get<CircleSurface>();
  auto& rec = m.colliders.get<PhaseRecorder>();
  LeapFrog lf;
  lf.start(m, dt);
  Matrix2 v = m.system.v;
  auto energy = [&] {
    lf.synchronized_velocity(m.system, dt, v);
    return m.energies(v).total();
  };
  constexpr int bins = 10;
  double bin_sum[bins] = {}, bin_speed[bins] = {};
  long bin_count[bins] = {};
  double contact_sum = 0.0, free_sum = 0.0;
  long contact_steps = 0;
  double e = energy();
  const double e0 = e;
  const long steps = std::lround(t_end / dt);
  for (long n = 0; n < steps; ++n) {
    rec.found = 0;
    lf.step(m, dt);
    const double e1 = energy();
    if (rec.found > 0) {
      const int b = std::min(bins - 1, static_cast<int>(rec.phase * bins));
      bin_sum[b] += e1 - e;
      bin_speed[b] += rec.speed;
      ++bin_count[b];
      contact_sum += e1 - e;
      ++contact_steps;
    } else {
      free_sum += e1 - e;
    }
    e = e1;
  }
  std::FILE* f = open_csv(o, "cause", "phase from,phase to,contact steps,sum dE [energy],mean dE [energy],mean approach speed [length/time]");
  std::printf("cause: mirror, the long slide for t_end = %g (seed 1): E %g -> %g\n", t_end, e0, e);
  std::printf("  steps with a contact: %ld, their dE sum %.4g; steps without: dE sum %.4g\n", contact_steps,
              contact_sum, free_sum);
  std::printf("%8s %8s %9s %11s %11s %9s\n", "phase", "to", "steps", "sum dE", "mean dE", "speed");
  for (int b = 0; b < bins; ++b) {
    const double mean = bin_count[b] > 0 ? bin_sum[b] / bin_count[b] : 0.0;
    const double speed = bin_count[b] > 0 ? bin_speed[b] / bin_count[b] : 0.0;
    std::printf("%8.1f %8.1f %9ld %11.4g %11.3e %9.4f\n", b / double(bins), (b + 1) / double(bins), bin_count[b],
                bin_sum[b], mean, speed);
    std::fprintf(f, "%.2f,%.2f,%ld,%.6e,%.6e,%.6e\n", b / double(bins), (b + 1) / double(bins), bin_count[b],
                 bin_sum[b], mean, speed);
  }
  std::fclose(f);
}

// ---- friction ------------------------------------------------------------------------------

void study_friction(const Options& o) {
  std::FILE* f = open_csv(o, "friction", "rule,v0 [length/time],runs,mu mean [1],mu sd [1],mu mean error [1],untrusted");
  const long surfaces = o.quick ? 2 : 20;
  std::printf("friction sweep: v0 = 3, 5, 7 over %ld floors (the app's defaults)\n", surfaces);
  std::printf("%-15s %5s %5s %10s %10s %10s\n", "rule", "v0", "runs", "mu", "sd", "error");
  for (ContactRule rule : contact_rules()) {
    scenes::SlidingObjectDefinition base;
    base.surface.contact = rule;
    experiments::SlideSettings settings;
    const TimeStepPlan plan = experiments::plan_slide_time_step<2, CircleSurface>(base, settings);
    const auto r = experiments::run_slide_sweep<2, CircleSurface>(base, settings, plan, {3.0, 5.0, 7.0}, surfaces, 2);
    for (const auto& g : r.groups) {
      const analysis::Estimate mu = g.friction.headline();
      std::printf("%-15s %5.1f %5ld %10.5f %10.5f %10.5f\n", contact_rule_name(rule), g.v0, g.runs, mu.value,
                  g.friction.mu_sd, mu.error);
      std::fprintf(f, "%s,%.3g,%ld,%.6f,%.6f,%.6f,%ld\n", contact_rule_name(rule), g.v0, g.runs, mu.value,
                   g.friction.mu_sd, mu.error, r.untrusted);
    }
  }
  std::fclose(f);
}

// ---- the marble ----------------------------------------------------------------------------

void study_marble(const Options& o) {
  std::FILE* f = open_csv(o, "marble",
                          "rule,restitution,dt [time],t_end [time],E0 [energy],max |residual|/E0 [1],"
                          "contact loss [energy],impulses,fallbacks,wall [s],cpu/cpu_mirror [1]");
  std::printf("marble drop: kd = 0, drag = 0, the app's auto dt; ledger residual E + losses - E0\n");
  std::printf("%-15s %4s %10s %11s %10s %9s %9s %8s %7s\n", "rule", "e", "dt", "max|res|", "loss", "impulses",
              "fallback", "wall s", "cost");
  for (double e : {1.0, 0.7}) {
    double cpu_mirror = 0.0;
    for (ContactRule rule : contact_rules()) {
      scenes::NetDefinition d;
      d.kd = 0.0;
      d.drag = 0.0;
      d.restitution = e;
      d.contact = rule;
      experiments::MarbleDropSettings settings;
      settings.dt = experiments::tunnelling_time_step(d);
      settings.t_end = o.quick ? 0.5 : settings.t_end;
      auto scene = experiments::make_marble_drop(d, settings);
      LeapFrog lf;
      EnergyLedger ledger(2e-3);
      const auto& contact = scene.model.colliders.get<MarbleContact>();
      double lost = 0.0;
      const auto wall0 = Clock::now();
      const std::clock_t cpu0 = std::clock();
      const auto result = experiments::run_marble_drop(scene, lf, settings, [&](const experiments::MarbleSample& m,
                                                                               const ParticleSystem<3>&, const Matrix3&) {
        if (m.t == 0.0) {
          ledger.start(m.t, m.energies.total());
        } else {
          ledger.add_dissipated(contact.energy_lost - lost);
          ledger.record(m.t, m.energies.total());
        }
        lost = contact.energy_lost;
      });
      const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
      const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
      if (rule == ContactRule::mirror) cpu_mirror = cpu;
      std::printf("%-15s %4.1f %10.3e %11.3e %10.4g %9ld %9ld %8.2f %7.3f\n", contact_rule_name(rule), e, settings.dt,
                  ledger.max_relative_residual(), contact.energy_lost, result.impulses, contact.fallbacks, wall,
                  cpu / cpu_mirror);
      std::fprintf(f, "%s,%.3g,%.6g,%.6g,%.9g,%.6e,%.6e,%ld,%ld,%.4f,%.4f\n", contact_rule_name(rule), e, settings.dt,
                   settings.t_end, ledger.initial(), ledger.max_relative_residual(), contact.energy_lost, result.impulses,
                   contact.fallbacks, wall, cpu / cpu_mirror);
    }
  }
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&]() -> std::string {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "contact_study: option %s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++a];
    };
    if (arg == "--study") {
      o.study = value();
    } else if (arg == "--out") {
      o.out = value();
    } else if (arg == "--seeds") {
      o.seeds = std::max(1L, std::atol(value().c_str()));
    } else if (arg == "--t-end") {
      o.t_end = std::atof(value().c_str());
    } else if (arg == "--order-t-end") {
      o.order_t_end = std::atof(value().c_str());
    } else if (arg == "--quick") {
      o.quick = true;
    } else if (a == 1 && arg.size() > 4 && arg.compare(arg.size() - 4, 4, ".csv") == 0) {
      o.csv = arg;
    } else {
      std::fprintf(stderr,
                   "usage: contact_study [RESULTS.csv] [--study one-contact|cause|long|order|friction|marble|all] [--out DIR] "
                   "[--seeds N] [--t-end T] [--order-t-end T] [--quick]\n");
      return 2;
    }
  }
  const bool all = o.study == "all";
  if (all && !o.csv.empty()) {
    std::fprintf(stderr, "contact_study: RESULTS.csv needs a single --study\n");
    return 2;
  }
  bool known = all;
  if (all || o.study == "one-contact") study_one_contact(o), known = true;
  if (all || o.study == "cause") study_cause(o), known = true;
  if (all || o.study == "order") study_order(o), known = true;
  if (all || o.study == "marble") study_marble(o), known = true;
  if (all || o.study == "friction") study_friction(o), known = true;
  if (all || o.study == "long") study_long(o), known = true;
  if (!known) {
    std::fprintf(stderr, "contact_study: option --study: unknown study '%s' (allowed: one-contact, cause, long, "
                         "order, friction, marble, all)\n", o.study.c_str());
    return 2;
  }
  return 0;
}
