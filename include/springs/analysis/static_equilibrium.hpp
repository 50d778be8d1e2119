#pragma once
/// \file static_equilibrium.hpp
/// The resting marble in the net, solved without dynamics: Newton's method on the spring +
/// gravity energy with the marble's contact as a stiff penalty (bonus exercise 2).

#include <springs/interrupt.hpp>
#include <springs/particle_system.hpp>
#include <springs/spring_list.hpp>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace springs::analysis {

struct StaticEquilibriumSettings {
  double g = 9.81;                 ///< gravity along -y [length/time^2]
  double penalty_start = 1e3;      ///< first contact stiffness k_c [force/length]
  double penalty_end = 1e6;        ///< last k_c; the penetration left is about (contact force)/k_c [force/length]
  double penalty_factor = 10.0;    ///< k_c grows by this factor between Newton solves
  double gradient_tolerance = 1e-7;///< stop when |grad E| < this x (total weight) [1]
  int max_iterations = 200;        ///< Newton iterations per penalty stage
  double max_move_fraction = 0.05; ///< largest move of a particle per iteration, in marble radii [1]
};

/// The answer, when `converged`: every field but `converged`, `gradient_norm` and `iterations` is
/// NaN otherwise, so that an unconverged solve cannot be read as a resting state.
struct StaticEquilibrium {
  Matrix3 x;                    ///< positions at rest (fixed particles unchanged) [length]
  double marble_y = 0.0;        ///< height of the marble's centre [length]
  double lowest_net_y = 0.0;    ///< lowest net particle [length]
  double border_reaction_y = 0.0;  ///< vertical force of the fixed border (its springs and its particles' contact with the marble) on the rest [force]
  double max_penetration = 0.0; ///< deepest particle inside the marble [length]
  double gradient_norm = 0.0;   ///< |grad E| at the end [force]
  int iterations = 0;           ///< Newton iterations in all
  bool converged = false;       ///< |grad E| < gradient_tolerance x (total weight) at k_c = penalty_end
  bool interrupted = false;     ///< a stop request (interrupt_requested()) ended the solve, unconverged
};

