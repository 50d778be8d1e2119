// Speed of the event-driven hard-sphere driver (bonus exercise 3): collisions per second and
// time per event against N = 10^2 ... 10^6 at packing fractions 0.001 (the exercise's air is
// 0.0067), 0.1 and 0.3, single thread, and the driver's memory per particle.
//
// Second, the same gas time-stepped for comparison: drift, reflect at the walls and resolve
// overlapping approaching pairs found with a cell list, every step. Its pressure is biased by
// O(dt) (spheres are caught inside walls and each other); the table gives, for N = 1000 at the
// air's packing fraction, the pressure against dt and the CPU time next to the exact method's
// over the same simulated time, and the dt (and time) a pressure bias of 1e-3 needs (COMPARISON.csv).
//
// Usage: gas_events [RESULTS.csv] [--min-particles N] [--max-particles N] [--events E] [--compare COMPARISON.csv]
//   --min-particles N  smallest N (default 100), the reference of the cost ratios
//   --max-particles N  largest N (default 1000000; the smoke test uses 1000)
//   --events E         events timed per configuration after a warm-up of N events
//                      (default 2000000), in 5 repetitions; the table gives the best and the median.
// Columns: cost per event (CPU time), events and collisions (pair + wall) per second, the share of
// collisions and of cell crossings among the events, candidate pairs tested per event, the cost per
// event over that at the smallest N next to ln N / ln N_min (growth no faster than log N keeps the
// first at or below the second), and the driver's memory per particle.
// What limits it, measured beside it:
// - "latency": the machine's dependent-load latency over a buffer as large as the driver's memory
//   (a pointer chase through its 64-byte lines in random order), and "ns/lat", the cost per event
//   in units of it: the number of cache misses an event would take if they came one after another.
// - "cross/pc": cell crossings per pair collision, measured, and "3 l/w" its kinetic-theory value:
//   two free paths of mean length l (Enskog: l = 1 / (sqrt 2 pi n sigma^2 g(sigma)), g the
//   Carnahan-Starling contact value) end in each pair collision, and a path of length s crosses
//   s sum_d |v_d| / (|v| w) = 1.5 s / w cells of width w on average. It is what bounds a dilute gas:
//   with C events per collision at a cost c per event, collisions/s <= 1 / (C c), however fast
//   a single event is.
// - Below the table, per packing: the collisions per second the smallest N's cost per event
//   (state in the caches, no misses to wait for) would give at the mix of events of N = 10^5 (the
//   target's N; the largest N when that is smaller).
// Units: a box of side 1, k T = m = 1 (unit thermal speed); the cost does not depend on units.

#include <springs/event_driven/hard_sphere_gas.hpp>
#include <springs/analysis/hard_spheres.hpp>
#include <springs/analysis/statistics.hpp>
#include <springs/scenes/gas_box.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <random>
#include <string>
#include <vector>

using namespace springs;
using namespace springs::event_driven;

