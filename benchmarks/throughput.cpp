// Throughput of the spring force kernel and of the full leap-frog step on 2D lattices from the
// ex3 size (8 x 4 = 32 particles, 94 springs) to 1000 x 1000 (10^6 particles, ~4 x 10^6 springs)
// and 3D lattices from the ex4 object (8 x 4 x 4) to 100 x 100 x 100 (~1.3 x 10^7 springs), on 1
// and 2 threads, double precision, kd > 0, gravity on, no collisions (then the ex3 and bonus 1
// objects on their floors, with contacts). Beside the library, in the
// same run, a plain loop of the same step (written below: one loop over the springs, one fused
// kick + drift + force-reset loop), and the machine's limits: the STREAM triad bandwidth and
// the cost of the square root and divide each spring needs.
//
// Usage: throughput [RESULTS.csv] [--max-side N] [--seconds S] [--lattice L [--run N]]
//   --max-side N  largest 2D lattice side (default 1000; the smoke test uses 32); 3D lattices
//                 up to a side of N / 10
//   --seconds S   measuring time per configuration (default 1.0), split into 7 repetitions;
//                 the table reports the best and the median repetition.
//   --lattice L   only the lattice named L (e.g. 8x4, 1000x1000, 22x22x22, ex3-slide, bonus1-slide)
//   --run N       with --lattice: no timing, only N library steps of that lattice on one thread
//                 (for whole-process CPU-time pairs against the peer, e.g. /usr/bin/time)
// Prints a table and writes one CSV row per (lattice, threads, kernel) to RESULTS.csv. Kernels:
// force (SpringForce::accumulate), step (LeapFrog::step, fused), plain (the loop below), auto:N
// (the step with SpringForce's own thread choice, N threads); for the sliding objects on their
// floors (ex3-slide, bonus1-slide; see measure_slide) step (fused) and passes (unfused).

#include "perturbed_lattice.hpp"

#include <springs/integrators/leapfrog.hpp>
#include <springs/scenes/sliding_object.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

using namespace springs;

namespace {

using Clock = std::chrono::steady_clock;

constexpr int repetitions = 7;

struct Timing {
  double best = 0.0;        ///< fastest repetition [ns per call]
  double median = 0.0;      ///< median repetition [ns per call]
  double cpu_best = 0.0;    ///< fastest repetition in process CPU time [ns per call]
};

/// Process CPU time [ns]: on a shared machine one thread's CPU time does not count the time
/// the scheduler gave to others, so single-thread comparisons hold up better than in wall time.
double cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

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
  double cpu_best = 1e300;
  for (int r = 0; r < repetitions; ++r) {
    const double c0 = cpu_ns();
    const auto t0 = Clock::now();
    for (long i = 0; i < batch; ++i) fn();
    ns.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / static_cast<double>(batch));
    cpu_best = std::min(cpu_best, (cpu_ns() - c0) / static_cast<double>(batch));
  }
  std::sort(ns.begin(), ns.end());
  return {ns.front(), ns[ns.size() / 2], cpu_best};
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

/// The arithmetic floor of Eq. (5) on one core: c = (ks L |r| - kd rdot.r)/|r|^2 - ks over
/// 256 lanes in L1 (packed, as the kernel does it), best of 5 [ns per spring]. One square root
/// and one divide per spring; the few multiplies and adds hide behind them.
double sqrt_divide_ns() {
  using Lane = Eigen::Array<double, 256, 1>;
  Lane length2 = Lane::LinSpaced(0.9, 1.1), rate = Lane::LinSpaced(-0.1, 0.1), c;
  double sink = 0.0;
  double best = 1e300;
  const int calls = 4000;
  for (int r = 0; r < 5; ++r) {
    const auto t0 = Clock::now();
    for (int k = 0; k < calls; ++k) {
      c = (100.0 * length2.sqrt() - 0.1 * rate) / length2 - 100.0;
      length2[k & 255] += 1e-300 * c[(k + 1) & 255];  // a dependency, so no call is skipped
    }
    best = std::min(best, std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / (256.0 * calls));
    sink += c.sum();
  }
  if (!std::isfinite(sink)) std::fprintf(stderr, "sqrt/divide: non-finite result\n");
  return best;
}

