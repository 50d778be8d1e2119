#pragma once
/// \file embedded_runge_kutta.hpp
/// EmbeddedRungeKutta<Tableau, Adaptive>: an explicit FSAL Runge-Kutta pair on
/// X' = V, V' = M^{-1} F(X, V), at fixed step or error-controlled with dense output.

#include <springs/colliders/collider_set.hpp>
#include <springs/integrators/detail/scratch.hpp>
#include <springs/integrators/force_quadrature.hpp>
#include <springs/integrators/step_controller.hpp>
#include <springs/particle_system.hpp>
#include <springs/simulation.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <type_traits>

namespace springs {

/// Work and control statistics of an adaptive run (reported in the apps' summary.json).
struct AdaptiveStatistics {
  long accepted = 0;           ///< accepted steps
  long rejected = 0;           ///< steps rejected by the error test
  long contact_rejected = 0;   ///< steps rejected because a contact happened inside them
  long contact_steps = 0;      ///< accepted steps that ended in a contact (collider acted)
  long stiffness_limited = 0;  ///< steps shortened to stay inside the stability region
  long force_evaluations = 0;  ///< compute_forces() calls
  double smallest_step = std::numeric_limits<double>::infinity();  ///< [time]
  double largest_step = 0.0;                                        ///< [time]
  double largest_contact_step = 0.0;  ///< longest accepted step that ended in a contact [time]
  double tolerance = 0.0;      ///< rtol (= atol, as set_tolerance sets them) the steps were controlled to [1]
};

/// The adaptive run's field table (springs/io/describe.hpp).
template <class F>
void describe(F& f, const AdaptiveStatistics& s) {
  f.field("tolerance", s.tolerance, "1", "atol = rtol of the error control");
  f.field("accepted_steps", s.accepted, "1", "accepted steps");
  f.field("rejected_steps", s.rejected, "1", "steps rejected by the error test");
  f.field("contact_rejected_steps", s.contact_rejected, "1", "steps rejected because a contact happened inside them");
  f.field("contact_steps", s.contact_steps, "1", "accepted steps that ended in a contact");
  f.field("stiffness_limited_steps", s.stiffness_limited, "1", "steps shortened to stay inside the stability region");
  f.field("force_evaluations", s.force_evaluations, "1", "force evaluations");
  f.field("smallest_step", s.accepted > 0 ? s.smallest_step : 0.0, "time", "shortest accepted step");
  f.field("largest_step", s.largest_step, "time", "longest accepted step");
}

/// A Tableau (dormand_prince.hpp, tsitouras.hpp) gives name, fixed_step_name, order,
/// embedded_order, stages, stability_radius, the Butcher arrays c, a, b (a's last row = b),
/// e = b - b_hat, and dense_weights(theta).
///
/// y = (X, V), y' = g(y) = (V, M^{-1} F(X, V)), stages k_i = g(y + h sum_j a_ij k_j) of the
/// Tableau (FSAL: c_s = 1, a_sj = b_j, so k_s of a step is k_1 of the next one). The velocity
/// dependent damping is evaluated at each stage's own V: full order with damping.
///
/// Adaptive = false: one step of the tableau's b per step(dt). Order Tableau::order, not
/// symplectic; state between steps system.x, system.v, system.f = F(X^n, V^n) (k_1), like rk4;
/// stability.hpp gives its limit from its amplification matrix.
///
/// Adaptive = true: step(model, dt) advances the displayed time by dt (the output interval),
/// taking as many internal steps h as the error control needs. Each attempted step is
/// accepted when the scaled RMS error of the embedded difference err_i = h sum_j e_j k_j,
///   err = sqrt(mean_i (err_i / (atol + rtol max(|y_i^n|, |y_i^{n+1}|)))^2) <= 1,
/// over every component of X and V (Hairer's norm, Odeint's default uses the max norm instead);
/// PIStepController chooses the next h. The first h is Hairer's starting-step estimate (one
/// extra force evaluation). Internal steps ignore the output times: system.x and system.v
/// are set from the continuous extension of the step that contains the output time (dense
/// output, order Tableau::order - 1), so samples and frames come at their own times at no
/// extra force evaluation. The internal state (X, V, k_1 at the last accepted step) is kept
/// apart; system.f holds the force at the last stage evaluated (not at the displayed time),
/// and changes made to system between steps are not seen by the integration.
///
/// Stiff modes: an explicit method is stable only while h lambda stays inside its stability
/// region. From the last two stages (Hairer's DOPRI5 stiffness test)
/// |lambda| ~ |k_s - k_{s-1}| / |y_s - y_{s-1}| costs nothing; the next h is limited to
/// stiffness_safety * Tableau::stability_radius / |lambda| and each such step is counted
/// (statistics().stiffness_limited), so a run held by a stiff mode says so in its summary
/// instead of oscillating between rejected and accepted steps. The radius is the real-axis
/// extent of the region (where strongly damped stiff modes lie); an undamped oscillation is
/// held by the error test (see Tableau::stability_radius). max_step caps h as well.
///
/// Contacts: colliders act once per accepted step, on its end state, as in every integrator
/// here. A contact is a jump in V that the error estimate does not see, so a step in which the
/// colliders change the state is rejected and retried with half the step until it is no longer
/// than contact_step (default: the output interval dt, the step the fixed-step integrators
/// would resolve the contact with); that step is accepted with the collider's change, the
/// force recomputed, the controller restarted (no error history across the jump) and the next
/// step limited to contact_step. So the error control covers the smooth flow between contacts
/// and contacts are resolved on the output grid; statistics() counts both kinds of step.
/// Dense output inside a contact step shows the smooth flow before the jump.
///
/// Non-smooth forces: the error control assumes a smooth right-hand side. A force that changes
/// at every evaluation (the random force of ex1, which therefore offers only fixed-step
/// integrators: fixed_step_integrator_names()) makes every error estimate as large as h times
/// the force, so the step shrinks to about tol/|force| and the noise averages away. After
/// max_steps_per_output attempted steps in one output interval, or at a step below 1e-14 of
/// the time, the run stops with a SimulationError naming the time and this cause.
///
/// Scratch: 2 s + 6 buffers of N x Dim values (s = stages), allocated in start().
template <class Tableau, bool Adaptive>
class EmbeddedRungeKutta {
 public:
  static constexpr const char* name = Adaptive ? Tableau::name : Tableau::fixed_step_name;
  static constexpr int order = Tableau::order;
  static constexpr bool symplectic = false;
  static constexpr bool unconditionally_stable = false;
  static constexpr ForceQuadrature force_quadrature = ForceQuadrature::stages;
  static constexpr bool velocity_at_half_steps = false;
  static constexpr bool adaptive = Adaptive;