namespace {

/// CPU time of this process [s]: on a machine shared with other jobs, wall time counts their
/// share of the cores too; CPU time counts only this benchmark's (caches are still shared).
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
constexpr int repetitions = 5;
constexpr std::array<double, 3> packings{0.001, 0.1, 0.3};

/// Dependent-load latency [ns] over a buffer of `bytes`: each load's address is the value the
/// previous one read, through every 64-byte line once in a random cyclic order, so no load can
/// start before the last has finished and the prefetchers cannot guess the next line.
double dependent_load_ns(std::size_t bytes) {
  const std::size_t lines = std::max<std::size_t>(bytes / 64, 2), stride = 8;  // 8 x 8 bytes a line
  std::vector<std::uint64_t> buffer(lines * stride);
  std::vector<std::uint64_t> order(lines);
  for (std::size_t k = 0; k < lines; ++k) order[k] = k;
  std::mt19937_64 rng(1);
  std::shuffle(order.begin(), order.end(), rng);
  for (std::size_t k = 0; k < lines; ++k) buffer[order[k] * stride] = order[(k + 1) % lines] * stride;
  std::uint64_t at = order[0] * stride;
  for (std::size_t k = 0; k < lines; ++k) at = buffer[at];  // one pass to settle the caches
  const long steps = 2000000;
  const auto t0 = cpu_seconds();
  for (long k = 0; k < steps; ++k) at = buffer[at];
  const double ns = 1e9 * (cpu_seconds() - t0) / static_cast<double>(steps);
  if (at == 1) std::printf(" ");  // keeps the chase from being optimised away (never true)
  return ns;
}

/// Mean free path of hard spheres at number density n and diameter sigma (Enskog, with the
/// Carnahan-Starling contact value g = (1 - eta/2) / (1 - eta)^3 at packing eta).
double mean_free_path(double n, double sigma, double eta) {
  const double g = (1.0 - 0.5 * eta) / std::pow(1.0 - eta, 3);
  return 1.0 / (std::sqrt(2.0) * M_PI * n * sigma * sigma * g);
}

/// N unit-mass spheres in the unit cube at packing fraction eta of the centre box (k T = 1).
HardSphereGas<3> make_gas(long n, double eta) {
  scenes::GasDefinition g;
  g.particles = n;
  g.mass = 1.0;
  g.temperature = 1.0 / analysis::boltzmann;
  g.radius = 0.0;
  for (int k = 0; k < 100; ++k) {  // n v(r) = eta (1 - 2r)^3, a contracting fixed point
    g.radius = std::cbrt(eta * std::pow(1.0 - 2.0 * g.radius, 3) / (static_cast<double>(n) * analysis::sphere_volume<3>(1.0)));
  }
  return HardSphereGas<3>(scenes::initial_state<3>(g, 1.0 - 2.0 * g.radius), g.radius, Box<3>::cube(1.0));
}

/// The baseline: one time step of a hard-sphere gas in the unit cube without events. Cells of
/// width >= sigma are rebuilt by counting sort every step (arrays allocated once).
class SteppedGas {
 public:
  SteppedGas(const ParticleSystem<3>& s, double radius) : x_(s.x), v_(s.v), r_(radius) {
    cells_ = std::max(1, static_cast<int>(std::floor(1.0 / (2.0 * r_ * (1.0 + 1e-9)))));
    cells_ = std::min(cells_, std::max(1, static_cast<int>(std::cbrt(static_cast<double>(x_.rows())))));
    start_.assign(static_cast<std::size_t>(cells_ * cells_ * cells_) + 1, 0);
    order_.resize(static_cast<std::size_t>(x_.rows()));
    cell_.resize(static_cast<std::size_t>(x_.rows()));
  }
  /// Momentum delivered to all six walls so far [m v] (unit masses).
  double impulse() const { return impulse_; }

