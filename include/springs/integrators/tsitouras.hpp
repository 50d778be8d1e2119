#pragma once
/// \file tsitouras.hpp
/// The Tsitouras 5(4) embedded Runge-Kutta pair with its continuous (dense) output.
///
/// Source: Ch. Tsitouras, "Runge-Kutta pairs of order 5(4) satisfying only the first column
/// simplifying assumption", Computers & Mathematics with Applications 62 (2011) 770-775,
/// Table 1 (tableau, embedded weights) and its continuous extension of order 4 (the b_i(theta)
/// polynomials below, in the factored form of that paper's supplement as used by Julia's
/// OrdinaryDiffEq Tsit5). Compared with Dormand-Prince 5(4) it drops the row simplifying
/// assumptions and spends the freedom on a smaller principal error: at equal force evaluations
/// (6 per step, FSAL) its error is lower, so the same tolerance costs fewer steps. Orders
/// checked by the tests (5 at fixed step, dense output at mid-step): a wrong digit drops them.

#include <springs/integrators/embedded_runge_kutta.hpp>

#include <array>

namespace springs {
namespace detail {

/// Butcher tableau of Tsit5: 7 stages, FSAL (c_7 = 1, a_7j = b_j), b the fifth-order weights
/// and e = b - b_hat the difference to the embedded fourth-order ones.
struct Tsitouras54Tableau {
  static constexpr const char* name = "tsit5";
  static constexpr const char* fixed_step_name = "tsit5-fixed";
  static constexpr int order = 5;
  static constexpr int embedded_order = 4;
  static constexpr int stages = 7;
  /// h |lambda| up to which the adaptive method lets a stiff mode go: the real-axis end of the
  /// fixed-step stability region, 3.507 (stability.hpp). As for Dormand-Prince, an undamped
  /// oscillation is held by the error test: on the imaginary axis |R(iy)| <= 1 only up to
  /// y = 0.478 [1].
  static constexpr double stability_radius = 3.5;

  static constexpr std::array<double, 7> c{0.0, 0.161, 0.327, 0.9, 0.9800255409045097, 1.0, 1.0};
  static constexpr std::array<std::array<double, 7>, 7> a{{
      {0, 0, 0, 0, 0, 0, 0},
      {0.161, 0, 0, 0, 0, 0, 0},
      {-0.008480655492356989, 0.335480655492357, 0, 0, 0, 0, 0},
      {2.897153057105493, -6.359448489975075, 4.3622954328695815, 0, 0, 0, 0},
      {5.325864828439257, -11.748883564062828, 7.4955393428898365, -0.09249506636175525, 0, 0, 0},
      {5.86145544294642, -12.92096931784711, 8.159367898576159, -0.071584973281401, -0.028269050394068383, 0, 0},
      {0.09646076681806523, 0.01, 0.4798896504144996, 1.379008574103742, -3.290069515436081, 2.324710524099774, 0},
  }};
  static constexpr std::array<double, 7> b{0.09646076681806523, 0.01, 0.4798896504144996, 1.379008574103742,
                                           -3.290069515436081,  2.324710524099774, 0.0};
  static constexpr std::array<double, 7> e{0.00178001105222577714, 0.0008164344596567469, -0.007880878010261995,
                                           0.1447110071732629,     -0.5823571654525552,   0.45808210592918697,
                                           -1.0 / 66.0};

  /// Weights w_i(theta) of the continuous solution y(t + theta h) = y + h sum_i w_i k_i:
  /// quartic polynomials with w_i(0) = 0, w_i(1) = b_i.
  static std::array<double, 7> dense_weights(double t) {
    const double t2 = t * t;
    return {-1.0530884977290216 * t * (t - 1.3299890189751412) * (t2 - 1.4364028541716351 * t + 0.7139816917074209),
            0.1017 * t2 * (t2 - 2.1966568338249754 * t + 1.2949852507374631),
            2.490627285651252793 * t2 * (t2 - 2.38535645472061657 * t + 1.57803468208092486),
            -16.54810288924490272 * (t - 1.21712927295533244) * (t - 0.61620406037800089) * t2,
            47.37952196281928122 * (t - 1.203071208372362603) * (t - 0.658047292653547382) * t2,
            -34.87065786149660974 * (t - 1.2) * (t - 0.666666666666666667) * t2,
            2.5 * (t - 1.0) * (t - 0.6) * t2};
  }
};

}  // namespace detail

/// Tsitouras 5(4), error-controlled (atol, rtol), PI step control, dense output
/// (embedded_runge_kutta.hpp): like dopri5, usually cheaper at equal error.
using Tsitouras5 = EmbeddedRungeKutta<detail::Tsitouras54Tableau, true>;

/// The same tableau at fixed step: fifth order, 6 force evaluations per step; undamped
/// stability limit dt < 0.478/omega_max, overdamped 3.507/c (stability.hpp).
using Tsitouras5Fixed = EmbeddedRungeKutta<detail::Tsitouras54Tableau, false>;

}  // namespace springs
