#pragma once
/// \file marble_drop.hpp
/// The marble dropped into the elastic net (bonus exercise 2, section 3.7): the run, its momentum
/// and energy ledgers, the bounces, the largest sag and the time to settle.

#include <springs/analysis/static_equilibrium.hpp>
#include <springs/colliders/collider_set.hpp>
#include <springs/colliders/marble_contact.hpp>
#include <springs/energies.hpp>
#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/linear_drag.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/model.hpp>
#include <springs/scenes/net.hpp>
#include <springs/simulation.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>
#include <vector>

namespace springs::experiments {

using MarbleNetModel = Model<3, ForceSet<SpringForce, Gravity, LinearDrag>, ColliderSet<MarbleContact>>;

/// How a drop is run. The step-size fractions are the guard against tunnelling (see
/// tunnelling_time_step and MarbleDrop).
struct MarbleDropSettings {
  IntegratorKind integrator = IntegratorKind::leapfrog;
  double dt = 1e-3;             ///< time step [time]
  double t_end = 20.0;          ///< simulated time [time]
  double sample_interval = 0.005;  ///< time between samples (CSV rows) [time]
  double margin = 0.0;          ///< sideways slack of the contact's lookup box [length]; 0 = 3 spacings
  double max_step_fraction = 0.5;  ///< stop when a contact closes more than this x R in one step
  double settle_band = 0.01;    ///< settled: marble height within this x (drop height + largest sag) of its end value
};

/// Largest dt at which the marble's first impact, at v = sqrt(2 g H) onto the net at rest, closes
/// at most `fraction` x R per step [time]: a particle then enters the sphere by a small part of
/// its radius before the contact pushes it back, so it cannot reach the far side of the centre
/// (where the normal, and the impulse, would flip). Later contacts are slower (the net takes
/// energy); MarbleDrop checks every contact during the run against max_step_fraction.
inline double tunnelling_time_step(const scenes::NetDefinition& d, double fraction = 0.01) {
  const double v = std::sqrt(2.0 * d.g * std::max(d.drop_height, 0.0));
  return v > 0.0 ? fraction * d.marble_radius / v : std::numeric_limits<double>::infinity();
}

/// One sample of the run. Momenta are of the free particles (net and marble); the fixed border
/// takes the rest. Energies use the velocity at the same instant as x.
struct MarbleSample {
  double t = 0.0;             ///< time [time]
  double marble_y = 0.0;      ///< height of the marble's centre [length]
  double marble_vy = 0.0;     ///< its vertical velocity [length/time]
  double lowest_net_y = 0.0;  ///< lowest net particle [length]
  long touching = 0;          ///< net particles inside the marble at the last step
  Energies energies;          ///< kinetic, gravity (potential), spring [energy]
  double damping_loss = 0.0;  ///< energy dissipated by the spring damping and the drag so far [energy]
  double contact_loss = 0.0;  ///< kinetic energy lost in inelastic contacts so far [energy]
  double contact_discretisation = 0.0;  ///< energy the discrete contact added so far (detail::contact_discretisation_energy) [energy]
  Vector3 momentum = Vector3::Zero();         ///< P of the free particles [mass length/time]
  Vector3 gravity_impulse = Vector3::Zero();  ///< J_gravity since t = 0 [mass length/time]
  Vector3 border_impulse = Vector3::Zero();   ///< J_border: springs and contacts at fixed particles [mass length/time]
  Vector3 drag_impulse = Vector3::Zero();     ///< J_drag of the air drag on the free particles [mass length/time]
  Vector3 border_force = Vector3::Zero();     ///< the border's force on the free particles now [force]
  double momentum_residual = 0.0;  ///< |P - P(0) - J_gravity - J_border - J_drag| [mass length/time]

