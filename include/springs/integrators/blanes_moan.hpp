#pragma once
/// \file blanes_moan.hpp
/// The optimised symplectic Runge-Kutta-Nystrom splittings of Blanes and Moan, of orders 4 and 6.
///
/// Source: S. Blanes, P. C. Moan, "Practical symplectic partitioned Runge-Kutta and
/// Runge-Kutta-Nystrom methods", J. Comput. Appl. Math. 142 (2002) 313-330,
/// doi:10.1016/S0377-0427(01)00492-7: the methods SRKN_6^b (order 4) and SRKN_11^b (order 6) of
/// its RKN tables, chosen there by searching the free parameters of symmetric compositions
/// with more stages than the order needs for the smallest effective error E_f = s * (error
/// coefficient)^{1/order} (s = force evaluations per step). The last kick and drift of each
/// half follow from consistency (sum of kicks = sum of drifts = 1) and are computed here, so
/// the tables are exactly consistent. Both are checked by their measured convergence order
/// (tests/integrators/test_integrators_optimised.cpp): one wrong digit drops the order to 2.

#include <springs/integrators/composition.hpp>

#include <array>

namespace springs {

namespace detail {

/// SRKN_6^b: 7 kicks, 6 drifts, 6 force evaluations per step, order 4.
struct BlanesMoan4Coefficients {
  static constexpr const char* name = "blanes-moan4";
  static constexpr int order = 4;
  static constexpr double b1 = 0.0829844064174052, b2 = 0.396309801498368, b3 = -0.0390563049223486;
  static constexpr double b4 = 1.0 - 2.0 * (b1 + b2 + b3);
  static constexpr double a1 = 0.245298957184271, a2 = 0.604872665711080;
  static constexpr double a3 = 0.5 - (a1 + a2);
  static constexpr std::array<double, 7> kick{b1, b2, b3, b4, b3, b2, b1};
  static constexpr std::array<double, 6> drift{a1, a2, a3, a3, a2, a1};
};

/// SRKN_11^b: 12 kicks, 11 drifts, 11 force evaluations per step, order 6.
struct BlanesMoan6Coefficients {
  static constexpr const char* name = "blanes-moan6";
  static constexpr int order = 6;
  static constexpr double b1 = 0.0414649985182624, b2 = 0.198128671918067, b3 = -0.0400061921041533,
                          b4 = 0.0752539843015807, b5 = -0.0115113874206879;
  static constexpr double b6 = 0.5 - (b1 + b2 + b3 + b4 + b5);
  static constexpr double a1 = 0.123229775946271, a2 = 0.290553797799558, a3 = -0.127049212625417,
                          a4 = -0.246331761062075, a5 = 0.357208872795928;
  static constexpr double a6 = 1.0 - 2.0 * (a1 + a2 + a3 + a4 + a5);
  static constexpr std::array<double, 12> kick{b1, b2, b3, b4, b5, b6, b6, b5, b4, b3, b2, b1};
  static constexpr std::array<double, 11> drift{a1, a2, a3, a4, a5, a6, a5, a4, a3, a2, a1};
};

}  // namespace detail

/// Blanes-Moan SRKN_6^b: fourth order, symplectic, time-reversible, 6 force evaluations per
/// step. Its error constant is so much smaller than Forest-Ruth's (3 evaluations) that at
/// equal work its error is about 100 times smaller on the oscillator. Undamped stability limit
/// dt < 3.0/omega_max (stability.hpp, its amplification matrix), about twice Forest-Ruth's
/// 1.57/omega for twice the force evaluations. For undamped scenes (damping: first order).
using BlanesMoan4 = SymmetricComposition<detail::BlanesMoan4Coefficients>;

/// Blanes-Moan SRKN_11^b: sixth order, symplectic, time-reversible, 11 force evaluations per
/// step; the method for tight accuracy on undamped scenes. Undamped stability limit
/// dt < 5.3/omega_max (stability.hpp). For undamped scenes (damping: first order).
using BlanesMoan6 = SymmetricComposition<detail::BlanesMoan6Coefficients>;

}  // namespace springs
