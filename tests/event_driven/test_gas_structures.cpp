// The event-driven driver's data structures on their own: the cell list (members in place and in
// overflow lists) against a brute-force neighbour search, and the event queue against a sort.
#include <springs/event_driven/cell_list.hpp>
#include <springs/event_driven/event_queue.hpp>

#include <catch2/catch.hpp>

#include "support/event_queue_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>
#include <tuple>
#include <vector>

using namespace springs;
using namespace springs::event_driven;

namespace {

using Coords = CellList<3>::Coords;

/// Every particle j != i whose cell is i's or adjacent to it (all coordinates within 1), sorted:
/// the neighbour set by definition, from the coordinates alone.
std::vector<std::int32_t> brute_neighbours(const std::vector<Coords>& c, std::int32_t i) {
  std::vector<std::int32_t> out;
  for (std::int32_t j = 0; j < static_cast<std::int32_t>(c.size()); ++j) {
    bool near = j != i;
    for (int d = 0; d < 3; ++d) near = near && std::abs(c[static_cast<std::size_t>(j)][static_cast<std::size_t>(d)] - c[static_cast<std::size_t>(i)][static_cast<std::size_t>(d)]) <= 1;
    if (near) out.push_back(j);
  }
  return out;
}

std::vector<std::int32_t> gathered(const CellList<3>& cells, std::int32_t i, std::vector<std::int32_t>& scratch) {
  const std::size_t count = cells.gather_neighbours(i, scratch.data());
  std::vector<std::int32_t> out(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(count));
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("cell list: crowded cells overflow and still give exactly the neighbours, through moves and relabelling", "[gas]") {
  // A 5 x 5 x 5 grid of unit cells; 60 particles start in only 2 cells (30 each: 29 of them in
  // each cell's overflow list, as in a wide cell of a dilute or compressed gas), then take
  // 3000 random steps to adjacent cells, with removals and re-insertions at random. After every
  // change the gathered neighbours of a few particles must be exactly the brute-force set.
  const std::int32_t n = 60;
  CellList<3> cells(Vector3::Zero(), Vector3::Constant(5.0), 1.0, 125, n);
  REQUIRE(cells.cell_count() == 125);
  std::vector<Coords> where(static_cast<std::size_t>(n));
  for (std::int32_t i = 0; i < n; ++i) {
    where[static_cast<std::size_t>(i)] = i < n / 2 ? Coords{2, 2, 2} : Coords{0, 4, 1};
    cells.insert(i, where[static_cast<std::size_t>(i)]);
  }
  CHECK(cells.occupancy({2, 2, 2}) == 30);
  CHECK(cells.occupancy({0, 4, 1}) == 30);
  std::int32_t overflowed = 0;
  for (std::int32_t i = 0; i < n; ++i) overflowed += cells.in_overflow(i) ? 1 : 0;
  CHECK(overflowed == n - 2);  // one member in place per cell, the rest listed
  std::vector<std::int32_t> scratch(static_cast<std::size_t>(n) + 1);
  for (std::int32_t i = 0; i < n; i += 7) REQUIRE(gathered(cells, i, scratch) == brute_neighbours(where, i));

  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::int32_t> particle(0, n - 1), axis(0, 2), coin(0, 1);
  for (int step = 0; step < 3000; ++step) {
    const std::int32_t i = particle(rng);
    Coords& c = where[static_cast<std::size_t>(i)];
    if (step % 5 == 0) {  // out and back in (a member in place leaves: the list's head takes over)
      cells.remove(i);
      cells.insert(i, c);
    } else {
      const int d = axis(rng);
      int s = coin(rng) ? 1 : -1;
      if (c[static_cast<std::size_t>(d)] + s < 0 || c[static_cast<std::size_t>(d)] + s > 4) s = -s;
      cells.shift(i, d, s);
      c[static_cast<std::size_t>(d)] += s;
    }
    REQUIRE(cells.coords(i) == c);
    const std::int32_t probe = particle(rng);
    REQUIRE(gathered(cells, probe, scratch) == brute_neighbours(where, probe));
    REQUIRE(gathered(cells, i, scratch) == brute_neighbours(where, i));
  }
  std::int32_t total = 0;
  for (std::int32_t x = 0; x < 5; ++x)
    for (std::int32_t y = 0; y < 5; ++y)
      for (std::int32_t z = 0; z < 5; ++z) total += cells.occupancy({x, y, z});
  CHECK(total == n);  // every particle in exactly one cell

  // Sorting by cell: order is a permutation that lists each cell's members together; after
  // relabelling, particle k is the one that was order[k], in the same cell.
  std::vector<std::int32_t> order;
  cells.order_by_cell(order);
  std::vector<std::int32_t> seen = order;
  std::sort(seen.begin(), seen.end());
  for (std::int32_t k = 0; k < n; ++k) REQUIRE(seen[static_cast<std::size_t>(k)] == k);
  std::vector<std::uint8_t> done;
  cells.relabel(order, done);
  std::vector<Coords> renamed(static_cast<std::size_t>(n));
  for (std::int32_t k = 0; k < n; ++k) {
    renamed[static_cast<std::size_t>(k)] = where[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])];
    REQUIRE(cells.coords(k) == renamed[static_cast<std::size_t>(k)]);
  }
  for (std::int32_t k = 0; k + 1 < n; ++k) {  // cells in memory order: axis 0 fastest
    const auto& a = renamed[static_cast<std::size_t>(k)];
    const auto& b = renamed[static_cast<std::size_t>(k) + 1];
    REQUIRE(std::make_tuple(a[2], a[1], a[0]) <= std::make_tuple(b[2], b[1], b[0]));
  }
  for (std::int32_t i = 0; i < n; ++i) REQUIRE(gathered(cells, i, scratch) == brute_neighbours(renamed, i));

