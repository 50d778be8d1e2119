#pragma once
/// \file dormand_prince.hpp
/// The Dormand-Prince 5(4) embedded Runge-Kutta pair with its continuous (dense) output.
///
/// Source: J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta formulae",
/// J. Comput. Appl. Math. 6 (1980) 19-26 (the RK5(4)7M tableau); the dense output of order 4
/// from Hairer, Norsett, Wanner, Solving Ordinary Differential Equations I, 2nd ed. (1993),
/// Sect. II.6 (Dormand and Prince's 1986 continuous extension, as in Hairer's code DOPRI5,
/// subroutine CONTD5). Orders checked by the tests (5 at fixed step, 4 for the dense output at
/// mid-step): a wrong digit drops them to 1 or 2.

#include <springs/integrators/embedded_runge_kutta.hpp>

#include <array>

namespace springs {
namespace detail {

/// Butcher tableau of RK5(4)7M: 7 stages, the last at c = 1 with a_7j = b_j, so the seventh
/// stage's derivative is the next step's first (FSAL: 6 new force evaluations per step).
/// b is the fifth-order solution, e = b - b_hat the difference to the embedded fourth-order one.
struct DormandPrince54Tableau {
  static constexpr const char* name = "dopri5";
  static constexpr const char* fixed_step_name = "dopri5-fixed";
  static constexpr int order = 5;
  static constexpr int embedded_order = 4;
  static constexpr int stages = 7;
  /// h |lambda| up to which the adaptive method lets a stiff mode go (the stiffness cap of
  /// embedded_runge_kutta.hpp): the real-axis end of the fixed-step stability region, 3.307
  /// (stability.hpp; Hairer's DOPRI5 warns of stiffness at 3.25). On the imaginary axis the
  /// stability polynomial R(z) = sum_{k<=5} z^k/k! + z^6/600 has |R(iy)| <= 1 only up to
  /// y = 0.997 and grows by 3e-3 per step at y = 1.5, 0.03 at y = 2: there the error test,
  /// not the cap, holds the step of a resolved oscillation [1].
  static constexpr double stability_radius = 3.3;

  static constexpr std::array<double, 7> c{0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0, 1.0};
  static constexpr std::array<std::array<double, 7>, 7> a{{
      {0, 0, 0, 0, 0, 0, 0},
      {1.0 / 5, 0, 0, 0, 0, 0, 0},
      {3.0 / 40, 9.0 / 40, 0, 0, 0, 0, 0},
      {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0, 0},
      {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0, 0},
      {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656, 0, 0},
      {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84, 0},
  }};
  static constexpr std::array<double, 7> b{35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84, 0};
  static constexpr std::array<double, 7> e{71.0 / 57600,      0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200,
                                           22.0 / 525, -1.0 / 40};

  /// Weights w_i(theta) of the continuous solution y(t + theta h) = y + h sum_i w_i k_i,
  /// theta in [0, 1]: Hairer's CONTD5,
  ///   y(t + theta h) = y + theta r1 + theta (1 - theta) r2 + theta^2 (1 - theta) r3
  ///                    + theta^2 (1 - theta)^2 r4,
  ///   r1 = h sum b_i k_i,  r2 = h k_1 - r1,  r3 = 2 r1 - h k_1 - h k_7,  r4 = h sum d_i k_i,
  /// written out per stage. w_i(1) = b_i (the step's own solution), sum_i w_i = theta.
  static std::array<double, 7> dense_weights(double theta) {
    constexpr std::array<double, 7> d{-12715105075.0 / 11282082432.0, 0.0, 87487479700.0 / 32700410799.0,
                                      -10690763975.0 / 1880347072.0,  701980252875.0 / 199316789632.0,
                                      -1453857185.0 / 822651844.0,    69997945.0 / 29380423.0};
    const double t = theta, u = 1.0 - theta;
    std::array<double, 7> w{};
    for (int i = 0; i < 7; ++i) {
      const double first = i == 0 ? 1.0 : 0.0, last = i == 6 ? 1.0 : 0.0;
      w[i] = t * b[i] + t * u * (first - b[i]) + t * t * u * (2.0 * b[i] - first - last) + t * t * u * u * d[i];
    }
    return w;
  }
};

}  // namespace detail

/// Dormand-Prince 5(4), error-controlled (atol, rtol), PI step control, dense output: the
/// method for a requested accuracy on smooth scenes, damped or not (embedded_runge_kutta.hpp).
using DormandPrince5 = EmbeddedRungeKutta<detail::DormandPrince54Tableau, true>;

/// The same tableau at fixed step: fifth order, 6 force evaluations per step; undamped
/// stability limit dt < 3.31/omega_max (stability.hpp).
using DormandPrince5Fixed = EmbeddedRungeKutta<detail::DormandPrince54Tableau, false>;

}  // namespace springs