  double absolute_tolerance = 1e-6;  ///< atol of the error norm [length, length/time]
  double relative_tolerance = 1e-6;  ///< rtol of the error norm [1]
  double max_step = std::numeric_limits<double>::infinity();  ///< largest internal step [time]
  double contact_step = 0.0;         ///< longest step accepted with a contact; 0 = the output dt [time]
  double stiffness_safety = 0.9;     ///< fraction of the stability boundary h |lambda| may reach [1]
  long max_steps_per_output = 100000; ///< internal steps tried per output interval before giving up
  PIStepController controller;

  /// The run's statistics, with the tolerance they were controlled to.
  AdaptiveStatistics statistics() const {
    AdaptiveStatistics s = stats_;
    s.tolerance = relative_tolerance;
    return s;
  }

  template <class M>
  void start(M& model, double dt) {
    constexpr int Dim = M::dimension;
    auto& s = model.system;
    scratch_.resize(s.size(), Dim);
    stats_ = AdaptiveStatistics{};
    controller.restart();
    model.compute_forces();
    ++stats_.force_evaluations;
    if constexpr (Adaptive) {
      buffer<Dim>(x_b) = s.x;
      buffer<Dim>(v_b) = s.v;
      buffer<Dim>(a_b).noalias() = s.inverse_mass.asDiagonal() * s.f;
      t_a_ = t_b_ = target_ = 0.0;
      h_ = std::min(initial_step(model, dt), max_step);
      last_contact_ = false;
    }
  }