/// The plain loop of the same step, as one would write it for this one scene: springs in
/// coordinate form (a, b, L) with uniform ks and kd, state in flat arrays; per step one loop over
/// the springs (Eq. 5, f_a += f_ab, f_b -= f_ab onto f preloaded with gravity), then one loop
/// that kicks (Eq. 32), drifts (Eq. 33) and resets f to the gravity of the next step.
template <int Dim>
struct PlainStep {
  std::vector<Index> a, b;
  std::vector<double> rest, x, v, f, gravity, inverse_mass;
  double ks = 0.0, kd = 0.0, dt = 0.0;

  PlainStep(const benchmarks::GravityLatticeModel<Dim>& m, double step) : dt(step) {
    const SpringList& list = m.forces.template get<SpringForce>().springs;
    for (Index i = 0; i < list.particle_count(); ++i) {
      for (Index k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
        a.push_back(i);
        b.push_back(list.other[k]);
        rest.push_back(list.rest_length[k]);
        ks = list.ks[k];
        kd = list.kd[k];
      }
    }
    const auto& s = m.system;
    x.assign(s.x.data(), s.x.data() + s.x.size());
    v.assign(s.v.data(), s.v.data() + s.v.size());
    gravity.assign(s.f.size(), 0.0);
    for (Index i = 0; i < s.size(); ++i) gravity[i * Dim + 1] = -m.forces.template get<Gravity>().g * s.mass[i];
    f = gravity;
    inverse_mass.assign(s.inverse_mass.data(), s.inverse_mass.data() + s.size());
  }

  void step() {
    const auto springs = static_cast<Index>(a.size());
    for (Index k = 0; k < springs; ++k) {
      const Index i = a[k] * Dim, j = b[k] * Dim;
      double r[Dim], length2 = 0.0, rate = 0.0;
      for (int d = 0; d < Dim; ++d) {
        r[d] = x[i + d] - x[j + d];
        length2 += r[d] * r[d];
        rate += r[d] * (v[i + d] - v[j + d]);
      }
      const double length = std::sqrt(length2);
      const double c = -(ks * (length - rest[k]) + kd * rate / length) / length;
      for (int d = 0; d < Dim; ++d) {
        f[i + d] += c * r[d];
        f[j + d] -= c * r[d];
      }
    }
    const auto n = static_cast<Index>(inverse_mass.size());
    for (Index p = 0; p < n; ++p) {
      for (int d = 0; d < Dim; ++d) {
        v[p * Dim + d] += dt * inverse_mass[p] * f[p * Dim + d];
        x[p * Dim + d] += dt * v[p * Dim + d];
        f[p * Dim + d] = gravity[p * Dim + d];
      }
    }
  }
};

/// Bytes one call moves to and from memory at the least, for n particles in Dim dimensions
/// (the springs' few distinct parameters and hole lists stay in cache): the force reads x and v
/// and reads and writes f; the fused step reads x, v, f, 1/m and m, writes x, v and f.
double force_bytes(int dim, double n) { return 4.0 * 8.0 * dim * n; }
double step_bytes(int dim, double n) { return (6.0 * 8.0 * dim + 16.0) * n; }

struct Limits {
  double bandwidth[2];   ///< triad bytes/s on 1 and 2 threads
  double sqrt_divide;    ///< ns per spring on one core
};

std::string shape_name(const long* counts, int dim) {
  std::string s;
  for (int d = 0; d < dim; ++d) s += (d ? "x" : "") + std::to_string(counts[d]);
  return s;
}

