#pragma once
/// \file embedded_runge_kutta.hpp
/// EmbeddedRungeKutta<Tableau, Adaptive>: an explicit FSAL Runge-Kutta pair on
/// X' = V, V' = M^{-1} F(X, V), at fixed step or error-controlled with dense output.

#include <springs/colliders/collider_set.hpp>
#include <springs/integrators/detail/scratch.hpp>
#include <springs/integrators/step_controller.hpp>
#include <springs/particle_system.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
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
};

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
/// Scratch: 2 s + 8 buffers of N x Dim values (s = stages), allocated in start().
template <class Tableau, bool Adaptive>
class EmbeddedRungeKutta {
 public:
  static constexpr const char* name = Adaptive ? Tableau::name : Tableau::fixed_step_name;
  static constexpr int order = Tableau::order;
  static constexpr bool symplectic = false;
  static constexpr bool unconditionally_stable = false;
  static constexpr bool adaptive = Adaptive;

  double absolute_tolerance = 1e-6;  ///< atol of the error norm [length, length/time]
  double relative_tolerance = 1e-6;  ///< rtol of the error norm [1]
  double max_step = std::numeric_limits<double>::infinity();  ///< largest internal step [time]
  double contact_step = 0.0;         ///< longest step accepted with a contact; 0 = the output dt [time]
  double stiffness_safety = 0.9;     ///< fraction of the stability boundary h |lambda| may reach [1]
  PIStepController controller;

  const AdaptiveStatistics& statistics() const { return stats_; }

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
      stages(model, dt, false);  // leaves X^{n+1}, V^{n+1} in system
      model.colliders.apply(s, dt);
      model.compute_forces();
      ++stats_.force_evaluations;
      ++stats_.accepted;
    } else {
      target_ += dt;
      const double contact_limit = contact_step > 0.0 ? contact_step : dt;
      // Round-off of the accumulated times must not cost a step of 1e-16.
      while (target_ - t_b_ > 1e-12 * std::max(std::abs(target_), dt)) advance(model, contact_limit);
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
  // argument of stage S-1 (stiffness estimate) and the two parts of the error estimate.
  static constexpr int x_a = 2 * S, v_a = 2 * S + 1, x_b = 2 * S + 2, v_b = 2 * S + 3, a_b = 2 * S + 4,
                       x_penultimate = 2 * S + 5, error_x = 2 * S + 6, error_v = 2 * S + 7;
  static constexpr int count = 2 * S + 8;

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

  /// Stages 2..S from y_a = (x_a, v_a) and k_1 (stage 0 buffers): system ends at
  /// y_a + h sum a_Sj k_j = y^{n+1} with the force there (k_S).
  template <class M>
  void stages(M& model, double h, bool keep_penultimate) {
    constexpr int Dim = M::dimension;
    auto& s = model.system;
    for (int i = 1; i < S; ++i) {
      s.x = buffer<Dim>(x_a);
      s.v = buffer<Dim>(v_a);
      for (int j = 0; j < i; ++j) {
        const double w = h * Tableau::a[i][j];
        if (w == 0.0) continue;
        s.x.noalias() += w * velocity_stage<Dim>(j);
        s.v.noalias() += w * acceleration_stage<Dim>(j);
      }
      if (keep_penultimate && i == S - 2) buffer<Dim>(x_penultimate) = s.x;
      if (i == S - 1 && !Adaptive) return;  // the fixed step applies colliders before k_S
      velocity_stage<Dim>(i) = s.v;
      model.compute_forces();
      ++stats_.force_evaluations;
      acceleration_stage<Dim>(i).noalias() = s.inverse_mass.asDiagonal() * s.f;
    }
  }

  /// Scaled RMS norm of the embedded error estimate of the step just taken (system = y^{n+1}).
  template <int Dim>
  double error_norm(const ParticleSystem<Dim>& s, double h) {
    auto ex = buffer<Dim>(error_x);
    auto ev = buffer<Dim>(error_v);
    ex.noalias() = (h * Tableau::e[0]) * velocity_stage<Dim>(0);
    ev.noalias() = (h * Tableau::e[0]) * acceleration_stage<Dim>(0);
    for (int j = 1; j < S; ++j) {
      if (Tableau::e[j] == 0.0) continue;
      ex.noalias() += (h * Tableau::e[j]) * velocity_stage<Dim>(j);
      ev.noalias() += (h * Tableau::e[j]) * acceleration_stage<Dim>(j);
    }
    const auto x0 = buffer<Dim>(x_a);
    const auto v0 = buffer<Dim>(v_a);
    const double atol = absolute_tolerance, rtol = relative_tolerance;
    const double sum_x = (ex.array() / (atol + rtol * x0.array().abs().max(s.x.array().abs()))).square().sum();
    const double sum_v = (ev.array() / (atol + rtol * v0.array().abs().max(s.v.array().abs()))).square().sum();
    return std::sqrt((sum_x + sum_v) / static_cast<double>(2 * s.x.size()));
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
  void advance(M& model, double contact_limit) {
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
      stages(model, h, true);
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

  /// system.x, system.v = the continuous solution at t_a + theta (t_b - t_a).
  template <int Dim>
  void interpolate(ParticleSystem<Dim>& s, double theta) {
    const auto w = Tableau::dense_weights(theta);
    const double h = t_b_ - t_a_;
    s.x = buffer<Dim>(x_a);
    s.v = buffer<Dim>(v_a);
    for (int i = 0; i < S; ++i) {
      if (w[i] == 0.0) continue;
      s.x.noalias() += (h * w[i]) * velocity_stage<Dim>(i);
      s.v.noalias() += (h * w[i]) * acceleration_stage<Dim>(i);
    }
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