  template <class M>
  void step(M& model, double dt) {
    constexpr int Dim = M::dimension;
    auto& s = model.system;
    if constexpr (!Adaptive) {
      buffer<Dim>(x_a) = s.x;
      buffer<Dim>(v_a) = s.v;
      velocity_stage<Dim>(0) = s.v;
      acceleration_stage<Dim>(0).noalias() = s.inverse_mass.asDiagonal() * s.f;
      stages<1>(model, dt, false);  // leaves X^{n+1}, V^{n+1} in system
      model.colliders.apply(s, dt);
      model.compute_forces();
      ++stats_.force_evaluations;
      ++stats_.accepted;
    } else {
      target_ += dt;
      const double contact_limit = contact_step > 0.0 ? contact_step : dt;
      // Round-off of the accumulated times must not cost a step of 1e-16.
      long tried = 0;
      while (target_ - t_b_ > 1e-12 * std::max(std::abs(target_), dt)) advance(model, contact_limit, tried);
      interpolate<Dim>(model.system, (target_ - t_a_) / (t_b_ - t_a_));
    }
  }

  /// V^n is stored at the instant of X^n (for the adaptive method: both are the dense output).
  template <int Dim>
  void synchronized_velocity(const ParticleSystem<Dim>& s, double, Matrix<Dim>& out) const {
    out = s.v;
  }

 private:
  static constexpr int S = Tableau::stages;
  static_assert(Tableau::c[S - 1] == 1.0, "the tableau must be FSAL (last stage at c = 1)");
  // Buffer indices: stage velocities (the X part of k_i) 0..S-1, stage accelerations (the V
  // part) S..2S-1, then the step's start, the last accepted state and its acceleration, the
  // argument of stage S-1 (stiffness estimate).
  static constexpr int x_a = 2 * S, v_a = 2 * S + 1, x_b = 2 * S + 2, v_b = 2 * S + 3, a_b = 2 * S + 4,
                       x_penultimate = 2 * S + 5;
  static constexpr int count = 2 * S + 6;

  template <int Dim>
  Eigen::Map<Matrix<Dim>> buffer(int i) {
    return scratch_.template get<Dim>(i);
  }
  template <int Dim>
  Eigen::Map<Matrix<Dim>> velocity_stage(int i) {
    return buffer<Dim>(i);
  }
  template <int Dim>
  Eigen::Map<Matrix<Dim>> acceleration_stage(int i) {
    return buffer<Dim>(S + i);
  }

  /// out_x = x_a + sum_{j<Terms} w_j V_j and out_v = v_a + sum_{j<Terms} w_j A_j (V_j, A_j the
  /// stage buffers) in one pass over the N Dim values; with Copy, also copy_v = out_v. Terms is
  /// known at compile time, so the sum unrolls and the pass vectorises: one pass per stage
  /// instead of one per term (Odeint's algebra fuses its sums the same way).
  template <int Terms, bool Copy, int Dim>
  void combine(const std::array<double, S>& w, double* out_x, double* out_v, double* copy_v) {
    const Index n = buffer<Dim>(x_a).size();
    const double* xa = buffer<Dim>(x_a).data();
    const double* va = buffer<Dim>(v_a).data();
    std::array<const double*, Terms> vs{}, as{};
    for (int j = 0; j < Terms; ++j) {
      vs[j] = velocity_stage<Dim>(j).data();
      as[j] = acceleration_stage<Dim>(j).data();
    }
    for (Index k = 0; k < n; ++k) {
      double sx = xa[k], sv = va[k];
      for (int j = 0; j < Terms; ++j) {
        sx += w[j] * vs[j][k];
        sv += w[j] * as[j][k];
      }
      out_x[k] = sx;
      out_v[k] = sv;
      if constexpr (Copy) copy_v[k] = sv;
    }
  }

