// The marble in the elastic net (bonus exercise 2) at size: a 101 x 101 net (3 m wide, so the
// spacing is 3 cm and the 25 cm marble spans some 17 x 17 particles) with the marble dropped
// from 1.5 m, 10 s of simulated time with leap-frog at the app's auto dt, no observers, no
// frames. Times each whole run and, inside it, the contact (a wrapper around MarbleContact that
// reads the clock around each call), so the share of the step spent in contact is measured in
// the same run. The contact looks only at the index box under the marble, not the whole net.
// Then the same drop as the app runs it (experiments::run_marble_drop: the ledgers observe every
// step), so the cost of the books is measured beside the bare steps. Wall and process CPU time
// both: on a shared machine the CPU time is the steadier figure.
//
// Usage: marble_net [RESULTS.csv] [--n N] [--t-end T] [--repeats R]
// Prints a table (best and median of the repeats) and writes one CSV row per repeat.

#include <springs/experiments/marble_drop.hpp>
#include <springs/stability.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

using namespace springs;
using Clock = std::chrono::steady_clock;

namespace {

/// MarbleContact with a stopwatch: the same contact, plus the time spent in it.
struct TimedContact {
  MarbleContact contact;
  double seconds = 0.0;
  long calls = 0;
  void apply(ParticleSystem<3>& s, double dt) {
    const auto t0 = Clock::now();
    contact.apply(s, dt);
    seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    ++calls;
  }
};

using TimedModel = Model<3, ForceSet<SpringForce, Gravity, LinearDrag>, ColliderSet<TimedContact>>;

}  // namespace

int main(int argc, char** argv) {
  std::string csv_path = "marble_net.csv";
  long n = 101;
  double t_end = 10.0;
  int repeats = 3;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--n" && a + 1 < argc) {
      n = std::atol(argv[++a]);
    } else if (arg == "--t-end" && a + 1 < argc) {
      t_end = std::atof(argv[++a]);
    } else if (arg == "--repeats" && a + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++a]));
    } else if (arg.rfind("--", 0) != 0) {
      csv_path = arg;
    } else {
      std::fprintf(stderr, "usage: marble_net [RESULTS.csv] [--n N] [--t-end T] [--repeats R]\n");
      return 2;
    }
  }
  // The default net scaled to n x n at the same 3 m size and 4.2 kg of free net.
  scenes::NetDefinition d;
  d.n = n;
  d.spacing = 3.0 / static_cast<double>(n - 1);
  d.particle_mass = 4.2 / static_cast<double>((n - 2) * (n - 2));
  experiments::MarbleDropSettings st;
  st.t_end = t_end;
  auto scene = experiments::make_marble_drop(d, st);
  const StabilityEstimate est = estimate_stability(scene.model.system, scene.net.springs);
  const double dt = std::min(0.5 * est.leapfrog_dt, experiments::tunnelling_time_step(d));
  const long steps = static_cast<long>(std::llround(t_end / dt));

  std::ofstream csv(csv_path);
  csv << "n,particles,springs,steps,dt,repeat,wall_s,cpu_s,us_per_step,cpu_us_per_step,contact_us_per_step,"
         "contact_share,impulses,ledger_wall_s,ledger_cpu_us_per_step,energy_residual_J,contact_discretisation_J\n";
  std::vector<double> per_step, cpu_per_step, share, ledger_per_step;
  const auto cpu_seconds = [] { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; };
  for (int r = 0; r < repeats; ++r) {
    TimedModel model;
    model.system = scene.model.system;
    model.forces = scene.model.forces;
    model.colliders = ColliderSet<TimedContact>(TimedContact{scene.model.colliders.get<MarbleContact>()});
    model.colliders.get<TimedContact>().contact.reserve_moves();
    LeapFrog integrator;
    RunSettings rs;
    rs.dt = dt;
    rs.steps = steps;
    rs.sample_every = steps;
    const auto t0 = Clock::now();
    const double c0 = cpu_seconds();
    const RunResult result = run(model, integrator, rs, [](long, double) { return true; });
    const double cpu = cpu_seconds() - c0;
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const TimedContact& tc = model.colliders.get<TimedContact>();
    const double us = 1e6 * wall / static_cast<double>(result.steps);
    const double cpu_us = 1e6 * cpu / static_cast<double>(result.steps);
    const double contact_us = 1e6 * tc.seconds / static_cast<double>(result.steps);
    per_step.push_back(us);
    cpu_per_step.push_back(cpu_us);
    share.push_back(tc.seconds / wall);

    // The same drop with the ledgers, as the app runs it (no CSV rows, no frames).
    auto ledger_scene = experiments::make_marble_drop(d, st);
    experiments::MarbleDropSettings ls = st;
    ls.dt = dt;
    ls.sample_interval = t_end;
    LeapFrog ledger_integrator;
    const auto l0 = Clock::now();
    const double lc0 = cpu_seconds();
    const auto ledger = experiments::run_marble_drop(ledger_scene, ledger_integrator, ls,
                                                     [](const auto&, const auto&, const auto&) {});
    const double ledger_cpu_us = 1e6 * (cpu_seconds() - lc0) / static_cast<double>(ledger.run.steps);
    const double ledger_wall = std::chrono::duration<double>(Clock::now() - l0).count();
    ledger_per_step.push_back(ledger_cpu_us);
    csv << n << ',' << model.system.size() << ',' << scene.net.springs.size() << ',' << result.steps << ',' << dt
        << ',' << r << ',' << wall << ',' << cpu << ',' << us << ',' << cpu_us << ',' << contact_us << ','
        << tc.seconds / wall << ',' << tc.contact.impulses << ',' << ledger_wall << ',' << ledger_cpu_us << ','
        << ledger.max_energy_residual << ',' << ledger.last.contact_discretisation << '\n';
  }
  auto best_median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return std::make_pair(v.front(), v[v.size() / 2]);
  };
  const auto [best, median] = best_median(per_step);
  const auto [share_best, share_median] = best_median(share);
  const auto [cpu_best, cpu_median] = best_median(cpu_per_step);
  const auto [ledger_best, ledger_median] = best_median(ledger_per_step);
  std::printf("net %ld x %ld (%ld particles, %ld springs), %ld steps of dt = %g (%g s), %d repeats\n", n, n,
              static_cast<long>(scene.model.system.size()), static_cast<long>(scene.net.springs.size()), steps, dt,
              t_end, repeats);
  std::printf("time per step: best %.1f us, median %.1f us of wall; best %.1f us, median %.1f us of CPU\n", best,
              median, cpu_best, cpu_median);
  std::printf("contact share: min %.3f %%, median %.3f %%\n", 100.0 * share_best, 100.0 * share_median);
  std::printf("with the ledgers (the app's run): best %.1f us, median %.1f us of CPU per step\n", ledger_best,
              ledger_median);
  csv.close();
  if (!csv) {
    std::fprintf(stderr, "marble_net: could not write %s\n", csv_path.c_str());
    return 1;
  }
  std::printf("wrote %s\n", csv_path.c_str());
  return 0;
}