  /// E_k + E_gravity + E_spring + dissipated + lost - added by the discrete contact: the initial
  /// energy, if the books close.
  double energy_balance() const { return energies.total() + damping_loss + contact_loss - contact_discretisation; }
};

/// One bounce: from the first contact of the falling marble after a flight to its last contact
/// before the next flight that ends in a fall.
struct Bounce {
  double impact_time = 0.0;    ///< [time]
  double impact_vy = 0.0;      ///< marble's vertical velocity at the first contact [length/time]
  double takeoff_time = 0.0;   ///< [time]
  double takeoff_vy = 0.0;     ///< at the last contact [length/time]
  double apex_height = 0.0;    ///< highest point of the marble's bottom in the flight after it [length]
  double apparent_restitution() const { return impact_vy < 0.0 ? -takeoff_vy / impact_vy : 0.0; }
};

struct MarbleDropResult {
  RunResult run;
  std::vector<Bounce> bounces;   ///< completed bounces (a flight followed them)
  double largest_sag = 0.0;      ///< -min over samples of the lowest net point [length]
  double largest_sag_time = 0.0; ///< [time]
  double settle_time = std::numeric_limits<double>::quiet_NaN();  ///< NaN: not settled by t_end
  MarbleSample first, last;      ///< samples at t = 0 and at the end
  double max_momentum_residual = 0.0;  ///< max |P - P(0) - J_gravity - J_border| [mass length/time]
  double max_energy_residual = 0.0;    ///< max |balance - balance(0)| [energy]
  double max_step_fraction = 0.0;      ///< max (approach speed) dt / R of any contact
  double max_sideways = 0.0;           ///< max sideways displacement of a net particle seen [length]
  double tail_swing = 0.0;             ///< peak-to-peak marble height over the last 10 % of the run [length]
  long impulses = 0;                   ///< contacts with an impulse
  double wall_seconds = 0.0;
  bool ledger_exact = false;    ///< the integrator's force quadrature is replayed exactly (see below)
};

namespace detail {

/// The damping and drag forces of one force evaluation, per particle [force]: with r = x_a - x_b,
/// the damping part of Eq. (5), -kd (r^ . rdot) r^ on a and the opposite on b, and -c v on every
/// free particle, from the positions x and the velocities v the evaluation used.
inline void dissipative_forces(const Matrix3& x, const Matrix3& v, const ParticleSystem<3>& s,
                               const SpringList& springs, double drag, Matrix3& out) {
  out.setZero();
  for (Index a = 0; a < springs.particle_count(); ++a) {
    for (Index k = springs.offsets[a]; k < springs.offsets[a + 1]; ++k) {
      const double kd = springs.kd[static_cast<std::size_t>(k)];
      if (kd == 0.0) continue;
      const Index b = springs.other[static_cast<std::size_t>(k)];
      const Vector3 r = x.row(a) - x.row(b);
      const Vector3 f = (-kd * r.dot(v.row(a) - v.row(b)) / r.squaredNorm()) * r;
      out.row(a) += f;
      out.row(b) -= f;
    }
  }
  if (drag > 0.0) {
    for (Index p = 0; p < s.size(); ++p) {
      if (!s.is_fixed(p)) out.row(p) -= drag * v.row(p);
    }
  }
}

/// The velocity of one particle at the instant of x (leap-frog keeps v half a step back).
template <class I>
Vector3 synchronized_velocity_of(const ParticleSystem<3>& s, Index i, double dt) {
  if constexpr (std::is_same_v<I, LeapFrog>) {
    return s.v.row(i) + (0.5 * dt * s.inverse_mass[i]) * s.f.row(i);
  } else {
    return s.v.row(i);
  }
}

/// The energy one apply() of the contact added to the ledger's books, beyond the kinetic energy
/// its inelastic impulses removed (which the contact counts itself) [energy]. From the leap-frog
/// step with the contact after the drift (X* = X^n + dt V*, then X^{n+1} = X* + dx and
/// V^{n+1/2} = V* + dv for each moved body), the synchronised energy changes by
///   dE = [work of the trapezoid (F^n + F^{n+1})/2 over X^{n+1} - X^n, the damping's ledger]
///        - sum (F^n + F^{n+1})/2 . dx + sum m (V^{n+1} - V^{n+1/2}) . dv - (contact losses),
/// up to the conservative trapezoid error and a telescoping dt^2 |F|^2 / 8m term. The middle two
/// sums are what this returns: the position correction moving bodies against their forces, and
/// the impulse meeting the half-step velocity offset. Both are of order F u dt per contact (u the
/// approach speed), so they vanish as dt -> 0; for a resting marble (contacts every step) they
/// add energy at a rate first order in dt. Exact for leap-frog; for integrators without the
/// offset (v at the instant of x) the second sum is zero and the first their trapezoid.
template <class I>
double contact_discretisation_energy(const ParticleSystem<3>& s, const std::vector<MarbleContact::Move>& moves,
                                     double dt) {
  double e = 0.0;
  for (const MarbleContact::Move& m : moves) {
    const Vector3 offset = synchronized_velocity_of<I>(s, m.index, dt) - Vector3(s.v.row(m.index));
    e += -0.5 * (m.f + Vector3(s.f.row(m.index))).dot(m.dx) + s.mass[m.index] * offset.dot(m.dv);
  }
  return e;
}

}  // namespace detail

/// The net at rest with the marble resting in it, solved statically (analysis/static_equilibrium),
/// from the flat net with the marble's centre half a radius above it.
inline analysis::StaticEquilibrium static_rest(const scenes::NetDefinition& d) {
  scenes::Net net = scenes::make_net(d);
  net.system.x.row(net.marble) << d.offset_x, 0.5 * d.marble_radius, d.offset_z;
  analysis::StaticEquilibriumSettings st;
  st.g = d.g;
  return analysis::solve_static_equilibrium(net.system, net.springs, net.marble, d.marble_radius, st);
}

/// A built drop: the model with the marble's contact, and the net's layout.
struct MarbleDropScene {
  MarbleNetModel model;
  scenes::Net net;
  std::vector<Index> fixed;  ///< indices of the fixed border particles
};

inline MarbleDropScene make_marble_drop(const scenes::NetDefinition& d, const MarbleDropSettings& settings) {
  MarbleDropScene sc;
  sc.net = scenes::make_net(d);
  MarbleContact contact;
  contact.marble = sc.net.marble;
  contact.radius = d.marble_radius;
  contact.restitution = d.restitution;
  contact.rule = d.contact;
  contact.grid = sc.net.grid;
  contact.margin = settings.margin > 0.0 ? settings.margin : 3.0 * d.spacing;
  SpringForce springs;
  springs.springs = sc.net.springs;
  sc.model.system = sc.net.system;
  sc.model.forces = ForceSet<SpringForce, Gravity, LinearDrag>(springs, Gravity{d.g}, LinearDrag{d.drag});
  sc.model.colliders = ColliderSet<MarbleContact>(contact);
  for (Index p = 0; p < sc.net.net_size(); ++p) {
    if (sc.model.system.is_fixed(p)) sc.fixed.push_back(p);
  }
  return sc;
}

/// Runs the drop with integrator I. The run observes every step (the ledgers need each step's
/// force; this costs O(border + springs) per step, the springs only when kd > 0) and calls
/// `on_sample(sample, system, v_n)` every sample_interval (CSV rows, frames), with v_n the
/// velocity at the instant of x.
///
/// Momentum ledger. With B^n = -sum over fixed particles of their spring force (the reaction of
/// the border on the free particles, measured at the border) and the marble's impulses from
/// fixed particles J_c (MarbleContact::fixed_impulse),
///   P(t) - P(0) = J_gravity + J_border + J_drag,
///   J_gravity = -M_free g t e_y,  J_border = Q[B] + J_c,  J_drag = Q[-c sum_free v],
/// where Q is the integrator's own quadrature of the force over the steps: the trapezoid
/// dt (B^0/2 + B^1 + ... + B^n/2) for leapfrog (with synchronised velocities) and verlet, the
/// left sum dt (B^0 + ... + B^{n-1}) for euler and symplectic-euler. For these the books close
/// to round-off (ledger_exact; verlet only without drag, since its force sees the predictor V*,
/// not the stored v); rk4, forest-ruth and backward-euler weigh forces at stages the
/// observer does not see, and the trapezoid of B then closes them to the method's accuracy.
///
/// Energy ledger: E_k + E_gravity + E_spring + W_damping + W_contacts - E_contact = E(0), with
/// W_damping the work of the damping and drag forces the integrator used, by the trapezoid of
/// the forces of consecutive evaluations over each step's displacement (dissipative_forces),
/// W_contacts the contacts' exact kinetic losses, and E_contact the energy the discrete contact
/// added (contact_discretisation_energy). For leap-frog this is the step's own energy identity:
/// the books close to the conservative trapezoid's error and a bounded dt^2 |F|^2 / 8m, second
/// order in dt; for the other integrators to their accuracy.
///
/// Guards (SimulationError, output so far kept): a non-finite state; a contact that closed more
/// than max_step_fraction x R in one step (tunnelling risk: use a smaller dt); a net particle
/// that moved sideways further than the lookup margin (the contact could miss it); the marble's
/// centre below every net particle near its axis (it went through the net).
template <class I, class OnSample>
MarbleDropResult run_marble_drop(MarbleDropScene& sc, I& integrator, const MarbleDropSettings& settings,
                                 OnSample&& on_sample) {
  auto& model = sc.model;
  auto& s = model.system;
  auto& contact = model.colliders.get<MarbleContact>();
  const double dt = settings.dt;
  const double g = model.forces.get<Gravity>().g;
  const SpringList& springs = model.forces.get<SpringForce>().springs;
  const NetGrid grid = sc.net.grid;
  const Index marble = sc.net.marble;
  const double radius = contact.radius;
  const bool trapezoid = !(std::is_same_v<I, ExplicitEuler> || std::is_same_v<I, SymplecticEuler>);

  MarbleDropResult result;
  result.ledger_exact = std::is_same_v<I, LeapFrog> || std::is_same_v<I, ExplicitEuler> ||
                        std::is_same_v<I, SymplecticEuler> ||
                        (std::is_same_v<I, VelocityVerlet> && model.forces.get<LinearDrag>().coefficient == 0.0);
  double free_mass = 0.0;
  for (Index p = 0; p < s.size(); ++p) {
    if (!s.is_fixed(p)) free_mass += s.mass[p];
  }
  const auto border_force = [&] {
    Vector3 b = Vector3::Zero();
    for (Index p : sc.fixed) b -= s.f.row(p) + Vector3(0.0, g * s.mass[p], 0.0);  // f_spring = f + m g e_y
    return b;
  };
  const bool damped = std::any_of(springs.kd.begin(), springs.kd.end(), [](double k) { return k > 0.0; });
  contact.reserve_moves();

  const long steps = static_cast<long>(std::llround(settings.t_end / dt));
  const long every = std::max<long>(1, static_cast<long>(std::llround(settings.sample_interval / dt)));
  Matrix3 v_n = s.v;
  Vector3 border_spring_impulse = Vector3::Zero(), drag_impulse = Vector3::Zero();
  Vector3 b_prev = Vector3::Zero(), d_prev = Vector3::Zero();
  const double drag = model.forces.get<LinearDrag>().coefficient;
  // -c sum of the free particles' velocity `vel`: the one the last force evaluation used (s.v
  // after a step; V^0 at the start, which leap-frog's start() has already moved half a step back).
  const auto drag_force = [&](const Matrix3& vel) {
    Vector3 f = Vector3::Zero();
    if (drag == 0.0) return f;
    for (Index p = 0; p < s.size(); ++p) {
      if (!s.is_fixed(p)) f -= drag * vel.row(p);
    }
    return f;
  };
  double damping_loss = 0.0, contact_discretisation = 0.0;
  // The damping and drag forces of the last evaluation and of this one, and the positions of the
  // last (trapezoid rule of the damping work); sized here, so the steps do not allocate.
  Matrix3 x_prev = s.x, f_dissipative_prev = Matrix3::Zero(s.size(), 3), f_dissipative = f_dissipative_prev;
  Vector3 p0 = Vector3::Zero();
  double balance0 = 0.0;
  std::vector<double> sample_t, sample_y;
  sample_t.reserve(static_cast<std::size_t>(steps / every + 2));
  sample_y.reserve(sample_t.capacity());

  // Bounce detection: a flight is a run of steps with no particle inside the marble lasting at
  // least flight_min; a bounce is the contact phase between two flights.
  const double flight_min = std::max(20.0 * dt, 0.01);
  bool in_contact = false, bounce_open = false;
  Bounce current;
  result.bounces.reserve(64);

  auto sample = [&](double t) {
    integrator.synchronized_velocity(s, dt, v_n);
    MarbleSample m;
    m.t = t;
    m.marble_y = s.x(marble, 1);
    m.marble_vy = v_n(marble, 1);
    m.lowest_net_y = s.x.col(1).head(sc.net.net_size()).minCoeff();
    m.touching = contact.touching;
    m.energies = model.energies(v_n);
    m.damping_loss = damping_loss;
    m.contact_loss = contact.energy_lost;
    m.contact_discretisation = contact_discretisation;
    for (Index p = 0; p < s.size(); ++p) {
      if (!s.is_fixed(p)) m.momentum += s.mass[p] * v_n.row(p);
    }
    m.gravity_impulse = Vector3(0.0, -free_mass * g * t, 0.0);
    const Vector3 b = border_force();
    m.border_force = b;
    m.border_impulse = border_spring_impulse + contact.fixed_impulse;
    m.drag_impulse = drag_impulse;
    return m;
  };
  auto check = [&](long step, double t, const MarbleSample& m) {
    result.max_momentum_residual = std::max(result.max_momentum_residual, m.momentum_residual);
    result.max_energy_residual = std::max(result.max_energy_residual, std::abs(m.energy_balance() - balance0));
    if (-m.lowest_net_y > result.largest_sag) {
      result.largest_sag = -m.lowest_net_y;
      result.largest_sag_time = t;
    }
    double sideways = 0.0;
    for (Index k = 0; k < grid.nz; ++k) {
      for (Index i = 0; i < grid.nx; ++i) {
        const Index p = grid.index(i, k);
        const double dx = s.x(p, 0) - (grid.x0 + grid.spacing * static_cast<double>(i));
        const double dz = s.x(p, 2) - (grid.z0 + grid.spacing * static_cast<double>(k));
        sideways = std::max(sideways, std::hypot(dx, dz));
      }
    }
    result.max_sideways = std::max(result.max_sideways, sideways);
    if (sideways > contact.margin) {
      std::ostringstream msg;
      msg << "at step " << step << " (t = " << t << ") a net particle moved " << sideways
          << " sideways, beyond the contact lookup margin " << contact.margin
          << "; likely cause: a net far softer than the marble's weight (raise ks or the pre-tension)";
      throw SimulationError(step, t, -1, msg.str());
    }
    // Through the net: every particle within one spacing of the marble's vertical axis is above
    // its centre (resting or bouncing, the particles under it are below the centre).
    Index i_lo, i_hi, k_lo, k_hi;
    contact.lookup_box(s, i_lo, i_hi, k_lo, k_hi);
    bool near = false, below = false;
    for (Index k = k_lo; k <= k_hi; ++k) {
      for (Index i = i_lo; i <= i_hi; ++i) {
        const Index p = grid.index(i, k);
        if (std::hypot(s.x(p, 0) - s.x(marble, 0), s.x(p, 2) - s.x(marble, 2)) > grid.spacing) continue;
        near = true;
        below = below || s.x(p, 1) < s.x(marble, 1);
      }
    }
    if (near && !below) {
      std::ostringstream msg;
      msg << "at step " << step << " (t = " << t << ") the marble went through the net; likely cause: dt too large "
          << "for its speed, or a marble small against the spacing";
      throw SimulationError(step, t, marble, msg.str());
    }
  };

  RunSettings rs;
  rs.dt = dt;
  rs.steps = steps;
  rs.sample_every = 1;
  const auto wall_start = std::chrono::steady_clock::now();
  result.run = run(model, integrator, rs, [&](long step, double t) {
    const Vector3 b = border_force();
    if (step > 0) {
      border_spring_impulse += trapezoid ? Vector3(0.5 * dt * (b_prev + b)) : Vector3(dt * b_prev);
    }
    b_prev = b;
    if (step == 0) integrator.synchronized_velocity(s, dt, v_n);
    const Vector3 df = drag_force(step == 0 ? v_n : s.v);
    if (step > 0) drag_impulse += trapezoid ? Vector3(0.5 * dt * (d_prev + df)) : Vector3(dt * d_prev);
    d_prev = df;
    if (damped || drag > 0.0) {
      detail::dissipative_forces(s.x, step == 0 ? v_n : s.v, s, springs, drag, f_dissipative);
      // Dissipated = -(work of the damping and drag): -(F_d^n + F_d^{n+1})/2 . (X^{n+1} - X^n).
      if (step > 0) damping_loss -= 0.5 * ((f_dissipative_prev + f_dissipative).cwiseProduct(s.x - x_prev)).sum();
      x_prev = s.x;
      f_dissipative_prev.swap(f_dissipative);
    }
    if (step > 0) contact_discretisation += detail::contact_discretisation_energy<I>(s, contact.moves, dt);
    if (contact.max_step_fraction > settings.max_step_fraction) {
      std::ostringstream msg;
      msg << "at step " << step << " (t = " << t << ") a contact closed " << contact.max_step_fraction
          << " x R in one step (limit " << settings.max_step_fraction
          << "); a particle could pass through the marble: use a smaller --dt";
      throw SimulationError(step, t, marble, msg.str());
    }
    // Bounces, from the marble's synchronised velocity. A contact that begins while the marble
    // falls after a flight opens a bounce and closes the one before it; one that begins while it
    // still rises (the net catching up with it) continues the current bounce.
    const double vy = detail::synchronized_velocity_of<I>(s, marble, dt)[1];
    const double bottom = s.x(marble, 1) - radius;
    if (contact.touching > 0) {
      if (!in_contact) {
        // A bounce closes only once the marble has left it upwards (take-off vy > 0): a graze
        // while it still falls belongs to the same bounce.
        if (!bounce_open || (vy < 0.0 && current.takeoff_vy > 0.0)) {
          if (bounce_open) result.bounces.push_back(current);
          current = Bounce{};
          current.impact_time = t;
          current.impact_vy = vy;
          bounce_open = true;
        }
        in_contact = true;
      }
      current.takeoff_time = t;
      current.takeoff_vy = vy;
      current.apex_height = bottom;
    } else if (in_contact && t - current.takeoff_time >= flight_min) {
      in_contact = false;
    }
    if (bounce_open && contact.touching == 0) current.apex_height = std::max(current.apex_height, bottom);
    if (step == 0 || step % every == 0 || step == steps) {
      MarbleSample m = sample(t);
      if (step == 0) {
        p0 = m.momentum;
        balance0 = m.energy_balance();
      }
      m.momentum_residual = (m.momentum - p0 - m.gravity_impulse - m.border_impulse - m.drag_impulse).norm();
      if (step == 0) result.first = m;
      check(step, t, m);
      sample_t.push_back(t);
      sample_y.push_back(m.marble_y);
      result.last = m;
      on_sample(m, static_cast<const ParticleSystem<3>&>(s), static_cast<const Matrix3&>(v_n));
    }
    return true;
  });
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  // The last bounce counts if the marble took off from it and reached its apex (vy <= 0 again).
  if (bounce_open && !in_contact && current.takeoff_vy > 0.0 && result.last.marble_vy <= 0.0) {
    result.bounces.push_back(current);
  }
  result.max_step_fraction = contact.max_step_fraction;
  result.impulses = contact.impulses;
  // Settled: the last time the marble was outside the band about its final height.
  const double band = settings.settle_band * (result.first.marble_y - radius + result.largest_sag);
  const double y_end = sample_y.empty() ? 0.0 : sample_y.back();
  double settle = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = sample_y.size(); k-- > 0;) {
    if (std::abs(sample_y[k] - y_end) > band) {
      settle = sample_t[k];
      break;
    }
  }
  double lo = y_end, hi = y_end;
  for (std::size_t k = 0; k < sample_y.size(); ++k) {
    if (sample_t[k] < 0.9 * result.run.time) continue;
    lo = std::min(lo, sample_y[k]);
    hi = std::max(hi, sample_y[k]);
  }
  result.tail_swing = hi - lo;
  // Settled only if it stayed in the band for at least the last 10 % of the run.
  if (!std::isnan(settle) && settle > 0.9 * result.run.time) settle = std::numeric_limits<double>::quiet_NaN();
  result.settle_time = settle;
  return result;
}

}  // namespace springs::experiments
