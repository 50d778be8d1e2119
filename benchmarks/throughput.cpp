// Throughput of the spring force kernel and of the full leap-frog step on 2D lattices, from the
// ex3 size (8 x 4 = 32 particles, 94 springs) to 1000 x 1000 (10^6 particles, ~4 x 10^6
// springs), on 1 and 2 threads, double precision, kd > 0, gravity on, no collisions; plus a
// STREAM triad measurement of the memory bandwidth and the bandwidth bound it sets.
//
// Usage: throughput [RESULTS.csv] [--max-side N] [--seconds S]
//   --max-side N  largest lattice side (default 1000; the smoke test uses 32)
//   --seconds S   measuring time per configuration (default 1.0), split into 7 repetitions;
//                 the table reports the best and the median repetition.
// Prints a table and writes one CSV row per (lattice, threads, kernel) to RESULTS.csv.

#include "perturbed_lattice.hpp"

#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/integrators/leapfrog.hpp>
#include <springs/model.hpp>
#include <springs/scenes/lattice.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

using namespace springs;

namespace {

using Clock = std::chrono::steady_clock;
using benchmarks::LatticeModel;

constexpr int repetitions = 7;

struct Timing {
  double best = 0.0;    ///< fastest repetition [ns per call]
  double median = 0.0;  ///< median repetition [ns per call]
};

/// Calls fn() in batches: calibrates a batch to last seconds/repetitions, then times
/// `repetitions` batches.
template <class Fn>
Timing time_calls(Fn&& fn, double seconds) {
  long batch = 1;
  for (;;) {
    const auto t0 = Clock::now();
    for (long i = 0; i < batch; ++i) fn();
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    if (elapsed > 0.2 * seconds / repetitions || batch > (1L << 40)) {
      batch = std::max(1L, static_cast<long>(batch * (seconds / repetitions) / elapsed));
      break;
    }
    batch *= 4;
  }
  std::vector<double> ns;
  for (int r = 0; r < repetitions; ++r) {
    const auto t0 = Clock::now();
    for (long i = 0; i < batch; ++i) fn();
    ns.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / static_cast<double>(batch));
  }
  std::sort(ns.begin(), ns.end());
  return {ns.front(), ns[ns.size() / 2]};
}

/// The ex3 lattice shape scaled up: cols x rows particles, kd = 0.1, g = 1, on `threads` threads.
LatticeModel make_model(long cols, long rows, int threads) {
  LatticeModel m = benchmarks::perturbed_lattice(cols, rows, 0.1, 1.0);
  m.forces.get<SpringForce>().threads = threads;
  return m;
}

/// STREAM triad a = b + s c over arrays of `n` doubles on `threads` threads: best of 5 [bytes/s],
/// counting 24 bytes per element (the STREAM convention: no write-allocate traffic).
double triad_bandwidth(std::size_t n, int threads) {
  std::vector<double> a(n), b(n, 1.0), c(n, 2.0);
  const double scalar = 3.0;
  auto part = [&](int t) {
    const std::size_t begin = n * t / threads, end = n * (t + 1) / threads;
    for (std::size_t i = begin; i < end; ++i) a[i] = b[i] + scalar * c[i];
  };
  auto triad = [&] {
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(part, t);
    part(0);
    for (auto& th : pool) th.join();
  };
  for (int t = 0; t < threads; ++t) part(t);  // first touch
  double best = 1e300;
  for (int r = 0; r < 5; ++r) {
    const auto t0 = Clock::now();
    triad();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  if (a[n / 2] != 7.0) std::fprintf(stderr, "triad: wrong result\n");
  return 24.0 * static_cast<double>(n) / best;
}

/// Bytes one call moves to and from memory at the least, for a lattice of n particles and s
/// springs. The lattice takes SpringForce's diagonal kernel with uniform parameters: it streams an
/// 8-byte empty-slot mask per spring, reads x and v and reads and writes f once, 16 bytes each in
/// 2D (its force window stays in cache). The step adds the leap-frog update (read f, 1/m, v, x;
/// write v, x) and zeroing f.
double force_bytes(double n, double s) { return 8.0 * s + 4.0 * 16.0 * n; }
double step_bytes(double n, double s) { return force_bytes(n, s) + (16.0 + 8.0 + 4.0 * 16.0 + 16.0) * n; }

}  // namespace

