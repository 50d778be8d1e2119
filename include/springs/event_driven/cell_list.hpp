#pragma once
/// \file cell_list.hpp
/// CellList<Dim>: a fixed grid of cubic-ish cells over a region, each holding a doubly linked list
/// of the particles whose centre is in it. Cells are at least as wide as the contact distance,
/// so two spheres that can touch are in the same or adjacent cells (3^Dim of them). Insertion,
/// removal and a move to a neighbouring cell are O(1); storage is one head per cell and two links
/// and Dim cell coordinates per particle, allocated once.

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

  /// Calls f(j) for every particle j != i in i's cell and the cells next to it.
  template <class F>
  void for_each_neighbour(std::int32_t i, F&& f) const {
    const Coords& c = coords_[static_cast<std::size_t>(i)];
    Coords lo{}, hi{};
    for (int d = 0; d < Dim; ++d) {
      lo[d] = std::max(c[d] - 1, 0);
      hi[d] = std::min(c[d] + 1, count_[d] - 1);
    }
    Coords k = lo;
    for (;;) {
      for (std::int32_t j = head_[static_cast<std::size_t>(linear(k))]; j >= 0; j = next_[static_cast<std::size_t>(j)]) {
        if (j != i) f(j);
      }
      int d = 0;
      while (d < Dim && k[d] == hi[d]) {
        k[d] = lo[d];
        ++d;
      }
      if (d == Dim) break;
      ++k[d];
    }
  }

  /// Heap memory held [bytes].
  std::size_t memory_bytes() const {
    return head_.capacity() * sizeof(std::int32_t) + (next_.capacity() + previous_.capacity()) * sizeof(std::int32_t) +
           coords_.capacity() * sizeof(Coords);
  }

 private:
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