  /// combine() whose last term's acceleration comes from the force just computed:
  /// A_{Terms-1} = M^{-1} system.f, stored on the way (one pass instead of two).
  template <int Terms, bool Copy, int Dim>
  void combine_with_force(const std::array<double, S>& w, ParticleSystem<Dim>& s, double* copy_v) {
    const double* xa = buffer<Dim>(x_a).data();
    const double* va = buffer<Dim>(v_a).data();
    const double* f = s.f.data();
    const double* inverse_mass = s.inverse_mass.data();
    double* a_new = acceleration_stage<Dim>(Terms - 1).data();
    double* out_x = s.x.data();
    double* out_v = s.v.data();
    std::array<const double*, Terms> vs{}, as{};
    for (int j = 0; j < Terms; ++j) {
      vs[j] = velocity_stage<Dim>(j).data();
      as[j] = acceleration_stage<Dim>(j).data();
    }
    const double w_last = w[Terms - 1];
    for (Index r = 0; r < s.size(); ++r) {
      const double im = inverse_mass[r];
      for (int d = 0; d < Dim; ++d) {
        const Index k = r * Dim + d;
        const double a = im * f[k];
        double sx = xa[k], sv = va[k] + w_last * a;
        for (int j = 0; j < Terms; ++j) sx += w[j] * vs[j][k];
        for (int j = 0; j + 1 < Terms; ++j) sv += w[j] * as[j][k];
        a_new[k] = a;
        out_x[k] = sx;
        out_v[k] = sv;
        if constexpr (Copy) copy_v[k] = sv;
      }
    }
  }

  /// Stages I..S from y_a = (x_a, v_a) and the stages before I: system ends at
  /// y_a + h sum a_Sj k_j = y^{n+1}, with the force there (k_S) when adaptive; the fixed step
  /// stops before that force, so that colliders act first.
  template <int I, class M>
  void stages(M& model, double h, bool keep_penultimate) {
    if constexpr (I < S) {
      constexpr int Dim = M::dimension;
      constexpr bool fixed_last = I == S - 1 && !Adaptive;
      auto& s = model.system;
      std::array<double, S> w{};
      for (int j = 0; j < I; ++j) w[j] = h * Tableau::a[I][j];
      if constexpr (I == 1) {
        combine<1, true, Dim>(w, s.x.data(), s.v.data(), velocity_stage<Dim>(1).data());
      } else {
        combine_with_force<I, !fixed_last, Dim>(w, s, velocity_stage<Dim>(I).data());  // stores A_{I-1}
      }
      if (keep_penultimate && I == S - 2) buffer<Dim>(x_penultimate) = s.x;
      if constexpr (!fixed_last) {
        model.compute_forces();
        ++stats_.force_evaluations;
        if constexpr (I == S - 1) acceleration_stage<Dim>(I).noalias() = s.inverse_mass.asDiagonal() * s.f;
        stages<I + 1>(model, h, keep_penultimate);
      }
    }
  }

