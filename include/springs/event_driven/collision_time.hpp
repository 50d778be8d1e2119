#pragma once
/// \file collision_time.hpp
/// Exact contact times of free-flying hard spheres and the elastic impulses at contact, the two
/// kernels of the event-driven driver (HardSphereGas). Units are whatever the caller uses; the gas
/// of bonus exercise 3 uses SI throughout (m, s, kg).

#include <springs/types.hpp>

#include <cmath>
#include <limits>

namespace springs::event_driven {

/// "Never": the time returned when no contact lies ahead.
inline constexpr double never = std::numeric_limits<double>::infinity();

/// Time from now until two spheres at separation dr = x_i - x_j with relative velocity
/// dv = v_i - v_j touch (|dr + dv t| = sigma, sigma = r_i + r_j), or `never`.
///
/// With b = dr.dv, a = |dv|^2 and c = |dr|^2 - sigma^2 the contact is the smaller root of
///   a t^2 + 2 b t + c = 0,   t = (-b - sqrt(b^2 - a c)) / a.
/// Only approaching pairs (b < 0) can collide, so a pair that has just touched and separated
/// (b >= 0) never re-collides. Two cancellations of the textbook form are avoided:
/// - the discriminant b^2 - a c subtracts two nearly equal numbers for a distant, grazing pair;
///   by Lagrange's identity it equals a (sigma^2 - |d|^2), with d = dr - (b/a) dv the miss vector
///   (the separation at closest approach), which is computed without that loss;
/// - the root is taken as t = c / (-b + sqrt(b^2 - a c)), whose denominator is at least -b > 0,
///   so -b and the square root never cancel.
/// An approaching pair that already overlaps by round-off (c <= 0) collides at once (t = 0), so
/// the overlap is undone instead of growing.
///
/// `horizon` (default: none) is a time beyond which the caller has no use for the contact; a pair
/// that surely touches only later returns `never` early, without the division and the root:
/// since sqrt(b^2 - a c) <= -b, the contact is no earlier than c / (-2 b). Likewise a pair whose
/// textbook discriminant b^2 - a c is negative by far more than its round-off (a relative 1e-8
/// of b^2, against about 1e-16) surely misses. Neither shortcut changes a returned time.
template <int Dim>
inline double pair_contact_time(const Vector<Dim>& dr, const Vector<Dim>& dv, double sigma, double horizon = never) {
  const double b = dr.dot(dv);
  if (!(b < 0.0)) return never;
  const double c = dr.squaredNorm() - sigma * sigma;
  if (c <= 0.0) return 0.0;
  if (c > -2.0 * b * horizon) return never;  // touches after the horizon, if at all
  const double a = dv.squaredNorm();
  if (b * b - a * c < -1e-8 * b * b) return never;  // surely passes by
  const double miss2 = (dr - (b / a) * dv).squaredNorm();
  if (miss2 >= sigma * sigma) return never;  // they pass each other
  const double discriminant = a * (sigma * sigma - miss2);
  return c / (-b + std::sqrt(discriminant));
}

/// Time from now until a sphere centre at distance `gap` (>= 0 ahead of it) from the plane it can
/// reach, closing on that plane at speed `closing` = (v - w).n (n the plane's normal pointing
/// away from the sphere, w the plane's velocity), or `never` if it is not closing. A gap that
/// round-off made negative counts as contact now.
inline double plane_contact_time(double gap, double closing) {
  if (!(closing > 0.0)) return never;
  return gap > 0.0 ? gap / closing : 0.0;
}

/// Elastic collision of two spheres of masses m_i, m_j at contact with unit normal n (from j to
/// i): the normal components exchange as in a 1D elastic collision, the tangential ones stay,
///   v_i' = v_i - (2 m_j / (m_i + m_j)) (dv.n) n,   v_j' = v_j + (2 m_i / (m_i + m_j)) (dv.n) n,
/// with dv = v_i - v_j. Momentum and kinetic energy are conserved exactly (in exact arithmetic).
/// Returns the impulse on sphere i, J = m_i (v_i' - v_i) [mass velocity].
template <int Dim>
inline Vector<Dim> elastic_pair_impulse(const Vector<Dim>& n, const Vector<Dim>& dv, double m_i, double m_j) {
  const double reduced_mass = m_i * m_j / (m_i + m_j);
  return (-2.0 * reduced_mass * dv.dot(n)) * n;
}

/// Velocity component perpendicular to a wall moving at w (same axis) after an elastic
/// reflection: in the wall's frame v - w changes sign, so in the lab frame v' = 2 w - v.
inline double reflect_off_moving_wall(double v, double w) { return 2.0 * w - v; }

}  // namespace springs::event_driven