/// Times the force, the library's step and (on one thread) the plain loop for one lattice; on
/// two threads also the step with the thread count SpringForce chooses by size ("auto:N", N the
/// threads it took).
template <int Dim>
void measure(const std::array<long, Dim>& counts, const Limits& limits, double seconds, std::ofstream& csv) {
  const std::string name = shape_name(counts.data(), Dim);
  for (int threads : {1, 2}) {
    auto model = benchmarks::perturbed_lattice<Dim>(counts, 0.1, 1.0);
    auto& spring_force = model.forces.template get<SpringForce>();
    spring_force.threads = threads;
    spring_force.springs_per_thread = 0;  // the requested count at every size: the cross-over is measured here
    const double n = static_cast<double>(model.system.size());
    const double s = static_cast<double>(spring_force.springs.size());
    const double dt = 1e-3;
    LeapFrog leapfrog;
    leapfrog.start(model, dt);
    Matrix<Dim> f = model.system.f;
    PlainStep<Dim> plain(model, dt);
    struct Case {
      const char* kernel;
      Timing timing;
      double bytes;
    };
    std::vector<Case> cases = {
        {"force", time_calls([&] { spring_force.accumulate(model.system, f); }, seconds), force_bytes(Dim, n)},
        {"step", time_calls([&] { leapfrog.step(model, dt); }, seconds), step_bytes(Dim, n)},
    };
    if (threads == 1) cases.push_back({"plain", time_calls([&] { plain.step(); }, seconds), step_bytes(Dim, n)});
    if (threads == 2) {  // the default choice: 2 threads only from 2 x springs_per_thread springs
      spring_force.springs_per_thread = SpringForce{}.springs_per_thread;
      cases.push_back({spring_force.active_threads() > 1 ? "auto:2" : "auto:1",
                       time_calls([&] { leapfrog.step(model, dt); }, seconds), step_bytes(Dim, n)});
    }
    const double plain_median = threads == 1 ? cases[2].timing.median : 0.0;
    const double plain_cpu = threads == 1 ? cases[2].timing.cpu_best : 0.0;
    for (const Case& c : cases) {
      const double memory_bound = limits.bandwidth[threads - 1] / c.bytes * s;
      const double compute_bound = threads / (limits.sqrt_divide * 1e-9);
      const double bound = std::min(memory_bound, compute_bound);
      const double best = s / (c.timing.best * 1e-9), median = s / (c.timing.median * 1e-9);
      std::printf("%-13s %9.0f %9.0f %3d %-6s %13.1f %13.1f %11.1f %11.1f %6.0f%%", name.c_str(), n, s, threads,
                  c.kernel, c.timing.best, c.timing.median, best * 1e-6, bound * 1e-6, 100.0 * best / bound);
      if (plain_median > 0.0) {
        std::printf(" %8.2f %13.1f %8.2f", plain_median / c.timing.median, c.timing.cpu_best,
                    plain_cpu / c.timing.cpu_best);
      }
      std::printf("\n");
      if (csv) {
        csv << Dim << ',' << name << ',' << n << ',' << s << ',' << threads << ',' << c.kernel << ',' << c.timing.best
            << ',' << c.timing.median << ',' << best << ',' << median << ',' << c.bytes << ','
            << limits.bandwidth[threads - 1] << ',' << memory_bound << ',' << compute_bound << ',' << plain_median
            << ',' << c.timing.cpu_best << ',' << plain_cpu << '\n';
      }
    }
  }
}

/// The sliding objects of exercise 3 (8 x 4 on 16 circles) and bonus 1 (8 x 4 x 4 on a 16 x 8
/// sphere floor), thrown at v0 = 7 along x and vy0 = -1 so that the floor is in contact from the
/// start: per call the state at t = 0 is restored and `slide_steps` leap-frog steps of dt = 2e-3
/// (exercise 3's) are taken, by LeapFrog::step ("step": fused with the per-particle contacts)
/// and by the separate passes kick, drift, colliders.apply, forces ("passes"; in the plain
/// columns). Both give the same bits (tests/integrators/test_fused_step.cpp); the time is per step.
constexpr int slide_steps = 500;

