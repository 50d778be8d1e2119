#pragma once
/// \file cell_list.hpp
/// CellList<Dim>: a fixed grid of cubic-ish cells over a region, each holding a doubly linked list
/// of the particles whose centre is in it. Cells are at least as wide as the contact distance,
/// so two spheres that can touch are in the same or adjacent cells (3^Dim of them). Insertion,
/// removal and a move to a neighbouring cell are O(1); storage is one head per cell and two links
/// and Dim cell coordinates per particle, allocated once.

#include <springs/event_driven/permutation.hpp>
#include <springs/types.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace springs::event_driven {

template <int Dim>
class CellList {
 public:
  using Coords = std::array<std::int32_t, Dim>;

  CellList() = default;

  /// A grid over [lower, upper] with cells no narrower than `min_width` per axis and at most
  /// about `target_cells` cells in all (fewer cells when the particles are few), for n particles.
  CellList(const Vector<Dim>& lower, const Vector<Dim>& upper, double min_width, std::int64_t target_cells, std::int32_t n)
      : lower_(lower) {
    if (!(min_width > 0.0)) throw std::invalid_argument("CellList: the minimum cell width must be positive");
    const Vector<Dim> extent = upper - lower;
    // Cells per axis: as many as the width allows, but about target_cells^(1/Dim) at most.
    double per_axis_target = 1.0;  // the largest k with k^Dim <= target_cells
    while (std::pow(per_axis_target + 1.0, Dim) <= static_cast<double>(target_cells)) per_axis_target += 1.0;
    std::int64_t total = 1;
    for (int d = 0; d < Dim; ++d) {
      const double fit = std::floor(extent[d] / min_width);
      count_[d] = static_cast<std::int32_t>(std::clamp(std::min(fit, per_axis_target), 1.0, 1.0e6));
      width_[d] = extent[d] / count_[d];
      total *= count_[d];
    }
    head_.assign(static_cast<std::size_t>(total), -1);
    next_.assign(static_cast<std::size_t>(n), -1);
    previous_.assign(static_cast<std::size_t>(n), -1);
    coords_.assign(static_cast<std::size_t>(n), Coords{});
  }

  std::int32_t cells_per_axis(int d) const { return count_[d]; }
  double cell_width(int d) const { return width_[d]; }
  std::int64_t cell_count() const { return static_cast<std::int64_t>(head_.size()); }
  const Coords& coords(std::int32_t i) const { return coords_[static_cast<std::size_t>(i)]; }

  /// Lower and upper boundary of particle i's cell along axis d.
  double cell_lower(std::int32_t i, int d) const { return lower_[d] + width_[d] * coords_[static_cast<std::size_t>(i)][d]; }
  double cell_upper(std::int32_t i, int d) const { return lower_[d] + width_[d] * (coords_[static_cast<std::size_t>(i)][d] + 1); }

  /// The cell holding position x (clamped to the grid).
  Coords cell_of(const Vector<Dim>& x) const {
    Coords c{};
    for (int d = 0; d < Dim; ++d) {
      const double k = std::floor((x[d] - lower_[d]) / width_[d]);
      c[d] = static_cast<std::int32_t>(std::clamp(k, 0.0, static_cast<double>(count_[d] - 1)));
    }
    return c;
  }

  void insert(std::int32_t i, const Coords& c) {
    coords_[static_cast<std::size_t>(i)] = c;
    const std::int64_t cell = linear(c);
    const std::int32_t first = head_[static_cast<std::size_t>(cell)];
    next_[static_cast<std::size_t>(i)] = first;
    previous_[static_cast<std::size_t>(i)] = -1;
    if (first >= 0) previous_[static_cast<std::size_t>(first)] = i;
    head_[static_cast<std::size_t>(cell)] = i;
  }

  void remove(std::int32_t i) {
    const std::int32_t p = previous_[static_cast<std::size_t>(i)], n = next_[static_cast<std::size_t>(i)];
    if (p >= 0) {
      next_[static_cast<std::size_t>(p)] = n;
    } else {
      head_[static_cast<std::size_t>(linear(coords_[static_cast<std::size_t>(i)]))] = n;
    }
    if (n >= 0) previous_[static_cast<std::size_t>(n)] = p;
  }