  /// Scaled RMS norm of the embedded error estimate of the step just taken (system = y^{n+1}),
  /// err_i = h sum_j e_j k_j, in one pass.
  template <int Dim>
  double error_norm(const ParticleSystem<Dim>& s, double h) {
    const Index n = s.x.size();
    const double* xa = buffer<Dim>(x_a).data();
    const double* va = buffer<Dim>(v_a).data();
    const double* x1 = s.x.data();
    const double* v1 = s.v.data();
    std::array<const double*, S> vs{}, as{};
    std::array<double, S> e{};
    for (int j = 0; j < S; ++j) {
      vs[j] = velocity_stage<Dim>(j).data();
      as[j] = acceleration_stage<Dim>(j).data();
      e[j] = h * Tableau::e[j];
    }
    const double atol = absolute_tolerance, rtol = relative_tolerance;
    double sum = 0.0;
    for (Index k = 0; k < n; ++k) {
      double ex = 0.0, ev = 0.0;
      for (int j = 0; j < S; ++j) {
        ex += e[j] * vs[j][k];
        ev += e[j] * as[j][k];
      }
      ex /= atol + rtol * std::max(std::abs(xa[k]), std::abs(x1[k]));
      ev /= atol + rtol * std::max(std::abs(va[k]), std::abs(v1[k]));
      sum += ex * ex + ev * ev;
    }
    return std::sqrt(sum / static_cast<double>(2 * n));
  }

  /// |lambda| of the dominant mode from the last two stages:
  /// |k_S - k_{S-1}| / |y_S - y_{S-1}| with k = (V, A) and y = (X, V) [1/time]; 0 if unknown.
  template <int Dim>
  double stiff_rate(const ParticleSystem<Dim>& s) {
    const double dk = (velocity_stage<Dim>(S - 1) - velocity_stage<Dim>(S - 2)).squaredNorm() +
                      (acceleration_stage<Dim>(S - 1) - acceleration_stage<Dim>(S - 2)).squaredNorm();
    const double dy = (s.x - buffer<Dim>(x_penultimate)).squaredNorm() +
                      (s.v - velocity_stage<Dim>(S - 2)).squaredNorm();
    return dy > 0.0 && std::isfinite(dk) ? std::sqrt(dk / dy) : 0.0;
  }

  /// One accepted step from y_b (rejecting as often as needed).
  template <class M>
  void advance(M& model, double contact_limit, long& tried) {
    constexpr int Dim = M::dimension;
    constexpr bool has_colliders = !std::is_same_v<std::decay_t<decltype(model.colliders)>, NoColliders>;
    auto& s = model.system;
    buffer<Dim>(x_a) = buffer<Dim>(x_b);
    buffer<Dim>(v_a) = buffer<Dim>(v_b);
    velocity_stage<Dim>(0) = buffer<Dim>(v_b);
    acceleration_stage<Dim>(0) = buffer<Dim>(a_b);
    for (;;) {
      double h = std::min(h_, max_step);
      if (last_contact_) h = std::min(h, contact_limit);
      if (++tried > max_steps_per_output || !(h > 1e-14 * std::max(std::abs(t_b_), contact_limit))) give_up(h);
      stages<1>(model, h, true);
      const double err = error_norm(s, h);
      const bool finite = std::isfinite(err);  // a non-finite state is accepted: run() reports it
      if (finite && err > 1.0) {
        ++stats_.rejected;
        h_ = controller.next_step(h, err, Tableau::embedded_order, false);
        continue;
      }
      bool contact = false;
      if constexpr (has_colliders) {
        auto before_x = buffer<Dim>(x_b);  // y_b is not needed any more: reuse it
        auto before_v = buffer<Dim>(v_b);
        before_x = s.x;
        before_v = s.v;
        model.colliders.apply(s, h);
        contact = (s.x.array() != before_x.array()).any() || (s.v.array() != before_v.array()).any();
        if (contact && h > contact_limit * (1.0 + 1e-12)) {
          ++stats_.contact_rejected;
          h_ = std::max(0.5 * h, contact_limit);
          continue;
        }
      }
      const double rate = stiff_rate(s);
      buffer<Dim>(x_b) = s.x;
      buffer<Dim>(v_b) = s.v;
      if (contact) {
        model.compute_forces();
        ++stats_.force_evaluations;
        buffer<Dim>(a_b).noalias() = s.inverse_mass.asDiagonal() * s.f;
        controller.restart();
        ++stats_.contact_steps;
        stats_.largest_contact_step = std::max(stats_.largest_contact_step, h);
      } else {
        buffer<Dim>(a_b) = acceleration_stage<Dim>(S - 1);
      }
      last_contact_ = contact;
      ++stats_.accepted;
      stats_.smallest_step = std::min(stats_.smallest_step, h);
      stats_.largest_step = std::max(stats_.largest_step, h);
      t_a_ = t_b_;
      t_b_ += h;
      h_ = finite ? controller.next_step(h, err, Tableau::embedded_order, true) : h;
      const double stable = rate > 0.0 ? stiffness_safety * Tableau::stability_radius / rate
                                       : std::numeric_limits<double>::infinity();
      if (h_ > stable) {
        h_ = stable;
        ++stats_.stiffness_limited;
      }
      return;
    }
  }