template <int Dim, class Floor>
void measure_slide(const char* name, double seconds, std::ofstream& csv) {
  scenes::SlidingObjectDefinition d;
  d.v0 = 7.0;
  d.vy0 = -1.0;
  d.kd = 0.1;
  if constexpr (Dim == 3) d.layers = 4;
  auto model = scenes::make_sliding_object<Dim, Floor>(d);
  const double dt = 2e-3;
  LeapFrog leapfrog;
  leapfrog.start(model, dt);
  auto& s = model.system;
  auto& floor = model.colliders.template get<Floor>();
  const Matrix<Dim> x0 = s.x, v0 = s.v, f0 = s.f;
  auto restore = [&] {
    s.x = x0;
    s.v = v0;
    s.f = f0;
    floor.reset_counters();
  };
  auto fused = [&] {
    restore();
    for (int n = 0; n < slide_steps; ++n) leapfrog.step(model, dt);
  };
  auto passes = [&] {
    restore();
    for (int n = 0; n < slide_steps; ++n) {
      s.v.noalias() += dt * (s.inverse_mass.asDiagonal() * s.f);
      s.x.noalias() += dt * s.v;
      model.colliders.apply(s, dt);
      model.compute_forces();
    }
  };
  fused();
  const long contacts = floor.contacts;
  const Timing step = time_calls(fused, seconds), plain = time_calls(passes, seconds);
  const double n = static_cast<double>(s.size());
  const double springs = static_cast<double>(model.forces.template get<SpringForce>().springs.size());
  for (const auto& [kernel, t] : {std::pair<const char*, Timing>{"step", step}, {"passes", plain}}) {
    const double best = t.best / slide_steps, median = t.median / slide_steps, cpu = t.cpu_best / slide_steps;
    std::printf("%-13s %9.0f %9.0f %3d %-6s %13.1f %13.1f %11.1f %11s %7s %8.2f %13.1f %8.2f\n", name, n, springs, 1,
                kernel, best, median, springs / best * 1e3, "-", "-", plain.median / t.median, cpu,
                plain.cpu_best / t.cpu_best);
    if (csv) {
      csv << Dim << ',' << name << ',' << n << ',' << springs << ",1," << kernel << ',' << best << ',' << median << ','
          << springs / best * 1e9 << ',' << springs / median * 1e9 << ",0,0,0,0," << plain.median / slide_steps << ','
          << cpu << ',' << plain.cpu_best / slide_steps << '\n';
    }
  }
  std::printf("%-13s (%ld contacts in the %d steps of each call)\n", name, contacts, slide_steps);
}

/// --run: `steps` library steps of one lattice on one thread, untimed; prints a checksum so the
/// work cannot be skipped.
template <int Dim>
int run_only(const std::array<long, Dim>& counts, long steps) {
  auto model = benchmarks::perturbed_lattice<Dim>(counts, 0.1, 1.0);
  const double dt = 1e-3;
  LeapFrog leapfrog;
  leapfrog.start(model, dt);
  for (long n = 0; n < steps; ++n) leapfrog.step(model, dt);
  std::printf("%s: %ld steps, checksum %.6f\n", shape_name(counts.data(), Dim).c_str(), steps, model.system.x.sum());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv_path;
  long max_side = 1000;
  double seconds = 1.0;
  std::string only;  // empty: every lattice
  long run_steps = 0;  // --run: steps without timing
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--max-side" && i + 1 < argc) {
      max_side = std::atol(argv[++i]);
    } else if (arg == "--seconds" && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (arg == "--lattice" && i + 1 < argc) {
      only = argv[++i];
    } else if (arg == "--run" && i + 1 < argc) {
      run_steps = std::atol(argv[++i]);
    } else if (!arg.empty() && arg[0] != '-') {
      csv_path = arg;
    } else {
      std::fprintf(stderr, "usage: throughput [RESULTS.csv] [--max-side N] [--seconds S] [--lattice L [--run N]]\n");
      return 2;
    }
  }

  if (run_steps > 0) {
    long counts[3] = {0, 0, 0};
    const int dims = std::sscanf(only.c_str(), "%ldx%ldx%ld", &counts[0], &counts[1], &counts[2]);
    if (dims == 2) return run_only<2>({counts[0], counts[1]}, run_steps);
    if (dims == 3) return run_only<3>({counts[0], counts[1], counts[2]}, run_steps);
    std::fprintf(stderr, "throughput: --run needs --lattice CxR or CxRxL, got '%s'\n", only.c_str());
    return 2;
  }

  // Arrays of 3 x 512 MiB, far beyond any cache this machine reports, unless the run is small.
  const std::size_t triad_n = max_side >= 1000 ? (std::size_t{1} << 26) : (std::size_t{1} << 22);
  Limits limits{{triad_bandwidth(triad_n, 1), triad_bandwidth(triad_n, 2)}, sqrt_divide_ns()};
  std::printf("STREAM triad (%zu doubles per array): %.1f GB/s on 1 thread, %.1f GB/s on 2 threads\n", triad_n,
              limits.bandwidth[0] * 1e-9, limits.bandwidth[1] * 1e-9);
  std::printf("square root + divide (packed, in L1): %.2f ns per spring per core\n", limits.sqrt_divide);