/// Minimises, over the free particles' positions (the marble included),
///   E(x) = sum_springs 1/2 ks (|r| - L)^2 + sum_free m g y + sum_p 1/2 k_c max(0, R - |x_p - X|)^2,
/// the last term the marble's contact with net particle p (X the marble's centre), by Newton's
/// method with a backtracking line search on E, the stiffness k_c raised stage by stage from
/// penalty_start to penalty_end (each stage starts from the last one's solution), and each step
/// cut so that no particle moves more than max_move_fraction x R (E has no lower bound for a
/// marble below the net, so the iteration must not jump there). The Hessian
/// blocks are, per spring, ks [r^ r^T + max(0, 1 - L/|r|) (I - r^ r^T)] (the geometric part
/// clipped at 0 so that the matrix stays positive semidefinite: exact for the stretched springs
/// of a pre-tensioned net), and k_c n n^T per contact (its negative curvature term dropped); a
/// diagonal shift (from 1e-9 x the largest diagonal, raised until the LDL^T pivots are positive
/// and the step descends) keeps the marble's sideways directions regular while it touches a
/// single particle. Solved with Eigen's SimplicialLDLT, whose symbolic analysis (ordering and
/// elimination tree) holds for one sparsity pattern only: the contact blocks come and go as
/// particles touch and leave the marble, so the pattern is compared at every iteration and
/// analysed again when it changed (factorising a new pattern with an old analysis writes past
/// the factor's storage).
///
/// `s` gives the masses, the fixed particles and the start. The marble should start well inside
/// the net (e.g. its centre half a radius above the flat net, so that many particles touch it):
/// the contact term is its only coupling, and a marble touching one particle can slip off it.
/// Net particles are those below `marble`. The result is unconverged (see StaticEquilibrium) when
/// the last stage ends without |grad E| < gradient_tolerance x weight, or when no shift gives a
/// descent direction.
inline StaticEquilibrium solve_static_equilibrium(const ParticleSystem<3>& s, const SpringList& springs, Index marble,
                                                  double radius, const StaticEquilibriumSettings& st = {}) {
  const Index n = s.size();
  std::vector<Index> dof(static_cast<std::size_t>(n), -1);
  Index unknowns = 0;
  for (Index p = 0; p < n; ++p) {
    if (!s.is_fixed(p)) dof[static_cast<std::size_t>(p)] = 3 * unknowns++;
  }
  const Index size = 3 * unknowns;
  double free_weight = 0.0;
  for (Index p = 0; p < n; ++p) {
    if (!s.is_fixed(p)) free_weight += s.mass[p] * st.g;
  }
  Matrix3 x = s.x;

  auto energy = [&](const Matrix3& y, double kc) {
    double e = 0.0;
    for (Index a = 0; a < springs.particle_count(); ++a) {
      for (Index k = springs.offsets[a]; k < springs.offsets[a + 1]; ++k) {
        const double stretch = (y.row(a) - y.row(springs.other[k])).norm() - springs.rest_length[k];
        e += 0.5 * springs.ks[k] * stretch * stretch;
      }
    }
    for (Index p = 0; p < n; ++p) {
      if (!s.is_fixed(p)) e += s.mass[p] * st.g * y(p, 1);
    }
    for (Index p = 0; p < marble; ++p) {
      const double depth = radius - (y.row(p) - y.row(marble)).norm();
      if (depth > 0.0) e += 0.5 * kc * depth * depth;
    }
    return e;
  };

  Eigen::VectorXd grad(size), step(size);
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::SparseMatrix<double> hessian(size, size);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  std::vector<int> analysed_outer, analysed_inner;  // the pattern solver's analysis is for
  auto add_block = [&](Index a, Index b, const Eigen::Matrix3d& m) {
    const Index da = dof[static_cast<std::size_t>(a)], db = dof[static_cast<std::size_t>(b)];
    if (da < 0 || db < 0) return;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) triplets.emplace_back(da + i, db + j, m(i, j));
    }
  };
  auto add_grad = [&](Index a, const Eigen::Vector3d& v) {
    const Index da = dof[static_cast<std::size_t>(a)];
    if (da >= 0) grad.segment<3>(da) += v;
  };
  // Gradient and Hessian of E at x.
  auto linearise = [&](double kc) {
    grad.setZero();
    triplets.clear();
    const Eigen::Matrix3d eye = Eigen::Matrix3d::Identity();
    // Every diagonal block is in the pattern (a marble touching nothing has no other entry), so
    // the shift below changes values only, never the pattern.
    for (Index p = 0; p < n; ++p) add_block(p, p, Eigen::Matrix3d::Zero());
    for (Index a = 0; a < springs.particle_count(); ++a) {
      for (Index k = springs.offsets[a]; k < springs.offsets[a + 1]; ++k) {
        const Index b = springs.other[k];
        const Eigen::Vector3d r = (x.row(a) - x.row(b)).transpose();
        const double l = r.norm();
        const Eigen::Vector3d u = r / l;
        const double ks = springs.ks[k], rest = springs.rest_length[k];
        add_grad(a, ks * (l - rest) * u);
        add_grad(b, -ks * (l - rest) * u);
        const Eigen::Matrix3d K = ks * (u * u.transpose() + std::max(0.0, 1.0 - rest / l) * (eye - u * u.transpose()));
        add_block(a, a, K);
        add_block(b, b, K);
        add_block(a, b, -K);
        add_block(b, a, -K);
      }
    }
    for (Index p = 0; p < n; ++p) add_grad(p, Eigen::Vector3d(0.0, s.mass[p] * st.g, 0.0));
    for (Index p = 0; p < marble; ++p) {
      const Eigen::Vector3d d = (x.row(p) - x.row(marble)).transpose();
      const double dist = d.norm();
      const double depth = radius - dist;
      if (!(depth > 0.0) || !(dist > 0.0)) continue;
      const Eigen::Vector3d nrm = d / dist;
      add_grad(p, -kc * depth * nrm);
      add_grad(marble, kc * depth * nrm);
      const Eigen::Matrix3d K = kc * nrm * nrm.transpose();
      add_block(p, p, K);
      add_block(marble, marble, K);
      add_block(p, marble, -K);
      add_block(marble, p, -K);
    }
    hessian.setFromTriplets(triplets.begin(), triplets.end());
  };
  // The symbolic analysis, redone when the pattern differs from the one it was made for.
  auto analyse_if_changed = [&]() {
    const int* outer = hessian.outerIndexPtr();
    const int* inner = hessian.innerIndexPtr();
    const auto columns = static_cast<std::size_t>(hessian.outerSize()) + 1;
    const auto entries = static_cast<std::size_t>(hessian.nonZeros());
    if (analysed_outer.size() == columns && analysed_inner.size() == entries &&
        std::equal(outer, outer + columns, analysed_outer.begin()) &&
        std::equal(inner, inner + entries, analysed_inner.begin())) {
      return;
    }
    solver.analyzePattern(hessian);
    analysed_outer.assign(outer, outer + columns);
    analysed_inner.assign(inner, inner + entries);
  };
  // Solves (H + shift I) step = -grad, raising the shift until the factorisation is positive
  // definite and the step goes downhill (round-off can leave LDL^T of a semidefinite H with a
  // negative pivot). Returns the slope grad . step, or 0 if no shift gave a descent direction.
  auto newton_step = [&]() {
    analyse_if_changed();
    double largest = 0.0;
    for (Index i = 0; i < size; ++i) largest = std::max(largest, hessian.coeff(i, i));
    double shift = 1e-9 * largest, added = 0.0;
    for (int attempt = 0; attempt < 12; ++attempt, shift *= 100.0) {
      for (Index i = 0; i < size; ++i) hessian.coeffRef(i, i) += shift - added;
      added = shift;
      solver.factorize(hessian);
      if (solver.info() != Eigen::Success || !(solver.vectorD().minCoeff() > 0.0)) continue;
      step = solver.solve(-grad);
      const double slope = grad.dot(step);
      if (slope < 0.0) return slope;
    }
    return 0.0;
  };

  StaticEquilibrium out;
  double kc = st.penalty_start;
  bool stuck = false;  // no descent direction: the solve ends unconverged
  while (!stuck) {
    bool stage_converged = false;
    for (int it = 0; it < st.max_iterations; ++it) {
      linearise(kc);
      out.gradient_norm = grad.norm();
      if (out.gradient_norm < st.gradient_tolerance * free_weight) {
        stage_converged = true;
        break;
      }
      // A stop request (a signal) ends the solve unconverged; an iteration of a large net takes
      // about a second (its factorisation cannot be cut short).
      if (interrupt_requested()) {
        out.interrupted = stuck = true;
        break;
      }
      const double slope = newton_step();
      if (!(slope < 0.0)) {
        stuck = true;
        break;
      }
      ++out.iterations;
      const double e0 = energy(x, kc);
      // Trust region: no particle moves more than max_move per iteration, so the marble cannot
      // leave the net in one step (E is unbounded below for a marble below the net).
      double largest_move = 0.0;
      for (Index i = 0; i < unknowns; ++i) largest_move = std::max(largest_move, step.segment<3>(3 * i).norm());
      double alpha = largest_move > st.max_move_fraction * radius ? st.max_move_fraction * radius / largest_move : 1.0;
      Matrix3 trial = x;
      for (int ls = 0; ls < 40; ++ls) {
        trial = x;
        for (Index p = 0; p < n; ++p) {
          const Index d = dof[static_cast<std::size_t>(p)];
          if (d >= 0) trial.row(p) += alpha * step.segment<3>(d).transpose();
        }
        if (energy(trial, kc) <= e0 + 1e-4 * alpha * slope) break;
        alpha *= 0.5;
      }
      x = trial;
    }
    if (kc >= st.penalty_end) {
      out.converged = stage_converged && !stuck;
      break;
    }
    kc = std::min(kc * st.penalty_factor, st.penalty_end);
  }
  if (!out.converged) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out.x = Matrix3::Constant(x.rows(), x.cols(), nan);
    out.marble_y = out.lowest_net_y = out.border_reaction_y = out.max_penetration = nan;
    return out;
  }
  out.x = x;
  out.marble_y = x(marble, 1);
  out.lowest_net_y = x.col(1).head(marble).minCoeff();
  for (Index p = 0; p < marble; ++p) {
    out.max_penetration = std::max(out.max_penetration, radius - (x.row(p) - x.row(marble)).norm());
  }
  // Border reaction: the forces the fixed particles exert on the free ones, summed: through
  // their springs, and through their contact with the marble (the penalty force k_c depth n).
  double reaction = 0.0;
  for (Index a = 0; a < springs.particle_count(); ++a) {
    for (Index k = springs.offsets[a]; k < springs.offsets[a + 1]; ++k) {
      const Index b = springs.other[k];
      if (s.is_fixed(a) == s.is_fixed(b)) continue;
      const Vector3 r = x.row(a) - x.row(b);
      const double l = r.norm();
      const Vector3 f_on_a = -springs.ks[k] * (l - springs.rest_length[k]) * r / l;
      reaction += s.is_fixed(a) ? -f_on_a[1] : f_on_a[1];
    }
  }
  for (Index p = 0; p < marble; ++p) {
    if (!s.is_fixed(p)) continue;
    const Vector3 d = x.row(marble) - x.row(p);
    const double depth = radius - d.norm();
    if (depth > 0.0) reaction += kc * depth * d[1] / d.norm();
  }
  out.border_reaction_y = reaction;
  return out;
}

}  // namespace springs::analysis
