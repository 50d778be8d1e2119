// The event queue against a brute-force minimum in the cases its structure finds hardest: many
// equal keys (the heap's order of ties), keys that jump between the heap, the ring's lists and the
// far list, huge and "never" keys, keys before the origin, and units from 1e-12 to 1e6.
#include <springs/event_driven/event_queue.hpp>

#include "support/event_queue_check.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

using springs::event_driven::EventQueue;
using springs::testing::brute_first_two;
using springs::testing::relabel;

namespace {

/// The queue's top, its key and its runner-up (if known) agree with the brute force.
void require_order(const EventQueue& q, const std::vector<double>& key) {
  const auto [best, second] = brute_first_two(key);
  REQUIRE(q.top() == best);
  REQUIRE(q.top_key() == key[static_cast<std::size_t>(best)]);
  const std::int32_t r = q.runner_up();
  REQUIRE((r == second || r == -1));
}

}  // namespace

TEST_CASE("event queue: three-way ties of keys keep the order by index when a key leaves the heap", "[gas]") {
  // Every key is "now" plus 1 or 2 units, so the heap of the current block holds many equal keys.
  // When a key moves to a later block, the heap's last slot fills its place; with a key equal to
  // the removed one's and a smaller index than the parent's, that slot must rise. Before the fix
  // the removal compared keys only and sank it: top() then named a tied particle with a larger
  // index than the minimum's (first at step 177 of 3000 with n = 37 in a fuzz run), and the
  // runner-up was wrong. Raw generator bits (not a distribution) keep the sequence portable.
  for (std::int32_t n : {5, 12, 37, 64}) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(n));
    std::vector<double> key(static_cast<std::size_t>(n));
    EventQueue q(n);
    for (std::int32_t i = 0; i < n; ++i) q.set_key(i, key[static_cast<std::size_t>(i)] = 1.0 + static_cast<double>(rng() & 1));
    q.rebuild();
    for (int step = 0; step < 3000; ++step) {
      require_order(q, key);
      const double now = q.top_key();
      const std::int32_t i = step % 3 ? q.top() : static_cast<std::int32_t>(rng() % static_cast<std::uint64_t>(n));
      q.update(i, key[static_cast<std::size_t>(i)] = now + 1.0 + static_cast<double>(rng() & 1));
    }
  }
}

TEST_CASE("event queue: huge keys beside keys in picoseconds raise no floating-point overflow", "[gas]") {
  // Keys 1e-12 apart give a block width near 1e-12, so a key of +-1e299 lies 1e311 blocks from
  // the origin: beyond the largest double. Before the fix the block number was the product
  // (key - origin) / width, which overflowed, and the suite's trap of FE_OVERFLOW stopped the test
  // with SIGFPE; such a key now goes to the far block (or the heap) without the product.
  const std::int32_t n = 64;
  std::vector<double> key(static_cast<std::size_t>(n));
  EventQueue q(n);
  for (std::int32_t i = 0; i < n; ++i) q.set_key(i, key[static_cast<std::size_t>(i)] = 1e-12 * i);
  q.rebuild();
  for (std::int32_t step = 0; step < 4 * n; ++step) {
    require_order(q, key);
    const std::int32_t i = q.top();
    // Far ahead, "never" in all but name, far before the origin (it becomes the top at once and
    // moves far ahead at the next step), and the usual small step.
    const double next[] = {1e299, 1e301, key[static_cast<std::size_t>(i)] < -1e298 ? 2e299 : -1e299, key[static_cast<std::size_t>(i)] + 1e-10};
    q.update(i, key[static_cast<std::size_t>(i)] = next[step % 4]);
  }
  require_order(q, key);
}

TEST_CASE("event queue: a randomized mix of the hard cases against a brute-force minimum", "[gas]") {
  // 120 queues of 1 to 60 particles, each with one kind of key sequence in one unit (1e-12 to
  // 1e6): coarse keys with many ties, "never" (+infinity) for a third, huge keys (1e299, 1e301)
  // and keys before the origin, every key equal, keys spread over 6 decades, and keys that are
  // all tied at one moment and then spread a million times wider than the block width chosen
  // then (the ring empties and the width is chosen anew). As in the driver, mostly the top's key
  // moves on, sometimes another's; the particles are renamed now and then. After every update
  // the top and the runner-up must agree with a full scan. Raw generator bits keep it portable.
  const double never = std::numeric_limits<double>::infinity();
  for (std::uint64_t seed = 0; seed < 120; ++seed) {
    std::mt19937_64 rng(seed);
    const auto unit = [&]() { return static_cast<double>(rng() >> 11) * 0x1p-53; };  // [0, 1)
    const auto n = static_cast<std::int32_t>(1 + rng() % (seed % 3 == 0 ? 4 : 60));
    const std::uint64_t kind = seed % 7;
    const double scale = std::pow(10.0, -12.0 + static_cast<double>(rng() % 19));
    const auto draw = [&](double now) {
      const double u = unit();
      switch (kind) {
        case 0: return now + scale * std::floor(4.0 * unit());
        case 1: return u < 0.3 ? never : now + scale * unit();
        case 2: return u < 0.1 ? 1e299 : u < 0.2 ? 1e301 : u < 0.3 ? -scale : now + scale * unit();
        case 3: return now;
        case 4: return now + scale * std::pow(10.0, 6.0 * unit());
        case 5: return now + scale * (u < 0.5 ? 1.0 : 2.0);
        default: return now + scale * unit() * (u < 0.5 ? 1.0 : 1e6);
      }
    };
    std::vector<double> key(static_cast<std::size_t>(n));
    EventQueue q(n);
    for (std::int32_t i = 0; i < n; ++i) q.set_key(i, key[static_cast<std::size_t>(i)] = kind == 6 ? 0.0 : draw(0.0));
    q.rebuild();
    for (int step = 0; step < 1500; ++step) {
      const auto [best, second] = brute_first_two(key);
      const std::int32_t r = q.runner_up();
      if (q.top() != best || q.top_key() != key[static_cast<std::size_t>(best)] || (r != second && r != -1)) {
        INFO("seed " << seed << " step " << step);
        require_order(q, key);
      }
      const double now = key[static_cast<std::size_t>(best)] < 1e299 ? key[static_cast<std::size_t>(best)] : 0.0;
      const std::int32_t i = step % 3 ? best : static_cast<std::int32_t>(rng() % static_cast<std::uint64_t>(n));
      q.update(i, key[static_cast<std::size_t>(i)] = draw(now));
      if (step % 500 == 499) {  // the driver's re-sort by cell: new names (a permutation of n)
        std::vector<std::int32_t> new_index(static_cast<std::size_t>(n));
        for (std::int32_t k = 0; k < n; ++k) new_index[static_cast<std::size_t>(k)] = n - 1 - k;
        relabel(q, key, new_index);
      }
    }
  }
}
