#pragma once
/// \file hard_sphere_gas.hpp
/// HardSphereGas<Dim>: the event-driven driver of a gas of elastic hard spheres in a box
/// (bonus exercise 3, section 3.8). Between collisions nothing acts, so every sphere flies
/// straight and the exact method jumps from one contact to the next: there is no time step.
/// SI units throughout this scene: m, s, kg, J.
///
/// How it works (after Lubachevsky's one-event-per-particle scheme, as in most event-driven MD):
/// - Every particle stores its position at its own last-update time t_i ("delayed states"), so an
///   event touches only the particles in it; its position at time t is x_i + v_i (t - t_i).
/// - Every particle holds one scheduled event, the earliest of: a contact with a sphere in its
///   own or an adjacent cell of a CellList, a contact with one of the 2 Dim walls, or the crossing
///   into the next cell. An EventQueue (binary heap over particles) gives the earliest: O(log N).
/// - A pair event records the partner's collision counter; when the partner has collided since,
///   the event is stale and the particle's event is recomputed instead (invalidation counters).
///   Every particle that changes velocity rescans its neighbours, so the earliest true event is
///   always in some particle's slot.
/// Memory is O(N), and after construction no event allocates.

#include <springs/event_driven/box.hpp>
#include <springs/event_driven/cell_list.hpp>
#include <springs/event_driven/collision_time.hpp>
#include <springs/event_driven/event_queue.hpp>
#include <springs/particle_system.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace springs::event_driven {

enum class EventKind : std::uint8_t {
  none,  ///< nothing ahead (a particle at rest in a static box)
  pair,  ///< two spheres touch
  wall,  ///< a sphere touches a wall
  cell,  ///< a centre crosses into the next cell (bookkeeping, no physics)
  stale  ///< a scheduled pair event whose partner had collided since; only rescheduled
};

/// One processed event: its time [s], kind, the particle, and the partner (pair), wall index
/// k = 2 axis + (0 lower | 1 upper) (wall) or axis (cell).
struct Event {
  double time = 0.0;
  EventKind kind = EventKind::none;
  std::int32_t particle = -1;
  std::int32_t other = -1;
};

/// Running totals, from the start of the run.
template <int Dim>
struct GasTally {
  std::int64_t pair_collisions = 0;
  std::int64_t wall_collisions = 0;
  std::int64_t cell_crossings = 0;
  std::int64_t stale_events = 0;
  std::array<double, 2 * Dim> wall_impulse{};  ///< momentum delivered to each wall along its outward normal [kg m/s]
  std::array<double, 2 * Dim> wall_work{};     ///< work each wall did on the gas [J] (0 for static walls)
  double pair_virial = 0.0;                    ///< sum over pair collisions of r_ij . J_i [kg m^2/s] (J_i the impulse on i)
  std::int64_t events() const { return pair_collisions + wall_collisions + cell_crossings + stale_events; }
};

template <int Dim>
class HardSphereGas {
 public:
  using VectorType = Vector<Dim>;
  using MatrixType = Matrix<Dim>;

  /// A gas of the spheres in `system` (positions and velocities at time t0, per-particle masses),
  /// each of radius `radius` [m], in `box`. Throws std::invalid_argument when a sphere pokes
  /// through a wall or two spheres overlap at t0.
  HardSphereGas(ParticleSystem<Dim> system, double radius, const Box<Dim>& box, double t0 = 0.0)
      : system_(std::move(system)), radius_(radius), sigma_(2.0 * radius), box_(box), time_(t0) {
    if (!(radius > 0.0) || !std::isfinite(radius)) {
      throw std::invalid_argument("HardSphereGas: the radius must be positive, got " + std::to_string(radius));
    }
    const auto n = static_cast<std::int32_t>(system_.size());
    if (system_.first_non_finite() >= 0) throw std::invalid_argument("HardSphereGas: non-finite position or velocity");
    for (std::int32_t i = 0; i < n; ++i) {
      for (int d = 0; d < Dim; ++d) {
        const double x = system_.x(i, d);
        if (x - radius < box_.lower_at(d, t0) || x + radius > box_.upper_at(d, t0)) {
          throw std::invalid_argument("HardSphereGas: sphere " + std::to_string(i) + " is not inside the box at the start");
        }
      }
    }
    local_time_.assign(static_cast<std::size_t>(n), t0);
    counter_.assign(static_cast<std::size_t>(n), 0);
    kind_.assign(static_cast<std::size_t>(n), EventKind::none);
    partner_.assign(static_cast<std::size_t>(n), -1);
    partner_counter_.assign(static_cast<std::size_t>(n), 0);
    // The cells cover the box at the start and are at least one contact distance wide (plus a
    // relative 1e-9 so that round-off never makes them narrower), about one particle per cell.
    // Spheres that a growing box lets past the grid stay in its edge cells, which is still correct.
    VectorType lower, upper;
    for (int d = 0; d < Dim; ++d) {
      lower[d] = box_.lower_at(d, t0);
      upper[d] = box_.upper_at(d, t0);
    }
    cells_ = CellList<Dim>(lower, upper, sigma_ * (1.0 + 1e-9), std::max<std::int64_t>(n, 1), n);
    for (std::int32_t i = 0; i < n; ++i) cells_.insert(i, cells_.cell_of(system_.x.row(i)));
    for (std::int32_t i = 0; i < n; ++i) {
      cells_.for_each_neighbour(i, [&](std::int32_t j) {
        if ((system_.x.row(i) - system_.x.row(j)).squaredNorm() < sigma_ * sigma_) {
          throw std::invalid_argument("HardSphereGas: spheres " + std::to_string(std::min(i, j)) + " and " +
                                      std::to_string(std::max(i, j)) + " overlap at the start");
        }
      });
    }
    queue_.reset(n);
    for (std::int32_t i = 0; i < n; ++i) queue_.set_key(i, schedule(i));
    queue_.rebuild();
  }

