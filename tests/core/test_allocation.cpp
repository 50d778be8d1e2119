// No heap allocation inside the step loop: every integrator steps the ex3 scene (springs,
// gravity, circle collisions) and a small marble drop under every contact rule, and the ex1
// scene (random force, drag), with operator new counted.
#include <springs/experiments/marble_drop.hpp>
#include <springs/experiments/slide.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/io/describe.hpp>
#include <springs/scenes/sliding_object.hpp>
#include <springs/scenes/three_particles.hpp>
#include <springs/simulation.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

// AddressSanitizer owns the allocator and its own operator new: replacing it there mixes the two
// (ASan reports operator new against free). The count is taken in the other builds.
#if !defined(__SANITIZE_ADDRESS__)

namespace {
std::atomic<long> allocations{0};
std::atomic<bool> counting{false};
}  // namespace

// Replacements of the global allocation functions for this test executable: they count while
// `counting` is set and otherwise behave as the standard ones. GCC's -Wmismatched-new-delete
// sees free() on memory from operator new once these are inlined: here that pairing is the point.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t size) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace springs;

namespace {

/// Allocations made by `steps` steps of `integrator` after start().
template <class M, class I>
long allocations_in_steps(M& model, I& integrator, double dt, int steps) {
  integrator.start(model, dt);
  integrator.step(model, dt);  // a first step may size scratch buffers lazily: not counted
  allocations = 0;
  counting = true;
  for (int n = 0; n < steps; ++n) integrator.step(model, dt);
  counting = false;
  return allocations.load();
}

}  // namespace

TEST_CASE("The step loop does not allocate, for every integrator and scene", "[allocation]") {
  // The counter itself works: a vector allocates once.
  allocations = 0;
  counting = true;
  { std::vector<double> probe(10); }
  counting = false;
  REQUIRE(allocations.load() == 1);
  for (const auto& name : integrator_names()) {
    INFO("integrator " << name);
    with_integrator(parse_integrator(name), [&](auto integrator) {
      for (ContactRule rule : contact_rules()) {
        INFO("contact rule " << contact_rule_name(rule));
        scenes::SlidingObjectDefinition slide;
        slide.surface.contact = rule;
        auto sliding = scenes::make_sliding_object(slide);
        auto fresh = integrator;
        CHECK(allocations_in_steps(sliding, fresh, 1e-3, 500) == 0);
        scenes::NetDefinition net;  // a 9 x 9 net with the marble just above it: contacts at once
        net.n = 9;
        net.drop_height = 0.005;
        net.contact = rule;
        auto drop = experiments::make_marble_drop(net, {});
        drop.model.colliders.get<MarbleContact>().reserve_moves();
        auto again = integrator;
        CHECK(allocations_in_steps(drop.model, again, 1e-3, 500) == 0);
        CHECK(drop.model.colliders.get<MarbleContact>().impulses > 0);
      }
      // The adaptive pairs refuse ex1's random force (not smooth: test_integrators_optimised.cpp).
      if constexpr (!is_adaptive_v<decltype(integrator)>) {
        auto three = scenes::make_three_particles({});
        auto fresh = integrator;
        CHECK(allocations_in_steps(three, fresh, 0.1, 500) == 0);
      }
      return 0;
    });
  }
}

TEST_CASE("The run loop with a sampling observer does not allocate per step", "[allocation]") {
  auto model = scenes::make_sliding_object({});
  LeapFrog integrator;
  RunSettings rs;
  rs.dt = 1e-3;
  rs.steps = 2000;
  rs.sample_every = 10;
  long during = -1;
  double energy = 0.0;
  run_synchronized(model, integrator, rs, [&](long n, double, const Matrix2& v) {
    if (n == 10) {  // start counting after the first samples
      allocations = 0;
      counting = true;
    }
    energy += model.energies(v).total();
    if (n == rs.steps) {
      counting = false;
      during = allocations.load();
    }
    return true;
  });
  CHECK(during == 0);
  CHECK(energy != 0.0);
}

// The rows of a time series are written from inside the step loop: the row visitor fills a
// buffer on the stack and the writer formats into its reserved buffer.
TEST_CASE("Writing described CSV rows does not allocate per row", "[allocation]") {
  const std::string path = "test_allocation_rows.csv";
  io::CsvWriter csv;
  experiments::SlideSample<3> sample;
  io::open_table(csv, path, sample);
  allocations = 0;
  counting = true;
  for (int k = 0; k < 1000; ++k) {
    sample.t = 1e-3 * k;
    io::write_row(csv, sample);
  }
  counting = false;
  csv.close();
  std::remove(path.c_str());
  CHECK(csv.row_count() == 1000);
  CHECK(allocations.load() == 0);
}

#endif  // !__SANITIZE_ADDRESS__