  /// Moves particle i one cell along axis d (step = +1 or -1).
  void shift(std::int32_t i, int d, int step) {
    remove(i);
    Coords c = coords_[static_cast<std::size_t>(i)];
    c[d] += step;
    insert(i, c);
  }

  /// Calls f(j) for every particle j != i in i's cell and the cells next to it (3^Dim cells).
  template <class F>
  void for_each_neighbour(std::int32_t i, F&& f) const {
    const Coords& c = coords_[static_cast<std::size_t>(i)];
    Coords lo{}, hi{};
    for (int d = 0; d < Dim; ++d) {
      lo[d] = std::max(c[d] - 1, 0);
      hi[d] = std::min(c[d] + 1, count_[d] - 1);
    }
    for_each_in(lo, hi, i, f);
  }

  /// After i moved one cell along axis d (step = +1 or -1), calls f(j) for every particle j in
  /// the cells that have just become adjacent to i's: the layer of 3^(Dim - 1) cells one further
  /// along axis d. The other neighbours were adjacent before the move.
  template <class F>
  void for_each_new_neighbour(std::int32_t i, int d, int step, F&& f) const {
    const Coords& c = coords_[static_cast<std::size_t>(i)];
    const std::int32_t layer = c[d] + step;
    if (layer < 0 || layer >= count_[d]) return;
    Coords lo{}, hi{};
    for (int e = 0; e < Dim; ++e) {
      lo[e] = std::max(c[e] - 1, 0);
      hi[e] = std::min(c[e] + 1, count_[e] - 1);
    }
    lo[d] = hi[d] = layer;
    for_each_in(lo, hi, i, f);
  }

  /// The particles cell by cell (cells in memory order, axis 0 fastest) into `order` (resized
  /// once): order[k] is the k-th particle met. O(N + cells).
  void order_by_cell(std::vector<std::int32_t>& order) const {
    order.resize(next_.size());
    std::size_t k = 0;
    for (const std::int32_t first : head_) {
      for (std::int32_t j = first; j >= 0; j = next_[static_cast<std::size_t>(j)]) order[k++] = j;
    }
  }

  /// Renames the particles: the one called order[k] is called k from now on; each keeps its cell.
  /// `done` is scratch (permutation.hpp). O(N + cells).
  void relabel(const std::vector<std::int32_t>& order, std::vector<std::uint8_t>& done) {
    permute_in_place(coords_, order, done);
    std::fill(head_.begin(), head_.end(), -1);
    // Inserted from the last, each cell's list runs in increasing index.
    for (auto k = static_cast<std::int32_t>(coords_.size()) - 1; k >= 0; --k) insert(k, coords_[static_cast<std::size_t>(k)]);
  }

  /// Heap memory held [bytes].
  std::size_t memory_bytes() const {
    return head_.capacity() * sizeof(std::int32_t) + (next_.capacity() + previous_.capacity()) * sizeof(std::int32_t) +
           coords_.capacity() * sizeof(Coords);
  }

 private:
  /// Calls f(j) for every particle j != i in the cells lo ... hi (inclusive, per axis). Axis 0
  /// is the fastest in memory, so each row of cells along it is a contiguous run of heads.
  template <class F>
  void for_each_in(const Coords& lo, const Coords& hi, std::int32_t i, F& f) const {
    Coords k = lo;
    for (;;) {
      const std::int64_t row = linear(k);
      for (std::int64_t cell = row, end = row + (hi[0] - lo[0]); cell <= end; ++cell) {
        for (std::int32_t j = head_[static_cast<std::size_t>(cell)]; j >= 0; j = next_[static_cast<std::size_t>(j)]) {
          if (j != i) f(j);
        }
      }
      int d = 1;
      while (d < Dim && k[d] == hi[d]) {
        k[d] = lo[d];
        ++d;
      }
      if (d >= Dim) break;
      ++k[d];
    }
  }

  std::int64_t linear(const Coords& c) const {
    std::int64_t k = 0;
    for (int d = Dim - 1; d >= 0; --d) k = k * count_[d] + c[d];
    return k;
  }

  Vector<Dim> lower_ = Vector<Dim>::Zero();
  std::array<std::int32_t, Dim> count_{};
  std::array<double, Dim> width_{};
  std::vector<std::int32_t> head_;
  std::vector<std::int32_t> next_, previous_;
  std::vector<Coords> coords_;
};

}  // namespace springs::event_driven
