// Speed of the event-driven hard-sphere driver (bonus exercise 3): collisions per second and
// time per event against N = 10^2 ... 10^6 at packing fractions 0.001 (the exercise's air is
// 0.0067), 0.1 and 0.3, single thread, and the driver's memory per particle.
//
// Usage: gas_events [RESULTS.csv] [--max-particles N] [--events E]
//   --max-particles N  largest N (default 1000000; the smoke test uses 1000)
//   --events E         events timed per configuration after a warm-up of N events
//                      (default 2000000), in 5 repetitions; the table gives the best and the median.
// Units: a box of side 1, k T = m = 1 (unit thermal speed); the cost does not depend on units.

#include <springs/event_driven/hard_sphere_gas.hpp>
#include <springs/experiments/gas.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

using namespace springs;
using namespace springs::event_driven;

namespace {

using Clock = std::chrono::steady_clock;
constexpr int repetitions = 5;

/// N unit-mass spheres in the unit cube at packing fraction eta of the centre box (k T = 1).
HardSphereGas<3> make_gas(long n, double eta) {
  experiments::GasDefinition g;
  g.particles = n;
  g.mass = 1.0;
  g.temperature = 1.0 / experiments::boltzmann;
  g.radius = 0.0;
  for (int k = 0; k < 100; ++k) {  // n v(r) = eta (1 - 2r)^3, a contracting fixed point
    g.radius = std::cbrt(eta * std::pow(1.0 - 2.0 * g.radius, 3) / (static_cast<double>(n) * experiments::sphere_volume<3>(1.0)));
  }
  return HardSphereGas<3>(experiments::initial_state<3>(g, 1.0 - 2.0 * g.radius), g.radius, Box<3>::cube(1.0));
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv_path = "gas_events.csv";
  long max_particles = 1000000;
  long events = 2000000;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--max-particles" && k + 1 < argc) {
      max_particles = std::atol(argv[++k]);
    } else if (a == "--events" && k + 1 < argc) {
      events = std::atol(argv[++k]);
    } else if (a.rfind("--", 0) != 0) {
      csv_path = a;
    } else {
      std::fprintf(stderr, "gas_events: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::ofstream csv(csv_path);
  csv << "particles,packing_fraction,events,collisions,pair_share,wall_share,cell_share,stale_share,"
         "ns_per_event_best,ns_per_event_median,collisions_per_second_best,bytes_per_particle,setup_seconds\n";
  std::printf("%9s %6s %12s %14s %14s %10s %8s\n", "N", "eta", "ns/event", "(median)", "collisions/s", "bytes/part", "setup s");
  for (long n = 100; n <= max_particles; n *= 10) {
    for (const double eta : {0.001, 0.1, 0.3}) {
      const auto t0 = Clock::now();
      auto gas = make_gas(n, eta);
      const double setup = std::chrono::duration<double>(Clock::now() - t0).count();
      for (long k = 0; k < n; ++k) gas.process_next();  // warm-up: leave the lattice behind
      std::vector<double> ns;
      const auto before = gas.tally();
      const long per_rep = std::max(1L, events / repetitions);
      for (int rep = 0; rep < repetitions; ++rep) {
        const auto s = Clock::now();
        for (long k = 0; k < per_rep; ++k) gas.process_next();
        ns.push_back(1e9 * std::chrono::duration<double>(Clock::now() - s).count() / static_cast<double>(per_rep));
      }
      const auto& after = gas.tally();
      const double total = static_cast<double>(after.events() - before.events());
      const double pairs = static_cast<double>(after.pair_collisions - before.pair_collisions);
      const double walls = static_cast<double>(after.wall_collisions - before.wall_collisions);
      const double cells = static_cast<double>(after.cell_crossings - before.cell_crossings);
      const double stale = static_cast<double>(after.stale_events - before.stale_events);
      std::vector<double> sorted = ns;
      std::sort(sorted.begin(), sorted.end());
      const double best = sorted.front(), median = sorted[sorted.size() / 2];
      // Collisions (pair + wall) per second at the best repetition's cost per event.
      const double collisions_per_s = (pairs + walls) / total * 1e9 / best;
      const double bytes = static_cast<double>(gas.memory_bytes()) / static_cast<double>(n);
      std::printf("%9ld %6.3f %12.1f %14.1f %14.3g %10.0f %8.2f\n", n, eta, best, median, collisions_per_s, bytes, setup);
      csv << n << "," << eta << "," << total << "," << pairs + walls << "," << pairs / total << "," << walls / total << ","
          << cells / total << "," << stale / total << "," << best << "," << median << "," << collisions_per_s << ","
          << bytes << "," << setup << "\n";
    }
  }
  return 0;
}
