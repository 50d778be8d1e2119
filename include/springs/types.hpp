#pragma once
/// \file types.hpp
/// Matrix and vector aliases shared by every part of springs.
///
/// Per-particle quantities are N x Dim matrices, one row per particle, stored row-major so that a
/// particle's coordinates are contiguous (the exercise's X(n,1), X(n,2) layout, section 2.2.4).

#include <Eigen/Core>

namespace springs {

/// N x Dim matrix of per-particle vectors (positions, velocities, forces).
template <int Dim>
using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Dim, Eigen::RowMajor>;

/// One particle's vector, as a row so that it assigns to and from a row of Matrix<Dim>.
template <int Dim>
using Vector = Eigen::Matrix<double, 1, Dim>;

using Matrix2 = Matrix<2>;
using Matrix3 = Matrix<3>;
using Vector2 = Vector<2>;
using Vector3 = Vector<3>;

/// Per-particle scalars (mass, inverse mass).
using ScalarArray = Eigen::VectorXd;

/// Angular momentum: a scalar (the z component) in 2D, a vector in 3D.
template <int Dim>
struct AngularMomentumType;
template <>
struct AngularMomentumType<2> {
  using type = double;
};
template <>
struct AngularMomentumType<3> {
  using type = Vector3;
};
template <int Dim>
using AngularMomentum = typename AngularMomentumType<Dim>::type;

/// Index of a particle or a spring.
using Index = Eigen::Index;

}  // namespace springs