  [[noreturn]] void give_up(double h) const {
    std::ostringstream msg;
    msg << name << ": no step meets the tolerance (atol " << absolute_tolerance << ", rtol " << relative_tolerance
        << ") at t = " << t_b_ << " (step " << h << " after " << stats_.accepted << " accepted and "
        << stats_.rejected << " rejected steps); likely cause: a force that is not smooth in time (the random "
        << "force changes at every evaluation) or a tolerance below round-off; use a fixed-step --integrator";
    throw SimulationError(stats_.accepted, t_b_, -1, msg.str());
  }

  /// system.x, system.v = the continuous solution at t_a + theta (t_b - t_a).
  template <int Dim>
  void interpolate(ParticleSystem<Dim>& s, double theta) {
    const auto weights = Tableau::dense_weights(theta);
    std::array<double, S> w{};
    for (int i = 0; i < S; ++i) w[i] = (t_b_ - t_a_) * weights[i];
    combine<S, false, Dim>(w, s.x.data(), s.v.data(), nullptr);
  }

  /// Hairer's starting step (Solving ODEs I, Sect. II.4): h0 = 0.01 |y|/|y'|, one Euler step
  /// to estimate |y''|, then h = min(100 h0, (0.01 / max(|y'|, |y''|))^{1/(p+1)}) in the
  /// error norm's scaling; never above the output interval dt.
  template <class M>
  double initial_step(M& model, double dt) {
    constexpr int Dim = M::dimension;
    auto& s = model.system;
    const auto x0 = buffer<Dim>(x_b);
    const auto v0 = buffer<Dim>(v_b);
    const auto a0 = buffer<Dim>(a_b);
    const auto scale_x = [&](const auto& x) {
      return (absolute_tolerance + relative_tolerance * x.array().abs()).matrix();
    };
    const double n = static_cast<double>(2 * s.x.size());
    const auto norm = [&](const auto& px, const auto& pv) {
      return std::sqrt(((px.array() / scale_x(x0).array()).square().sum() +
                        (pv.array() / scale_x(v0).array()).square().sum()) / n);
    };
    const double d0 = norm(x0, v0), d1 = norm(v0, a0);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = std::min(h0, dt);
    s.x = x0 + h0 * v0;
    s.v = v0 + h0 * a0;
    model.compute_forces();
    ++stats_.force_evaluations;
    auto a1 = acceleration_stage<Dim>(0);
    a1.noalias() = s.inverse_mass.asDiagonal() * s.f;
    const double d2 = norm(s.v - v0, a1 - a0) / h0;
    const double dmax = std::max(d1, d2);
    const double h1 = dmax <= 1e-15 ? std::max(1e-6, 1e-3 * h0) : std::pow(0.01 / dmax, 1.0 / (Tableau::order + 1));
    s.x = x0;
    s.v = v0;
    return std::min({100.0 * h0, h1, dt});
  }

  detail::Scratch<count> scratch_;
  AdaptiveStatistics stats_;
  double t_a_ = 0.0, t_b_ = 0.0, target_ = 0.0, h_ = 0.0;
  bool last_contact_ = false;
};

}  // namespace springs
