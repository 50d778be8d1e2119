#pragma once
/// \file marble_drop.hpp
/// The marble dropped into the elastic net (bonus exercise 2, section 3.7): the run, its momentum
/// and energy ledgers, the bounces, the largest sag and the time to settle.

#include <springs/analysis/static_equilibrium.hpp>
#include <springs/analysis/step_halving.hpp>
#include <springs/colliders/marble_contact.hpp>
#include <springs/energies.hpp>
#include <springs/energy_ledger.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/linear_drag.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/integrators/integrator.hpp>
#include <springs/scenes/marble_net.hpp>
#include <springs/scenes/net.hpp>
#include <springs/simulation.hpp>
#include <springs/stability.hpp>
#include <springs/time_step.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace springs::experiments {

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
  double drift_tolerance = default_drift_tolerance;   ///< relative energy drift the ledger allows (EnergyLedger) [1]
  bool stop_on_drift = false;      ///< end the drop at the first sample beyond drift_tolerance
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
  double largest_sag = 0.0;      ///< -min of the lowest net point, the samples' minimum refined by a parabola [length]
  double largest_sag_time = 0.0; ///< [time]
  double final_sag_swing = 0.0;  ///< peak-to-peak sag over the last 10 % of the run [length]
  double settle_time = std::numeric_limits<double>::quiet_NaN();  ///< NaN: not settled by t_end
  MarbleSample first, last;      ///< samples at t = 0 and at the end
  double max_momentum_residual = 0.0;  ///< max |P - P(0) - J_gravity - J_border| [mass length/time]
  double max_energy_residual = 0.0;    ///< max |balance - balance(0)| [energy]
  double max_step_fraction = 0.0;      ///< max (approach speed) dt / R of any contact
  double max_sideways = 0.0;           ///< max sideways displacement of a net particle seen [length]
  double tail_swing = 0.0;             ///< peak-to-peak marble height over the last 10 % of the run [length]
  long impulses = 0;                   ///< contacts with an impulse
  long contact_fallbacks = 0;          ///< contacts the rule handed to a simpler one (MarbleContact::fallbacks)
  ContactRule contact_rule = ContactRule::mirror;  ///< the contact's rule
  double wall_seconds = 0.0;
  bool ledger_exact = false;    ///< the integrator's force quadrature is replayed exactly (see below)
  /// The energy books at every sample: E(t) + damping and drag work + inelastic losses - E(0),
  /// without the discrete contact's own energy (E_contact), which is what a drift is made of.
  EnergyLedger energy;
  bool drifted = false;         ///< the drop was ended at the ledger's first crossing (stop_on_drift)
};