int main(int argc, char** argv) {
  std::string csv_path;
  long max_side = 1000;
  double seconds = 1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--max-side" && i + 1 < argc) {
      max_side = std::atol(argv[++i]);
    } else if (arg == "--seconds" && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (!arg.empty() && arg[0] != '-') {
      csv_path = arg;
    } else {
      std::fprintf(stderr, "usage: throughput [RESULTS.csv] [--max-side N] [--seconds S]\n");
      return 2;
    }
  }

  // Arrays of 3 x 512 MiB, far beyond any cache this machine reports, unless the run is small.
  const std::size_t triad_n = max_side >= 1000 ? (std::size_t{1} << 26) : (std::size_t{1} << 22);
  const double bandwidth[2] = {triad_bandwidth(triad_n, 1), triad_bandwidth(triad_n, 2)};
  std::printf("STREAM triad (%zu doubles per array): %.1f GB/s on 1 thread, %.1f GB/s on 2 threads\n\n", triad_n,
              bandwidth[0] * 1e-9, bandwidth[1] * 1e-9);

  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "cols,rows,particles,springs,threads,kernel,ns_per_call_best,ns_per_call_median,"
           "spring_updates_per_s_best,spring_updates_per_s_median,bytes_per_call,triad_bytes_per_s,"
           "bandwidth_bound_updates_per_s\n";
  }
  std::printf("%-11s %9s %9s %3s %-6s %14s %14s %12s %12s %12s\n", "lattice", "particles", "springs", "thr",
              "kernel", "ns/call best", "ns/call med", "M upd/s best", "M upd/s med", "M upd/s bound");

  const long shapes[][2] = {{8, 4}, {32, 32}, {100, 100}, {316, 316}, {1000, 1000}};
  for (const auto& shape : shapes) {
    if (shape[0] > max_side) continue;
    for (int threads : {1, 2}) {
      LatticeModel model = make_model(shape[0], shape[1], threads);
      const double n = static_cast<double>(model.system.size());
      const double s = static_cast<double>(model.forces.get<SpringForce>().springs.size());
      const double dt = 1e-3;
      LeapFrog leapfrog;
      leapfrog.start(model, dt);
      Matrix<2> f = model.system.f;
      const auto& spring_force = model.forces.get<SpringForce>();
      struct Case {
        const char* kernel;
        Timing timing;
        double bytes;
      };
      const Case cases[] = {
          {"force", time_calls([&] { spring_force.accumulate(model.system, f); }, seconds), force_bytes(n, s)},
          {"step", time_calls([&] { leapfrog.step(model, dt); }, seconds), step_bytes(n, s)},
      };
      for (const Case& c : cases) {
        const double bound = bandwidth[threads - 1] / c.bytes * s;
        const double best = s / (c.timing.best * 1e-9), median = s / (c.timing.median * 1e-9);
        std::printf("%4ldx%-6ld %9.0f %9.0f %3d %-6s %14.1f %14.1f %12.1f %12.1f %12.1f\n", shape[0], shape[1], n, s,
                    threads, c.kernel, c.timing.best, c.timing.median, best * 1e-6, median * 1e-6, bound * 1e-6);
        if (csv) {
          csv << shape[0] << ',' << shape[1] << ',' << n << ',' << s << ',' << threads << ',' << c.kernel << ','
              << c.timing.best << ',' << c.timing.median << ',' << best << ',' << median << ',' << c.bytes << ','
              << bandwidth[threads - 1] << ',' << bound << '\n';
        }
      }
    }
  }
  return 0;
}
