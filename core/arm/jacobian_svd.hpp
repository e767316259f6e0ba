// The singular value decomposition of a 6 x N arm Jacobian (N >= 6), heap-free on every target.
// Eigen's JacobiSVD of a non-square matrix runs a QR preconditioner whose blocked Householder
// products reference the allocator on some targets; the Jacobian is therefore padded with
// N - 6 zero rows to a square N x N matrix and decomposed with two-sided Jacobi rotations only
// (NoQRPreconditioner). The padding adds N - 6 zero singular values at the end and leaves the
// first six singular values and right singular vectors those of J; the first six rows of U's
// first six columns are J's left singular vectors.
#pragma once

#include <Eigen/SVD>

#include "core/arm/arm_model.hpp"

namespace gcmsc {

template <int N>
class JacobianSvd {
 public:
  static_assert(N >= 6, "a 6 x N Jacobian with N >= 6");
  using Square = Eigen::Matrix<double, N, N>;

  /// @param options Eigen::ComputeFullU and/or Eigen::ComputeFullV
  JacobianSvd(const Jacobian<N>& j, unsigned int options) : svd_(pad(j), options) {}

  /// k-th singular value of J, descending, k = 0..5.
  [[nodiscard]] double sigma(int k) const { return svd_.singularValues()(k); }
  /// k-th left singular vector of J (needs ComputeFullU), k = 0..5.
  [[nodiscard]] Vec6 u(int k) const { return svd_.matrixU().col(k).template head<6>(); }
  /// k-th right singular vector (needs ComputeFullV), k = 0..N-1.
  [[nodiscard]] JointVec<N> v(int k) const { return svd_.matrixV().col(k); }

 private:
  static Square pad(const Jacobian<N>& j) {
    Square m = Square::Zero();
    m.template topRows<6>() = j;
    return m;
  }
  Eigen::JacobiSVD<Square, Eigen::NoQRPreconditioner> svd_;
};

}  // namespace gcmsc
