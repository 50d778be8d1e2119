#pragma once
/// \file scratch.hpp
/// Scratch<Count>: work matrices of an integrator, allocated in start() and reused by step().

#include <springs/types.hpp>

#include <Eigen/Core>

#include <array>

namespace springs::detail {

/// Count buffers of N x Dim values for an integrator that is not a template on Dim (so that
/// with_integrator can make it before the model is known): resize() allocates in start(),
/// get<Dim>(i) views buffer i as an N x Dim row-major matrix without allocating.
template <int Count>
class Scratch {
 public:
  void resize(Index rows, int dim) {
    for (auto& b : storage_) b.resize(rows * dim);
    rows_ = rows;
  }

  template <int Dim>
  Eigen::Map<Matrix<Dim>> get(int i) {
    return Eigen::Map<Matrix<Dim>>(storage_[static_cast<std::size_t>(i)].data(), rows_, Dim);
  }

 private:
  std::array<Eigen::VectorXd, Count> storage_;
  Index rows_ = 0;
};

}  // namespace springs::detail