namespace detail {

/// The vertex (t, y) of the parabola through three points t0 < t1 < t2 whose middle one is the
/// lowest, if the parabola opens upwards and its vertex lies between t0 and t2 [time, length].
inline std::optional<std::pair<double, double>> parabola_vertex(double t0, double y0, double t1, double y1, double t2,
                                                                double y2) {
  const double s01 = (y1 - y0) / (t1 - t0), s12 = (y2 - y1) / (t2 - t1);
  const double a = (s12 - s01) / (t2 - t0);  // y = y1 + b (t - t1) + a (t - t1)^2
  if (!(a > 0.0)) return std::nullopt;
  const double b = s01 + a * (t1 - t0);
  const double t = t1 - b / (2.0 * a);
  if (!(t >= t0 && t <= t2)) return std::nullopt;
  return std::make_pair(t, y1 - b * b / (4.0 * a));
}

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

/// The velocity of one particle at the instant of x (an integrator with velocity_at_half_steps,
/// leap-frog, keeps v half a step back).
template <class I>
Vector3 synchronized_velocity_of(const ParticleSystem<3>& s, Index i, double dt) {
  if constexpr (I::velocity_at_half_steps) {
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

/// The drop's scene (scenes/marble_net.hpp), with the contact's lookup margin of `settings`.
inline scenes::MarbleNetScene make_marble_drop(const scenes::NetDefinition& d, const MarbleDropSettings& settings) {
  return scenes::make_marble_net(d, settings.margin);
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
/// where Q is the integrator's own quadrature of the force over the steps, as it states it
/// (I::force_quadrature, integrators/force_quadrature.hpp): the trapezoid
/// dt (B^0/2 + B^1 + ... + B^n/2) for leapfrog (with synchronised velocities) and verlet, the
/// left sum dt (B^0 + ... + B^{n-1}) for euler and symplectic-euler. For these the books close
/// to round-off (ledger_exact; verlet only without drag, since its force sees the predictor V*,
/// not the stored v); rk4, forest-ruth and backward-euler weigh forces at stages the
/// observer does not see, and the trapezoid of B then closes them to the method's accuracy. So
/// does leap-frog under the split-step rule (the default), whose split steps evaluate the force
/// at contact instants: the step-end trapezoid misses B's change within those steps, second
/// order in dt per split step (measured on the default drop: 7.7e-5 of M g t over 20 s).
///
/// Energy ledger: E_k + E_gravity + E_spring + W_damping + W_contacts - E_contact = E(0), with
/// W_damping the work of the damping and drag forces the integrator used, by the trapezoid of
/// the forces of consecutive evaluations over each step's displacement (dissipative_forces),
/// W_contacts the contacts' exact kinetic losses, and E_contact the energy the discrete contact
/// added (contact_discretisation_energy). For leap-frog this is the step's own energy identity:
/// the books close to the conservative trapezoid's error and a bounded dt^2 |F|^2 / 8m, second
/// order in dt; for the other integrators to their accuracy.
///
/// The drift check (EnergyLedger, result.energy), at every sample: E_k + E_gravity + E_spring +
/// W_damping + W_contacts - E(0), the same books without E_contact, so that a contact rule that
/// adds energy shows as a drift; with stop_on_drift the run ends at its first crossing of
/// drift_tolerance.
///
/// Guards (SimulationError, output so far kept): a non-finite state; a contact that closed more
/// than max_step_fraction x R in one step (tunnelling risk: use a smaller dt); a net particle
/// that moved sideways further than the lookup margin (the contact could miss it); the marble's
/// centre below every net particle near its axis (it went through the net).
template <class I, class OnSample>
MarbleDropResult run_marble_drop(scenes::MarbleNetScene& sc, I& integrator, const MarbleDropSettings& settings,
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
  constexpr ForceQuadrature quadrature = I::force_quadrature;
  const bool trapezoid = quadrature != ForceQuadrature::left_sum;

  MarbleDropResult result;
  result.energy = EnergyLedger(settings.drift_tolerance, model.forces.get<LinearDrag>().coefficient > 0.0 ||
                                                             contact.restitution < 1.0 ||
                                                             std::any_of(springs.kd.begin(), springs.kd.end(),
                                                                         [](double k) { return k > 0.0; }));
  double dissipated_booked = 0.0;  // damping, drag and inelastic losses fed to result.energy so far
  // A split step (leap-frog under the split-step rule) evaluates forces at contact instants the
  // observer does not see: its quadrature of the border's force is not the step-end trapezoid.
  const bool split = std::is_same_v<I, LeapFrog> && contact.splits_steps();
  result.ledger_exact = !split && (quadrature == ForceQuadrature::left_sum || quadrature == ForceQuadrature::trapezoid ||
                                   (quadrature == ForceQuadrature::trapezoid_predicted &&
                                    model.forces.get<LinearDrag>().coefficient == 0.0));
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

  const long steps = step_count(settings.t_end, dt, "--t-end");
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
  std::vector<double> sample_t, sample_y, sample_low;
  sample_t.reserve(static_cast<std::size_t>(steps / every + 2));
  sample_y.reserve(sample_t.capacity());
  sample_low.reserve(sample_t.capacity());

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
        result.energy.start(t, m.energies.total());
      } else {
        result.energy.add_dissipated(m.damping_loss + m.contact_loss - dissipated_booked);
        result.energy.record(t, m.energies.total());
      }
      dissipated_booked = m.damping_loss + m.contact_loss;
      m.momentum_residual = (m.momentum - p0 - m.gravity_impulse - m.border_impulse - m.drag_impulse).norm();
      if (step == 0) result.first = m;
      check(step, t, m);
      sample_t.push_back(t);
      sample_y.push_back(m.marble_y);
      sample_low.push_back(m.lowest_net_y);
      result.last = m;
      on_sample(m, static_cast<const ParticleSystem<3>&>(s), static_cast<const Matrix3&>(v_n));
      if (settings.stop_on_drift && !result.energy.kept()) {
        result.drifted = true;
        return false;
      }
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
  result.contact_fallbacks = contact.fallbacks;
  result.contact_rule = contact.rule;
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
  double low_lo = result.last.lowest_net_y, low_hi = low_lo;
  for (std::size_t k = 0; k < sample_low.size(); ++k) {
    if (sample_t[k] < 0.9 * result.run.time) continue;
    low_lo = std::min(low_lo, sample_low[k]);
    low_hi = std::max(low_hi, sample_low[k]);
  }
  result.final_sag_swing = low_hi - low_lo;
  // The deepest sample, refined: the vertex of the parabola through it and its neighbours (the
  // sampled minimum alone is late or early by up to half a sample interval, an error of order
  // a (interval/2)^2 / 2 in the sag; the parabola's is third order in the interval).
  const auto deepest = std::min_element(sample_low.begin(), sample_low.end());
  if (deepest != sample_low.end() && deepest != sample_low.begin() && deepest + 1 != sample_low.end()) {
    const std::size_t k = static_cast<std::size_t>(deepest - sample_low.begin());
    const auto vertex = detail::parabola_vertex(sample_t[k - 1], sample_low[k - 1], sample_t[k], sample_low[k],
                                                sample_t[k + 1], sample_low[k + 1]);
    if (vertex) {
      result.largest_sag_time = vertex->first;
      result.largest_sag = -vertex->second;
    }
  }
  // Settled only if it stayed in the band for at least the last 10 % of the run.
  if (!std::isnan(settle) && settle > 0.9 * result.run.time) settle = std::numeric_limits<double>::quiet_NaN();
  result.settle_time = settle;
  return result;
}

// ---- The drop as the exercise runs it: the time step, the run, the comparison at rest ----------

/// The drop's time step: the springs' stability limit (plan_time_step), then the no-tunnelling
/// limit of the first impact.
struct MarbleDropPlan {
  TimeStepPlan step;
  double no_tunnelling_limit = 0.0;  ///< dt at which the first impact closes 10 % of R per step [time]
  double no_tunnelling_auto = 0.0;   ///< 1 % of R per step, what --dt auto keeps to [time]
};

/// Plans the step of `scene` for `request` (its duration the run's): --dt auto takes the lower of
/// the stability and the no-tunnelling choices; a given dt above the no-tunnelling limit is
/// refused (std::invalid_argument, exit 2 in the apps) unless forced.
inline MarbleDropPlan plan_marble_drop(const scenes::MarbleNetScene& scene, const scenes::NetDefinition& d,
                                       IntegratorKind kind, const TimeStepRequest& request) {
  MarbleDropPlan p;
  p.step = plan_time_step(kind, estimate_stability(scene.model.system, scene.net.springs), request);
  p.no_tunnelling_auto = tunnelling_time_step(d);        // 1 % of R per step
  p.no_tunnelling_limit = tunnelling_time_step(d, 0.1);  // 10 % of R per step
  if (p.step.automatic && p.step.dt > p.no_tunnelling_auto) {
    p.step.dt = p.step.dt_used = p.no_tunnelling_auto;
    if (request.duration > 0.0) {
      p.step.steps = p.step.integrator_steps = step_count(request.duration, p.step.dt, request.duration_option);
    }
  } else if (!p.step.automatic && p.step.dt > p.no_tunnelling_limit && !request.force) {
    std::ostringstream msg;
    msg << "--dt " << request.dt << " lets the first impact (speed " << std::sqrt(2.0 * d.g * d.drop_height)
        << ") close more than 10 % of the marble radius per step (limit " << p.no_tunnelling_limit
        << "), so net particles could pass through the marble; use --dt auto, a smaller --dt, or --force";
    throw std::invalid_argument(msg.str());
  }
  return p;
}

/// The dynamics' rest against the static equilibrium.
struct RestComparison {
  analysis::StaticEquilibrium rest;  ///< the static solution
  double marble_y_difference = 0.0;  ///< dynamics - static, marble centre [length]
  double sag_difference = 0.0;       ///< static - dynamics, lowest net point [length]
  double tolerance = 0.0;            ///< what the dynamics can reach [length]
  bool agree = false;                ///< |marble_y_difference| <= tolerance
};

/// Compares the end of a drop with the static equilibrium of its definition. The marble still
/// swings by tail_swing at the end, and the penalty contact of the static solve leaves it
/// max_penetration deeper: that is the tolerance.
inline RestComparison compare_with_rest(const MarbleDropResult& r, const scenes::NetDefinition& d) {
  RestComparison c;
  c.rest = static_rest(d);
  c.tolerance = r.tail_swing + c.rest.max_penetration + 1e-4 * d.marble_radius;
  c.marble_y_difference = r.last.marble_y - c.rest.marble_y;
  c.sag_difference = c.rest.lowest_net_y - r.last.lowest_net_y;
  c.agree = std::abs(c.marble_y_difference) <= c.tolerance;
  return c;
}

/// A drop and what it is measured against: the free weight and the static rest.
struct MarbleDropStudy {
  MarbleDropResult drop;
  analysis::StepHalvingError largest_sag;  ///< the largest sag and its discretisation error (step halving) [length]
  double weight_free = 0.0;            ///< g (M + m (n-2)^2), the weight the border carries at rest [force]
  std::optional<RestComparison> rest;  ///< the static equilibrium (when asked for and not interrupted)
};

/// Runs the drop (run_marble_drop) and, when `static_solve` is set and the run was not
/// interrupted, compares its end with the static equilibrium; a signal during that solve ends
/// it unconverged (no rest answer) and the study's status is then "interrupted". The largest
/// sag's discretisation error comes from the same drop at dt/2 and dt/4, run only until a
/// quarter past the time of the largest sag (six times the steps of that stretch: with the
/// defaults, whose deepest point is the first impact at 0.71 s of 20, a quarter of the drop's
/// steps more; the drop's wall_seconds then counts them too). Those drops reuse `scene`, which
/// ends as the last of them: the study needs no more memory than one drop. An adaptive
/// integrator gets no estimate (error 0): its dt is only its output interval.
template <class I, class OnSample>
MarbleDropStudy run_marble_study(scenes::MarbleNetScene& scene, const scenes::NetDefinition& d, I& integrator,
                                 const MarbleDropSettings& settings, bool static_solve, OnSample&& on_sample) {
  MarbleDropStudy s;
  const I pristine = integrator;
  s.drop = run_marble_drop(scene, integrator, settings, std::forward<OnSample>(on_sample));
  s.largest_sag.value = s.drop.largest_sag;
  // An adaptive integrator's dt is its output interval only: no step-halving estimate (error 0).
  if (!is_adaptive_v<I> && s.drop.run.status != RunStatus::interrupted && s.drop.largest_sag > 0.0) {
    const auto started = std::chrono::steady_clock::now();
    const auto largest_sag_at = [&](double dt) {
      MarbleDropSettings cut = settings;
      cut.dt = dt;
      cut.t_end = std::min(settings.t_end, 1.25 * s.drop.largest_sag_time + 2.0 * settings.sample_interval);
      cut.stop_on_drift = false;
      scene = scenes::MarbleNetScene{};  // the drop's memory is released before the next one is built
      scene = make_marble_drop(d, cut);
      I fresh = pristine;
      const auto r = run_marble_drop(scene, fresh, cut, [](const MarbleSample&, const ParticleSystem<3>&, const Matrix3&) {});
      return r.largest_sag;
    };
    // A halved drop that fails leaves the error unknown (NaN: the run reports the answer missing).
    try {
      const double half = largest_sag_at(settings.dt / 2);
      const double quarter = interrupt_requested() ? half : largest_sag_at(settings.dt / 4);
      if (interrupt_requested()) {
        s.drop.run.status = RunStatus::interrupted;
      } else {
        s.largest_sag = analysis::step_halving_error(s.drop.largest_sag, half, quarter);
      }
    } catch (const SimulationError&) {
      s.largest_sag.error = std::numeric_limits<double>::quiet_NaN();
    }
    s.drop.wall_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
  s.weight_free = d.g * (d.marble_mass + d.particle_mass * static_cast<double>((d.n - 2) * (d.n - 2)));
  if (static_solve && s.drop.run.status != RunStatus::interrupted) {
    s.rest = compare_with_rest(s.drop, d);
    if (interrupt_requested()) s.drop.run.status = RunStatus::interrupted;  // the solve was cut short
  }
  return s;
}

// ---- Field tables (springs/io/describe.hpp) ----------------------------------------------------

/// A row of marble.csv.
template <class F>
void describe(F& f, const MarbleSample& m) {
  f.field("t", m.t, "time", "time of the sample");
  f.field("y_marble", m.marble_y, "length", "height of the marble's centre");
  f.field("vy_marble", m.marble_vy, "length/time", "its vertical velocity");
  f.field("y_lowest_net", m.lowest_net_y, "length", "lowest net particle");
  f.field("touching", static_cast<double>(m.touching), "particles", "net particles inside the marble");
  f.field("E_k", m.energies.kinetic, "energy", "kinetic energy");
  f.field("E_gravity", m.energies.potential, "energy", "potential energy in gravity");
  f.field("E_spring", m.energies.spring, "energy", "spring energy");
  f.field("W_damping", m.damping_loss, "energy", "energy dissipated by the damping and the drag so far");
  f.field("W_contact", m.contact_loss, "energy", "kinetic energy lost in inelastic contacts so far");
  f.field("E_contact_discretisation", m.contact_discretisation, "energy", "energy the discrete contact added so far");
  f.field("E_balance", m.energy_balance(), "energy", "E_k + E_gravity + E_spring + W_damping + W_contact - E_contact_discretisation");
  f.field("Px", m.momentum[0], "mass length/time", "momentum of the free particles, x");
  f.field("Py", m.momentum[1], "mass length/time", "momentum of the free particles, y");
  f.field("Pz", m.momentum[2], "mass length/time", "momentum of the free particles, z");
  f.field("Jy_gravity", m.gravity_impulse[1], "mass length/time", "impulse of gravity since t = 0, y");
  f.field("Jx_border", m.border_impulse[0], "mass length/time", "impulse of the fixed border, x");
  f.field("Jy_border", m.border_impulse[1], "mass length/time", "impulse of the fixed border, y");
  f.field("Jz_border", m.border_impulse[2], "mass length/time", "impulse of the fixed border, z");
  f.field("Jy_drag", m.drag_impulse[1], "mass length/time", "impulse of the air drag, y");
  f.field("momentum_residual", m.momentum_residual, "mass length/time", "|P - P(0) - J_gravity - J_border - J_drag|");
  f.field("Fy_border", m.border_force[1], "force", "the border's force on the free particles, y");
}

template <class F>
void describe(F& f, const Bounce& b) {
  f.field("impact_time", b.impact_time, "time", "first contact of the falling marble");
  f.field("impact_vy", b.impact_vy, "length/time", "the marble's vertical velocity then");
  f.field("takeoff_time", b.takeoff_time, "time", "last contact before the flight");
  f.field("takeoff_vy", b.takeoff_vy, "length/time", "the vertical velocity then");
  f.field("apex_height", b.apex_height, "length", "highest point of the marble's bottom in the flight after it");
  f.answer("apparent_restitution", b.apparent_restitution(), "1", "-takeoff_vy / impact_vy");
}

template <class F>
void describe(F& f, const RestComparison& c) {
  f.field("converged", c.rest.converged, "", "the static solve converged");
  f.field("iterations", c.rest.iterations, "1", "Newton iterations");
  f.field("marble_y", c.rest.marble_y, "length", "height of the marble's centre at rest");
  f.field("lowest_net_y", c.rest.lowest_net_y, "length", "lowest net particle at rest");
  f.answer("sag", -c.rest.lowest_net_y, "length", "the static sag");
  f.field("border_reaction_y", c.rest.border_reaction_y, "force", "vertical force of the border at rest");
  f.field("max_penetration", c.rest.max_penetration, "length", "deepest net particle inside the marble (penalty contact)");
  f.field("marble_y_difference", c.marble_y_difference, "length", "dynamics - static, the marble's centre");
  f.field("sag_difference", c.sag_difference, "length", "static - dynamics, the lowest net point");
  f.field("tolerance", c.tolerance, "length", "what the dynamics can reach: tail swing + penetration + 1e-4 R");
  f.answer("agree", c.agree, "", "|marble_y_difference| <= tolerance");
}

template <class F>
void describe(F& f, const MarbleDropStudy& s) {
  const MarbleDropResult& r = s.drop;
  f.answer("largest_sag", s.largest_sag.value, s.largest_sag.error, "length",
           "deepest the net went; its error is the discretisation error, by step halving (0: none for an "
           "adaptive integrator)");
  f.field("largest_sag_error_order", s.largest_sag.order, "1", "observed order of that error (null: not asymptotic)");
  f.field("largest_sag_time", r.largest_sag_time, "time", "when");
  f.list("bounces", r.bounces, "the bounces, each ended by a flight");
  f.answer("bounce_count", static_cast<long>(r.bounces.size()), "1", "bounces");
  // Not settling by t_end is an answer (an undamped net never settles), not a missing one: an
  // empty optional, which io::missing_answers accepts.
  const std::optional<double> settle_time =
      std::isfinite(r.settle_time) ? std::optional<double>(r.settle_time) : std::nullopt;
  f.answer("settle_time", settle_time, "time", "after it the marble stays within the settle band (null: not settled)");
  f.field("settled", std::isfinite(r.settle_time), "", "the marble settled before the end");
  f.field("final_marble_y", r.last.marble_y, "length", "the marble's centre at the end");
  f.field("final_lowest_net_y", r.last.lowest_net_y, "length", "the lowest net point at the end");
  f.answer("final_sag", -r.last.lowest_net_y, 0.5 * r.final_sag_swing, "length",
           "the sag at the end; its error is half its peak-to-peak swing over the last 10 % of the run");
  f.field("tail_swing", r.tail_swing, "length", "peak-to-peak marble height over the last 10 % of the run");
  f.field("weight_free", s.weight_free, "force", "weight of the marble and the free net particles");
  f.field("final_border_force_y", r.last.border_force[1], "force", "the border's vertical force at the end");
  f.group("ledgers", [&](auto& g) {
    g.field("max_momentum_residual", r.max_momentum_residual, "mass length/time",
            "largest |P - P(0) - J_gravity - J_border - J_drag|");
    g.field("momentum_scale", s.weight_free * r.run.time, "mass length/time", "weight x time, the scale of the impulses");
    g.field("exact_quadrature", r.ledger_exact, "", "the integrator's force quadrature is replayed exactly");
    g.field("initial_energy", r.first.energy_balance(), "energy", "the energy balance at t = 0");
    g.field("max_energy_residual", r.max_energy_residual, "energy", "largest |balance - balance(0)|");
    g.answer("max_energy_residual_relative", r.max_energy_residual / std::abs(r.first.energy_balance()), "1",
             "the same over the initial energy");
    g.field("final_energy", r.last.energies.total(), "energy", "E_k + E_gravity + E_spring at the end");
    g.field("damping_loss", r.last.damping_loss, "energy", "dissipated by the damping and the drag");
    g.field("contact_loss", r.last.contact_loss, "energy", "lost in inelastic contacts");
    g.field("contact_discretisation_energy", r.last.contact_discretisation, "energy", "added by the discrete contact");
  }, "the momentum and energy ledgers");
  f.group("energy_ledger", r.energy, "the energy books kept at every sample, without the discrete contact's energy: did the run keep its energy");
  f.field("ended_by_drift", r.drifted, "", "the run was ended at the ledger's first crossing (no --allow-drift)");
  f.group("contact", [&](auto& g) {
    g.field("rule", std::string(contact_rule_name(r.contact_rule)), "", "how a marble-particle contact was resolved");
    g.field("fallbacks", r.contact_fallbacks, "1", "contacts the rule handed to a simpler one (past its cap, or a resting contact)");
    g.field("impulses", r.impulses, "1", "contacts with an impulse");
    g.field("max_step_fraction", r.max_step_fraction, "1", "largest (approach speed) dt / R of a contact");
    g.field("max_sideways", r.max_sideways, "length", "largest sideways displacement of a net particle");
  }, "the marble-net contact");
  f.field("wall_seconds", r.wall_seconds, "s", "run time");
  f.field("steps", r.run.steps, "1", "steps taken");
  f.optional("static", s.rest, "the static equilibrium, against the end of the drop");
}

/// The time step's field table: the plan's, with the no-tunnelling limits.
template <class F>
void describe(F& f, const MarbleDropPlan& p) {
  describe(f, p.step);
  f.field("no_tunnelling_dt_limit", p.no_tunnelling_limit, "time", "dt at which the first impact closes 10 % of R per step");
  f.field("no_tunnelling_dt_auto", p.no_tunnelling_auto, "time", "1 % of R per step, what --dt auto keeps to");
}

}  // namespace springs::experiments
