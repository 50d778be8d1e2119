#pragma once
/// \file particle_system.hpp
/// ParticleSystem<Dim>: the hot state of N point masses (section 2.2.4 of the exercise).

#include <springs/types.hpp>

#include <Eigen/Geometry>

#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace springs {

/// Positions, velocities and forces of N point particles as N x Dim matrices, with per-particle
/// mass and inverse mass. An inverse mass of 0 marks a fixed particle: forces act on it but do
/// not move it (the border of an elastic net).
///
/// Which instant `v` holds depends on the integrator: leap-frog keeps v at half steps
/// (v^{n-1/2}); use Integrator::synchronized_velocity for quantities at integer steps.
template <int Dim>
class ParticleSystem {
  static_assert(Dim == 2 || Dim == 3, "springs supports 2D and 3D systems");

 public:
  static constexpr int dimension = Dim;
  using MatrixType = Matrix<Dim>;
  using VectorType = Vector<Dim>;

  MatrixType x;                ///< positions [length], one row per particle
  MatrixType v;                ///< velocities [length/time]
  MatrixType f;                ///< total force on each particle [mass length/time^2]
  ScalarArray mass;            ///< mass [mass]; kept for fixed particles too (energies, display)
  ScalarArray inverse_mass;    ///< 1/mass [1/mass]; 0 for a fixed particle

  ParticleSystem() = default;

  /// A system of `n` particles at the origin, at rest, each of mass `m`.
  explicit ParticleSystem(Index n, double m = 1.0) { resize(n, m); }

  /// Resizes to `n` particles at rest at the origin, each of mass `m`.
  void resize(Index n, double m = 1.0) {
    if (!(m > 0.0) || !std::isfinite(m)) {
      throw std::invalid_argument("particle mass must be positive and finite, got " + std::to_string(m));
    }
    x.setZero(n, Dim);
    v.setZero(n, Dim);
    f.setZero(n, Dim);
    mass.setConstant(n, m);
    inverse_mass.setConstant(n, 1.0 / m);
  }

  Index size() const { return x.rows(); }

  /// Sets the mass of particle i [mass]; must be positive and finite.
  void set_mass(Index i, double m) {
    if (!(m > 0.0) || !std::isfinite(m)) {
      throw std::invalid_argument("mass of particle " + std::to_string(i) + " must be positive and finite, got " +
                                  std::to_string(m));
    }
    mass[i] = m;
    inverse_mass[i] = is_fixed(i) ? 0.0 : 1.0 / m;
  }

  /// Fixes particle i in place (inverse mass 0, velocity 0) or frees it again.
  void set_fixed(Index i, bool fixed = true) {
    inverse_mass[i] = fixed ? 0.0 : 1.0 / mass[i];
    if (fixed) v.row(i).setZero();
  }

  bool is_fixed(Index i) const { return inverse_mass[i] == 0.0; }

  double total_mass() const { return mass.sum(); }

  /// Centre of mass  X_cm = sum m_i x_i / sum m_i  [length].
  VectorType centre_of_mass() const { return (mass.transpose() * x) / total_mass(); }

  /// Mass-weighted mean of a velocity matrix `vel` (defaults to the stored v) [length/time].
  VectorType centre_of_mass_velocity(const MatrixType& vel) const { return (mass.transpose() * vel) / total_mass(); }
  VectorType centre_of_mass_velocity() const { return centre_of_mass_velocity(v); }

  /// Total linear momentum  P = sum m_i v_i  [mass length/time].
  VectorType linear_momentum(const MatrixType& vel) const { return mass.transpose() * vel; }
  VectorType linear_momentum() const { return linear_momentum(v); }

  /// Angular momentum about the centre of mass,  L = sum m_i (x_i - X_cm) x (v_i - V_cm)
  /// [mass length^2/time]; the z component in 2D (sum m (x v_y - y v_x), exercise 2d).
  AngularMomentum<Dim> angular_momentum(const MatrixType& vel) const {
    const VectorType xc = centre_of_mass();
    const VectorType vc = centre_of_mass_velocity(vel);
    if constexpr (Dim == 2) {
      double l = 0.0;
      for (Index i = 0; i < size(); ++i) {
        const VectorType r = x.row(i) - xc;
        const VectorType u = vel.row(i) - vc;
        l += mass[i] * (r[0] * u[1] - r[1] * u[0]);
      }
      return l;
    } else {
      Vector3 l = Vector3::Zero();
      for (Index i = 0; i < size(); ++i) {
        const Vector3 r = x.row(i) - xc;
        const Vector3 u = vel.row(i) - vc;
        l += mass[i] * r.cross(u);
      }
      return l;
    }
  }
  AngularMomentum<Dim> angular_momentum() const { return angular_momentum(v); }

  /// Index of the first particle whose position or velocity is not finite, or -1.
  /// Looks at the exponent bits (all ones for NaN and infinity) with integer operations: no
  /// floating-point exception (Eigen's allFinite() computes x - x, an invalid operation for an
  /// infinite x), and a loop the compiler vectorises, since run() checks every step.
  Index first_non_finite() const {
    if (!has_non_finite(x.data(), x.size()) && !has_non_finite(v.data(), v.size())) return -1;
    for (Index i = 0; i < size(); ++i) {
      for (int d = 0; d < Dim; ++d) {
        if (!std::isfinite(x(i, d)) || !std::isfinite(v(i, d))) return i;
      }
    }
    return -1;
  }

 private:
  static bool has_non_finite(const double* p, Index n) {
    constexpr std::uint64_t exponent = 0x7ff0000000000000ULL;
    std::uint64_t bad = 0;
    for (Index k = 0; k < n; ++k) {
      std::uint64_t bits;
      std::memcpy(&bits, p + k, sizeof bits);
      bad |= static_cast<std::uint64_t>((bits & exponent) == exponent);
    }
    return bad != 0;
  }
};

using ParticleSystem2 = ParticleSystem<2>;
using ParticleSystem3 = ParticleSystem<3>;

}  // namespace springs