  // A crossing scans only the layer of cells that has just become adjacent: with the old
  // neighbours that is the new neighbour set.
  const std::int32_t i = 3;
  const auto before = brute_neighbours(renamed, i);
  Coords c = renamed[static_cast<std::size_t>(i)];
  const int s = c[0] < 4 ? 1 : -1;
  cells.shift(i, 0, s);
  renamed[static_cast<std::size_t>(i)][0] += s;
  const std::size_t count = cells.gather_new_neighbours(i, 0, s, scratch.data());
  std::vector<std::int32_t> layer(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(count));
  for (const std::int32_t j : layer) REQUIRE(std::abs(renamed[static_cast<std::size_t>(j)][0] - renamed[static_cast<std::size_t>(i)][0]) == 1);
  std::vector<std::int32_t> both = before;
  both.insert(both.end(), layer.begin(), layer.end());
  std::sort(both.begin(), both.end());
  both.erase(std::unique(both.begin(), both.end()), both.end());
  std::vector<std::int32_t> after = brute_neighbours(renamed, i);
  for (const std::int32_t j : after) CHECK(std::binary_search(both.begin(), both.end(), j));
}

TEST_CASE("event queue: the earliest key first under random updates, ties by index, renaming and the runner-up", "[gas]") {
  // 500 particles with random keys (some equal, some never); 20000 random updates. The queue's
  // top must always be the minimum of (key, index) over all particles, found by sorting.
  const std::int32_t n = 500;
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<int> coarse(0, 1000);  // coarse keys: many exact ties
  const double never = std::numeric_limits<double>::infinity();
  auto draw = [&]() { return coarse(rng) == 0 ? never : 0.01 * coarse(rng); };
  std::vector<double> key(static_cast<std::size_t>(n));
  EventQueue q(n);
  for (std::int32_t i = 0; i < n; ++i) {
    key[static_cast<std::size_t>(i)] = draw();
    q.set_key(i, key[static_cast<std::size_t>(i)]);
  }
  q.rebuild();
  std::uniform_int_distribution<std::int32_t> particle(0, n - 1);
  for (int step = 0; step < 20000; ++step) {
    const auto [best, second] = testing::brute_first_two(key);
    REQUIRE(q.top() == best);
    REQUIRE(q.top_key() == key[static_cast<std::size_t>(best)]);
    // The runner-up is the top once the top's key rises past it (or unknown: -1).
    const std::int32_t r = q.runner_up();
    REQUIRE((r == second || r == -1));
    // As in the driver: mostly the top moves on, sometimes another particle changes.
    const std::int32_t i = step % 3 ? q.top() : particle(rng);
    key[static_cast<std::size_t>(i)] = draw();
    q.update(i, key[static_cast<std::size_t>(i)]);
    REQUIRE(q.key(i) == key[static_cast<std::size_t>(i)]);
  }
  // Renaming (the driver's re-sort by cell) keeps every key with its particle.
  std::vector<std::int32_t> new_index(static_cast<std::size_t>(n));
  for (std::int32_t i = 0; i < n; ++i) new_index[static_cast<std::size_t>(i)] = n - 1 - i;
  testing::relabel(q, key, new_index);
  for (std::int32_t i = 0; i < n; ++i) REQUIRE(q.key(i) == key[static_cast<std::size_t>(i)]);
  const auto [best, second] = testing::brute_first_two(key);
  CHECK(q.top() == best);
  CHECK((q.runner_up() == second || q.runner_up() == -1));
}