  std::int32_t size() const { return static_cast<std::int32_t>(system_.size()); }
  double radius() const { return radius_; }
  double time() const { return time_; }
  const Box<Dim>& box() const { return box_; }
  const GasTally<Dim>& tally() const { return tally_; }
  const CellList<Dim>& cells() const { return cells_; }

  /// The state. Positions are at each particle's own last-update time; call synchronize() first
  /// to have them all at time(). Velocities and masses are always current.
  const ParticleSystem<Dim>& system() const { return system_; }

  /// Position of particle i at time() [m].
  VectorType position(std::int32_t i) const {
    return system_.x.row(i) + system_.v.row(i) * (time_ - local_time_[static_cast<std::size_t>(i)]);
  }

  /// Every position at time() into `out` (resized once) [m].
  void positions(MatrixType& out) const {
    out.resize(system_.size(), Dim);
    for (std::int32_t i = 0; i < size(); ++i) out.row(i) = position(i);
  }

  /// Moves every stored position to time(): O(N). Changes nothing physical.
  void synchronize() {
    for (std::int32_t i = 0; i < size(); ++i) advance_particle(i);
  }

  /// Total kinetic energy  E_k = sum m v^2 / 2  [J]: O(N).
  double kinetic_energy() const {
    double e = 0.0;
    for (std::int32_t i = 0; i < size(); ++i) e += system_.mass[i] * system_.v.row(i).squaredNorm();
    return 0.5 * e;
  }

  /// Time of the next scheduled queue entry [s] (may be stale or a cell crossing).
  double next_event_time() const { return size() > 0 ? queue_.top_key() : never; }

  /// Processes the earliest queue entry, whatever its kind, and returns it.
  Event process_next() {
    const std::int32_t i = queue_.top();
    Event e{queue_.top_key(), kind_[static_cast<std::size_t>(i)], i, partner_[static_cast<std::size_t>(i)]};
    if (e.kind == EventKind::none) return e;  // nothing will ever happen
    time_ = e.time;
    switch (e.kind) {
      case EventKind::pair: {
        const std::int32_t j = e.other;
        if (counter_[static_cast<std::size_t>(j)] != partner_counter_[static_cast<std::size_t>(i)]) {
          e.kind = EventKind::stale;
          ++tally_.stale_events;
          queue_.update(i, schedule(i));
          break;
        }
        collide_pair(i, j);
        queue_.update(i, schedule(i));
        queue_.update(j, schedule(j));
        break;
      }
      case EventKind::wall:
        collide_wall(i, e.other);
        queue_.update(i, schedule(i));
        break;
      case EventKind::cell: {
        const int d = e.other;
        cells_.shift(i, d, system_.v(i, d) > 0.0 ? 1 : -1);
        ++tally_.cell_crossings;
        queue_.update(i, schedule(i));
        break;
      }
      default: break;
    }
    return e;
  }

  /// Processes queue entries up to and including the next pair or wall collision; returns it
  /// (kind none if nothing will ever collide).
  Event next_collision() {
    for (;;) {
      const Event e = process_next();
      if (e.kind == EventKind::pair || e.kind == EventKind::wall || e.kind == EventKind::none) return e;
    }
  }

  /// Processes every event up to time t [s] and sets time() = t. Returns the events processed.
  std::int64_t advance_to(double t) {
    std::int64_t count = 0;
    while (size() > 0 && queue_.top_key() <= t) {
      if (process_next().kind == EventKind::none) break;
      ++count;
    }
    time_ = std::max(time_, t);
    return count;
  }

  /// Heap memory held by the driver, state included [bytes].
  std::size_t memory_bytes() const {
    const std::size_t n = static_cast<std::size_t>(size());
    return n * (3 * Dim + 2) * sizeof(double)  // x, v, f, mass, inverse mass
           + local_time_.capacity() * sizeof(double) + counter_.capacity() * sizeof(std::uint32_t) +
           kind_.capacity() * sizeof(EventKind) + partner_.capacity() * sizeof(std::int32_t) +
           partner_counter_.capacity() * sizeof(std::uint32_t) + n * (2 * sizeof(std::int32_t) + sizeof(double)) +
           cells_.memory_bytes();
  }