#if defined(SPRINGS_HAVE_AVX2_PACK)
  std::printf("spring kernel: %d springs per pack (AVX2 + FMA)\n", springs::detail::SpringPack::lanes);
#elif defined(SPRINGS_HAVE_SSE2_PACK)
  std::printf("spring kernel: %d springs per pack (SSE2)\n", springs::detail::SpringPack::lanes);
#else
  std::printf("spring kernel: %d springs per pack (portable)\n", springs::detail::SpringPack::lanes);
#endif
  std::printf("bound: the lower of the memory bound (bytes per call / triad) and the sqrt/divide bound;\n"
              "plain/x: the plain loop's median time over this row's (> 1: the library is faster);\n"
              "cpu: process CPU time per call, best repetition (one thread: robust against a busy machine)\n\n");

  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "dim,lattice,particles,springs,threads,kernel,ns_per_call_best,ns_per_call_median,"
           "spring_updates_per_s_best,spring_updates_per_s_median,bytes_per_call,triad_bytes_per_s,"
           "memory_bound_updates_per_s,sqrt_divide_bound_updates_per_s,plain_ns_per_step_median,cpu_ns_per_call_best,"
           "plain_cpu_ns_per_step_best\n";
  }
  std::printf("%-13s %9s %9s %3s %-6s %13s %13s %11s %11s %7s %8s %13s %8s\n", "lattice", "particles", "springs",
              "thr", "kernel", "ns/call best", "ns/call med", "Mupd/s best", "Mupd/s bnd", "of bnd", "plain/x",
              "cpu ns best", "cpu p/x");

  for (const auto& shape : {std::array<long, 2>{8, 4}, std::array<long, 2>{32, 32}, std::array<long, 2>{100, 100},
                            std::array<long, 2>{316, 316}, std::array<long, 2>{1000, 1000}}) {
    if (!only.empty() && only != shape_name(shape.data(), 2)) continue;
    if (shape[0] <= max_side) measure<2>(shape, limits, seconds, csv);
  }
  for (const auto& shape : {std::array<long, 3>{8, 4, 4}, std::array<long, 3>{22, 22, 22},
                            std::array<long, 3>{100, 100, 100}}) {
    if (!only.empty() && only != shape_name(shape.data(), 3)) continue;
    if (shape[0] == 8 || shape[0] * 10 <= max_side) measure<3>(shape, limits, seconds, csv);
  }
  if (only.empty() || only == "ex3-slide") measure_slide<2, CircleSurface>("ex3-slide", seconds, csv);
  if (only.empty() || only == "bonus1-slide") measure_slide<3, SphereFloor>("bonus1-slide", seconds, csv);
  return 0;
}
