#pragma once
/// \file spring_jacobian.hpp
/// SpringJacobian: the damped springs of Eq. (5) linearised about a state, as matrix-free products.

#include <springs/particle_system.hpp>
#include <springs/spring_list.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace springs {

/// What to do with the geometric stiffness of a compressed spring (|r| < L), which is negative.
enum class GeometricStiffness {
  full,          ///< the exact Jacobian (may be indefinite under compression)
  tension_only,  ///< dropped under compression, so that K stays positive semi-definite
};

/// The springs' stiffness matrix K = -dF/dX and damping matrix C = -dF/dV at a state, per spring
/// (2x2 or 3x3 blocks on the pair a, b with signs [+ -; - +]):
///   K_s = ks [ n n^T + (1 - L/|r|) (I - n n^T) ],   C_s = kd n n^T,   n = r/|r|,  r = x_a - x_b,
/// axial stiffness plus the geometric stiffness of a spring under tension, and the damping along
/// the spring. Left out: the derivative of the damping force with respect to X (its direction
/// turns with the spring), which is of size kd |rdot|/|r| and not symmetric; a Newton iteration
/// with this Jacobian still converges, linearly where that term matters.
///
/// assemble() stores, per spring, n and the two coefficients of
///   W_s = stiffness_weight K_s + damping_weight C_s = alpha n n^T + beta (I - n n^T),
/// so that add_product() is one pass over the springs with no square root or division. Its
/// buffers are sized on the first assemble() for a spring list and reused after that.
class SpringJacobian {
 public:
  /// Linearises `springs` about the positions of `s`, weighting K by stiffness_weight
  /// [time^2 or 1] and C by damping_weight [time or 1].
  template <int Dim>
  void assemble(const SpringList& springs, const ParticleSystem<Dim>& s, double stiffness_weight,
                double damping_weight, GeometricStiffness geometric) {
    const Index count = springs.size();
    direction_.resize(count, Dim);
    axial_.resize(count);
    transverse_.resize(count);
    for (Index a = 0; a < springs.particle_count(); ++a) {
      for (Index k = springs.offsets[a]; k < springs.offsets[a + 1]; ++k) {
        const Vector<Dim> r = s.x.row(a) - s.x.row(springs.other[k]);
        const double length = r.norm();
        double tension = 1.0 - springs.rest_length[k] / length;
        if (geometric == GeometricStiffness::tension_only) tension = std::max(tension, 0.0);
        direction_.row(k) = r / length;
        axial_[k] = stiffness_weight * springs.ks[k] + damping_weight * springs.kd[k];
        transverse_[k] = stiffness_weight * springs.ks[k] * tension;
      }
    }
  }

  /// y += W u with W assembled for the same spring list:
  ///   t = alpha (n . du) n + beta (du - (n . du) n),  du = u_a - u_b;   y_a += t,  y_b -= t.
  template <class U, class Y>
  void add_product(const SpringList& springs, const Eigen::MatrixBase<U>& u, Eigen::MatrixBase<Y>& y) const {
    constexpr int Dim = U::ColsAtCompileTime;
    for (Index a = 0; a < springs.particle_count(); ++a) {
      const Vector<Dim> ua = u.row(a);
      Vector<Dim> ya = Vector<Dim>::Zero();
      for (Index k = springs.offsets[a]; k < springs.offsets[a + 1]; ++k) {
        const Index b = springs.other[k];
        const Vector<Dim> n = direction_.row(k);
        const Vector<Dim> du = ua - u.row(b);
        const double along = n.dot(du);
        const Vector<Dim> t = (axial_[k] - transverse_[k]) * along * n + transverse_[k] * du;
        ya += t;
        y.row(b) -= t;
      }
      y.row(a) += ya;
    }
  }

  /// Adds the diagonal of W, per particle and coordinate, to `diagonal` (for a Jacobi
  /// preconditioner): W_aa = sum over the springs of a of alpha n n^T + beta (I - n n^T).
  template <class Y>
  void add_diagonal(const SpringList& springs, Eigen::MatrixBase<Y>& diagonal) const {
    constexpr int Dim = Y::ColsAtCompileTime;
    for (Index a = 0; a < springs.particle_count(); ++a) {
      for (Index k = springs.offsets[a]; k < springs.offsets[a + 1]; ++k) {
        const Vector<Dim> n = direction_.row(k);
        const Vector<Dim> d = (axial_[k] - transverse_[k]) * n.cwiseAbs2() + Vector<Dim>::Constant(transverse_[k]);
        diagonal.row(a) += d;
        diagonal.row(springs.other[k]) += d;
      }
    }
  }

 private:
  Eigen::MatrixXd direction_;  ///< n of each spring, one row per spring [1]
  Eigen::VectorXd axial_;      ///< alpha: weighted stiffness along n
  Eigen::VectorXd transverse_; ///< beta: weighted geometric stiffness across n
};

}  // namespace springs