  void step(double dt) {
    const Index n = x_.rows();
    const double lo = -0.5 + r_, hi = 0.5 - r_, sigma2 = 4.0 * r_ * r_;
    x_ += v_ * dt;
    for (Index i = 0; i < n; ++i) {
      for (int d = 0; d < 3; ++d) {
        if ((x_(i, d) > hi && v_(i, d) > 0.0) || (x_(i, d) < lo && v_(i, d) < 0.0)) {
          impulse_ += 2.0 * std::abs(v_(i, d));
          v_(i, d) = -v_(i, d);
        }
      }
    }
    // Counting sort of the particles into cells.
    std::fill(start_.begin(), start_.end(), 0);
    for (Index i = 0; i < n; ++i) {
      int c = 0;
      for (int d = 2; d >= 0; --d) c = c * cells_ + std::clamp(static_cast<int>((x_(i, d) + 0.5) * cells_), 0, cells_ - 1);
      cell_[static_cast<std::size_t>(i)] = c;
      ++start_[static_cast<std::size_t>(c) + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    fill_ = start_;
    for (Index i = 0; i < n; ++i) order_[static_cast<std::size_t>(fill_[static_cast<std::size_t>(cell_[static_cast<std::size_t>(i)])]++)] = static_cast<int>(i);
    // Overlapping, approaching pairs in the same or neighbouring cells collide now.
    for (Index i = 0; i < n; ++i) {
      const int c = cell_[static_cast<std::size_t>(i)];
      const int cx = c % cells_, cy = (c / cells_) % cells_, cz = c / (cells_ * cells_);
      for (int dz = -1; dz <= 1; ++dz) for (int dy = -1; dy <= 1; ++dy) for (int dx = -1; dx <= 1; ++dx) {
        const int x = cx + dx, y = cy + dy, z = cz + dz;
        if (x < 0 || y < 0 || z < 0 || x >= cells_ || y >= cells_ || z >= cells_) continue;
        const int k = (z * cells_ + y) * cells_ + x;
        for (int a = start_[static_cast<std::size_t>(k)]; a < start_[static_cast<std::size_t>(k) + 1]; ++a) {
          const int j = order_[static_cast<std::size_t>(a)];
          if (j <= i) continue;
          const Vector3 dr = x_.row(i) - x_.row(j);
          const Vector3 dv = v_.row(i) - v_.row(j);
          if (dr.squaredNorm() < sigma2 && dr.dot(dv) < 0.0) {
            const Vector3 nrm = dr.normalized();
            const Vector3 j_i = elastic_pair_impulse<3>(nrm, dv, 1.0, 1.0);
            v_.row(i) += j_i;
            v_.row(j) -= j_i;
          }
        }
      }
    }
  }

 private:
  Matrix3 x_, v_;
  double r_;
  int cells_ = 1;
  std::vector<int> start_, fill_, order_, cell_;
  double impulse_ = 0.0;
};

/// Exact and time-stepped pressure of N = 1000 spheres at the air's packing fraction over the same
/// simulated time, and the CPU time of each.
void compare_time_stepping(const std::string& path) {
  const long n = 1000;
  const double eta = 0.0067, crossings = 10.0, target = 1e-3;
  auto ed = make_gas(n, eta);
  const double r = ed.radius(), lc = 1.0 - 2.0 * r;
  const double t_sim = crossings * lc;  // unit thermal speed
  const double area = 6.0 * lc * lc;
  const ParticleSystem<3> start = ed.system();
  // Exact: the pressure in 20 blocks, for its standard error.
  std::vector<double> blocks;
  double before = 0.0;
  const auto t0 = cpu_seconds();
  for (int b = 1; b <= 20; ++b) {
    ed.advance_to(t_sim * b / 20.0);
    double impulse = 0.0;
    for (double i : ed.tally().wall_impulse) impulse += i;
    blocks.push_back((impulse - before) / (t_sim / 20.0 * area));
    before = impulse;
  }
  const double ed_seconds = (cpu_seconds() - t0);
  const auto p_ed = analysis::mean_and_error(blocks);
  std::ofstream csv(path);
  csv << "method,dt_over_crossing_time,steps,pressure,pressure_error,relative_bias,cpu_seconds\n";
  csv << "event-driven,0,0," << p_ed.mean << "," << p_ed.error << ",0," << ed_seconds << "\n";
  std::printf("\nN = %ld, eta = %g, %g box-crossing times: event-driven P = %.6g +- %.2g (%.2g relative), %.3f s\n", n, eta,
              crossings, p_ed.mean, p_ed.error, p_ed.error / p_ed.mean, ed_seconds);
  std::printf("%22s %10s %14s %12s %10s %10s\n", "dt / crossing time", "steps", "P", "bias", "seconds", "vs exact");
  // The bias is first order in dt, bias = c dt; c is fitted through the origin at dt where the
  // bias is far above the statistical noise. A pressure exact to `target` needs dt = target / c,
  // and the time-stepped cost grows as 1/dt.
  double sfb = 0.0, sff = 0.0, cost_per_step = 0.0;
  for (const double f : {1e-2, 3e-3}) {
    SteppedGas ts(start, r);
    const double dt = f * lc;
    const long steps = static_cast<long>(std::llround(t_sim / dt));
    const auto s0 = cpu_seconds();
    for (long k = 0; k < steps; ++k) ts.step(dt);
    const double seconds = (cpu_seconds() - s0);
    const double p = ts.impulse() / (static_cast<double>(steps) * dt * area);
    const double bias = p / p_ed.mean - 1;
    std::printf("%22g %10ld %14.6g %12.3g %10.3f %9.1fx\n", f, steps, p, bias, seconds, seconds / ed_seconds);
    csv << "time-stepped," << f << "," << steps << "," << p << ",0," << bias << "," << seconds << "\n";
    sfb += f * bias;
    sff += f * f;
    cost_per_step = seconds / static_cast<double>(steps);
  }
  const double c = std::abs(sfb / sff);
  const double f_target = target / c;
  const double ts_seconds = cost_per_step * crossings / f_target;
  std::printf("bias = %.3g dt/t_cross; a pressure exact to %g needs dt = %.2g crossing times: %.3g s, %.0fx the exact method\n",
              c, target, f_target, ts_seconds, ts_seconds / ed_seconds);
  csv << "time-stepped (bias " << target << "; extrapolated)," << f_target << "," << std::llround(crossings / f_target) << ",,,"
      << target << "," << ts_seconds << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv_path = "gas_events.csv";
  long max_particles = 1000000, min_particles = 100;
  long events = 2000000;
  std::string compare_path;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--max-particles" && k + 1 < argc) {
      max_particles = std::atol(argv[++k]);
    } else if (a == "--min-particles" && k + 1 < argc) {
      min_particles = std::atol(argv[++k]);
    } else if (a == "--events" && k + 1 < argc) {
      events = std::atol(argv[++k]);
    } else if (a == "--compare" && k + 1 < argc) {
      compare_path = argv[++k];
    } else if (a.rfind("--", 0) != 0) {
      csv_path = a;
    } else {
      std::fprintf(stderr, "gas_events: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::ofstream csv(csv_path);
  csv << "particles,packing_fraction,events,collisions,pair_share,wall_share,cell_share,stale_share,pair_tests_per_event,"
         "ns_per_event_best,ns_per_event_median,events_per_second_best,collisions_per_second_best,"
         "cost_ratio_to_smallest,log_ratio_to_smallest,bytes_per_particle,setup_seconds,dependent_load_ns,"
         "ns_per_event_over_latency,crossings_per_pair_collision,crossings_per_pair_collision_theory,"
         "mean_free_path_over_sigma,cell_width_over_sigma\n";
  std::printf("CPU time of this process (the machine may be shared: caches are); best and median of %d repetitions\n",
              repetitions);
  std::printf("%9s %6s %9s %9s %11s %12s %7s %7s %7s %6s %6s %7s %8s %7s %9s %7s\n", "N", "eta", "ns/event", "(median)",
              "events/s", "collisions/s", "coll %", "cell %", "tests", "cost", "log", "B/part", "latency", "ns/lat",
              "cross/pc", "3 l/w");
  std::array<double, 3> smallest_cost{};  // ns per event at the smallest N, per packing fraction
  std::array<double, 3> target_share{};  // collisions per event at N = 10^5 (or the largest N below)
  long target_n = min_particles;
  for (long n = min_particles; n <= max_particles; n *= 10) {
    for (std::size_t p = 0; p < packings.size(); ++p) {
      const double eta = packings[p];
      const auto t0 = cpu_seconds();
      auto gas = make_gas(n, eta);
      const double setup = (cpu_seconds() - t0);
      for (long k = 0; k < n; ++k) gas.process_next();  // warm-up: leave the lattice behind
      std::vector<double> ns;
      const auto before = gas.tally();
      const long per_rep = std::max(1L, events / repetitions);
      for (int rep = 0; rep < repetitions; ++rep) {
        const auto s = cpu_seconds();
        for (long k = 0; k < per_rep; ++k) gas.process_next();
        ns.push_back(1e9 * (cpu_seconds() - s) / static_cast<double>(per_rep));
      }
      const auto& after = gas.tally();
      const double total = static_cast<double>(after.events() - before.events());
      const double pairs = static_cast<double>(after.pair_collisions - before.pair_collisions);
      const double walls = static_cast<double>(after.wall_collisions - before.wall_collisions);
      const double cells = static_cast<double>(after.cell_crossings - before.cell_crossings);
      const double stale = static_cast<double>(after.stale_events - before.stale_events);
      const double tests = static_cast<double>(after.pair_tests - before.pair_tests) / total;
      std::vector<double> sorted = ns;
      std::sort(sorted.begin(), sorted.end());
      const double best = sorted.front(), median = sorted[sorted.size() / 2];
      // Collisions (pair + wall) per second at the best repetition's cost per event.
      const double events_per_s = 1e9 / best;
      const double collisions_per_s = (pairs + walls) / total * events_per_s;
      const double bytes = static_cast<double>(gas.memory_bytes()) / static_cast<double>(n);
      const double latency = dependent_load_ns(gas.memory_bytes());
      const double sigma = 2.0 * gas.radius(), side = 1.0 - sigma;  // the box the centres reach
      const double path = mean_free_path(static_cast<double>(n) / (side * side * side), sigma, eta);
      const double width = gas.cells().cell_width(0);
      const double crossings_per_pair = cells / pairs, crossings_theory = 3.0 * path / width;
      if (n <= 100000) target_share[p] = (pairs + walls) / total, target_n = n;
      // Growth of the cost per event since the smallest N, next to that of log N.
      if (n == min_particles) smallest_cost[p] = best;
      const double cost_ratio = best / smallest_cost[p];
      const double log_ratio = std::log(static_cast<double>(n)) / std::log(static_cast<double>(min_particles));
      std::printf("%9ld %6.3f %9.1f %9.1f %11.3g %12.3g %7.1f %7.1f %7.1f %6.2f %6.2f %7.0f %8.1f %7.1f %9.1f %7.1f\n", n,
                  eta, best, median, events_per_s, collisions_per_s, 100.0 * (pairs + walls) / total, 100.0 * cells / total,
                  tests, cost_ratio, log_ratio, bytes, latency, best / latency, crossings_per_pair, crossings_theory);
      csv << n << "," << eta << "," << total << "," << pairs + walls << "," << pairs / total << "," << walls / total << ","
          << cells / total << "," << stale / total << "," << tests << "," << best << "," << median << "," << events_per_s << ","
          << collisions_per_s << "," << cost_ratio << "," << log_ratio << "," << bytes << "," << setup << "," << latency << ","
          << best / latency << "," << crossings_per_pair << "," << crossings_theory << "," << path / sigma << ","
          << width / sigma << "\n";
      std::fflush(stdout);
    }
  }
  std::printf("\nIn the caches: at N = %ld an event costs", min_particles);
  for (std::size_t p = 0; p < packings.size(); ++p) std::printf("%s %.0f ns (eta = %g)", p ? "," : "", smallest_cost[p], packings[p]);
  std::printf(".\nAt N = %ld's share of collisions among the events that would give at most", target_n);
  for (std::size_t p = 0; p < packings.size(); ++p) {
    std::printf("%s %.2g collisions/s (eta = %g)", p ? "," : "", target_share[p] * 1e9 / smallest_cost[p], packings[p]);
  }
  std::printf(",\neven if no cache miss had to be waited for.\n");
  if (!compare_path.empty()) compare_time_stepping(compare_path);
  return 0;
}
