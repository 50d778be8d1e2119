#pragma once
/// \file force_jacobian.hpp
/// ForceJacobian: a ForceSet linearised about a state, for the implicit integrators.

#include <springs/forces/force_set.hpp>
#include <springs/forces/gravity.hpp>
#include <springs/forces/linear_drag.hpp>
#include <springs/forces/random_force.hpp>
#include <springs/forces/spring_force.hpp>
#include <springs/forces/spring_jacobian.hpp>

#include <tuple>

namespace springs {

/// The weighted Jacobian  W = stiffness_weight K + damping_weight C  of every term of a
/// ForceSet, K = -dF/dX and C = -dF/dV, applied matrix-free. Per term:
///   SpringForce: K and C of SpringJacobian (geometric stiffness under tension only, so W is
///                positive semi-definite and M + W symmetric positive definite);
///   LinearDrag:  C = c I;
///   Gravity:     constant, no Jacobian;
///   RandomForce: independent of X and V (a new draw each evaluation), no Jacobian.
/// A new force term needs its own linearise() overload here, so none is silently left out.
/// At most one SpringForce term per ForceSet (ForceSet::get<T> needs the types distinct anyway).
class ForceJacobian {
 public:
  template <int Dim, class... Terms>
  void assemble(const ForceSet<Terms...>& forces, const ParticleSystem<Dim>& s, double stiffness_weight,
                double damping_weight) {
    springs_ = nullptr;
    drag_ = 0.0;
    std::apply([&](const auto&... term) { (linearise(term, s, stiffness_weight, damping_weight), ...); },
               forces.terms);
  }

  /// y += W u.
  template <class U, class Y>
  void add_product(const Eigen::MatrixBase<U>& u, Eigen::MatrixBase<Y>& y) const {
    if (springs_) spring_.add_product(*springs_, u, y);
    if (drag_ != 0.0) y.noalias() += drag_ * u;
  }

  /// diagonal += diag(W), per particle and coordinate.
  template <class Y>
  void add_diagonal(Eigen::MatrixBase<Y>& diagonal) const {
    if (springs_) spring_.add_diagonal(*springs_, diagonal);
    diagonal.array() += drag_;
  }

 private:
  template <int Dim>
  void linearise(const SpringForce& f, const ParticleSystem<Dim>& s, double wk, double wc) {
    springs_ = &f.springs;
    spring_.assemble(f.springs, s, wk, wc, GeometricStiffness::tension_only);
  }
  template <int Dim>
  void linearise(const LinearDrag& f, const ParticleSystem<Dim>&, double, double wc) {
    drag_ += wc * f.coefficient;
  }
  template <int Dim>
  void linearise(const Gravity&, const ParticleSystem<Dim>&, double, double) {}
  template <int Dim>
  void linearise(const RandomForce&, const ParticleSystem<Dim>&, double, double) {}

  const SpringList* springs_ = nullptr;
  SpringJacobian spring_;
  double drag_ = 0.0;  ///< damping_weight times the summed drag coefficients [mass]
};

}  // namespace springs