 private:
  void advance_particle(std::int32_t i) {
    double& ti = local_time_[static_cast<std::size_t>(i)];
    if (ti != time_) {
      system_.x.row(i) += system_.v.row(i) * (time_ - ti);
      ti = time_;
    }
  }

  /// Elastic pair collision at time(): the normal components exchange (collision_time.hpp).
  void collide_pair(std::int32_t i, std::int32_t j) {
    advance_particle(i);
    advance_particle(j);
    const VectorType dr = system_.x.row(i) - system_.x.row(j);
    const VectorType n = dr / dr.norm();
    const VectorType dv = system_.v.row(i) - system_.v.row(j);
    const VectorType impulse = elastic_pair_impulse<Dim>(n, dv, system_.mass[i], system_.mass[j]);
    system_.v.row(i) += impulse * system_.inverse_mass[i];
    system_.v.row(j) -= impulse * system_.inverse_mass[j];
    tally_.pair_virial += dr.dot(impulse);
    ++tally_.pair_collisions;
    ++counter_[static_cast<std::size_t>(i)];
    ++counter_[static_cast<std::size_t>(j)];
  }

  /// Reflection off wall k moving at w: v_perp -> 2 w - v_perp (collision_time.hpp).
  void collide_wall(std::int32_t i, int k) {
    advance_particle(i);
    const int d = k / 2;
    const double w = box_.wall_velocity(k);
    const double before = system_.v(i, d);
    const double after = reflect_off_moving_wall(before, w);
    const double m = system_.mass[i];
    system_.v(i, d) = after;
    // Outward normal: -e_d for the lower wall, +e_d for the upper one.
    tally_.wall_impulse[static_cast<std::size_t>(k)] += (k % 2 ? 1.0 : -1.0) * m * (before - after);
    tally_.wall_work[static_cast<std::size_t>(k)] += 0.5 * m * (after * after - before * before);
    ++tally_.wall_collisions;
    ++counter_[static_cast<std::size_t>(i)];
  }

  /// Finds particle i's earliest event from time(), stores its kind and partner, returns its time.
  double schedule(std::int32_t i) {
    const auto s = static_cast<std::size_t>(i);
    const VectorType x = position(i);
    const VectorType v = system_.v.row(i);
    double best = never;
    EventKind kind = EventKind::none;
    std::int32_t other = -1;
    for (int d = 0; d < Dim; ++d) {
      // The centre reaches the lower wall at lower_d + r and the upper one at upper_d - r.
      const double t_lower = plane_contact_time(x[d] - (box_.lower_at(d, time_) + radius_), box_.lower_velocity[d] - v[d]);
      const double t_upper = plane_contact_time(box_.upper_at(d, time_) - radius_ - x[d], v[d] - box_.upper_velocity[d]);
      if (t_lower < best) best = t_lower, kind = EventKind::wall, other = 2 * d;
      if (t_upper < best) best = t_upper, kind = EventKind::wall, other = 2 * d + 1;
      const auto c = cells_.coords(i)[static_cast<std::size_t>(d)];
      double t_cell = never;
      if (v[d] > 0.0 && c + 1 < cells_.cells_per_axis(d)) {
        t_cell = std::max(0.0, (cells_.cell_upper(i, d) - x[d]) / v[d]);
      } else if (v[d] < 0.0 && c > 0) {
        t_cell = std::max(0.0, (cells_.cell_lower(i, d) - x[d]) / v[d]);
      }
      if (t_cell < best) best = t_cell, kind = EventKind::cell, other = d;
    }
    cells_.for_each_neighbour(i, [&](std::int32_t j) {
      const double t = pair_contact_time<Dim>(x - position(j), v - system_.v.row(j), sigma_);
      if (t < best) best = t, kind = EventKind::pair, other = j;
    });
    kind_[s] = kind;
    partner_[s] = other;
    if (kind == EventKind::pair) partner_counter_[s] = counter_[static_cast<std::size_t>(other)];
    return time_ + best;
  }

  ParticleSystem<Dim> system_;
  double radius_;
  double sigma_;  ///< contact distance 2 r [m]
  Box<Dim> box_;
  double time_;
  std::vector<double> local_time_;             ///< time of each stored position [s]
  std::vector<std::uint32_t> counter_;         ///< collisions of each particle (invalidates partners' events)
  std::vector<EventKind> kind_;                ///< kind of each particle's scheduled event
  std::vector<std::int32_t> partner_;          ///< its partner, wall or axis
  std::vector<std::uint32_t> partner_counter_; ///< the partner's counter when scheduled
  CellList<Dim> cells_;
  EventQueue queue_;
  GasTally<Dim> tally_;
};

}  // namespace springs::event_driven