TEST_CASE("event queue: earliest first as time runs on through blocks, the ring and the far list", "[gas]") {
  // As in the driver: the top's key moves to "now" plus a random delay, sometimes another
  // particle's too. The delays span 7 decades (most within a block or two, some beyond the ring
  // of blocks, into the far list), with exact ties and "never", so the heap, the lists and the
  // sweeps of the far list are all used (an empty ring and the far block are the adversarial
  // tests' cases). After every update the top must be the minimum of (key, index) over all
  // particles, found by a full scan.
  const std::int32_t n = 300;
  const double never = std::numeric_limits<double>::infinity();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<std::int32_t> particle(0, n - 1);
  std::vector<double> key(static_cast<std::size_t>(n));
  const auto delay = [&]() {
    const double u = unit(rng);
    if (u < 0.01) return never;
    if (u < 0.03) return 0.0;                      // at once: a tie with now
    if (u < 0.08) return 1e3 * std::floor(10.0 * unit(rng));  // far ahead, coarse: ties
    return std::pow(10.0, -3.0 + 4.0 * unit(rng));  // 1e-3 ... 10
  };
  EventQueue q(n);
  for (std::int32_t i = 0; i < n; ++i) {
    key[static_cast<std::size_t>(i)] = delay();
    q.set_key(i, key[static_cast<std::size_t>(i)]);
  }
  q.rebuild();
  std::int64_t known = 0;
  const int steps = 60000;
  for (int step = 0; step < steps; ++step) {
    const std::int32_t best = testing::brute_first_two(key).first;
    REQUIRE(q.top() == best);
    REQUIRE(q.top_key() == key[static_cast<std::size_t>(best)]);
    known += q.runner_up() >= 0;
    const double now = key[static_cast<std::size_t>(best)];
    if (now == never) {  // everything at "never": start over from time 0
      for (std::int32_t i = 0; i < n; ++i) q.update(i, key[static_cast<std::size_t>(i)] = delay());
      continue;
    }
    const std::int32_t i = step % 4 ? best : particle(rng);
    q.update(i, key[static_cast<std::size_t>(i)] = now + delay());
    if (step % 20000 == 19999) {  // the driver's re-sort: new names, a new block width
      std::vector<std::int32_t> new_index(static_cast<std::size_t>(n));
      for (std::int32_t k = 0; k < n; ++k) new_index[static_cast<std::size_t>(k)] = (k * 7 + 3) % n;
      testing::relabel(q, key, new_index);
    }
  }
  // The runner-up is a hint; it is known (the current block holds a second key) most of the time.
  CHECK(known > steps / 2);
}
