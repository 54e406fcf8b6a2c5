#include "odometry/registration.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>

#include "sim/error.hpp"

namespace raydar {

RobustKernel::Type robust_kernel_type(const std::string& name) {
  if (name == "none") return RobustKernel::Type::None;
  if (name == "huber") return RobustKernel::Type::Huber;
  if (name == "cauchy") return RobustKernel::Type::Cauchy;
  if (name == "geman_mcclure") return RobustKernel::Type::GemanMcClure;
  throw UsageError("robust kernel '" + name + "': allowed are none, huber, cauchy, geman_mcclure");
}

namespace detail {

bool solve_step(const Mat6& H, const Vec6& b, double lambda, bool four_dof, Vec6* xi) {
  xi->setZero();
  // A Newton Hessian (NDT) may be indefinite away from the optimum: shift it to positive
  // definite before damping (modified Newton; Nocedal & Wright §3.4), so every step descends.
  const auto shift_of = [](const auto& A) {
    Eigen::SelfAdjointEigenSolver<std::decay_t<decltype(A)>> es(A, Eigen::EigenvaluesOnly);
    const double lo = es.eigenvalues()(0), hi = es.eigenvalues().tail(1)(0);
    return lo > 1e-12 * std::max(hi, 1e-300) ? 0.0 : -lo + 1e-6 * std::max(std::abs(hi), 1e-12);
  };
  if (four_dof) {
    // Free coordinates: ω_z (index 2) and v (3, 4, 5).
    static constexpr int kIdx[4] = {2, 3, 4, 5};
    Eigen::Matrix4d A;
    Eigen::Vector4d g;
    for (int r = 0; r < 4; ++r) {
      g(r) = b(kIdx[r]);
      for (int c = 0; c < 4; ++c) A(r, c) = H(kIdx[r], kIdx[c]);
    }
    A.diagonal().array() += lambda + shift_of(A);
    const Eigen::LLT<Eigen::Matrix4d> llt(A);
    if (llt.info() != Eigen::Success) return false;
    const Eigen::Vector4d x = llt.solve(-g);
    if (!x.allFinite()) return false;
    for (int r = 0; r < 4; ++r) (*xi)(kIdx[r]) = x(r);
    return true;
  }
  Mat6 A = H;
  A.diagonal().array() += lambda + shift_of(A);
  const Eigen::LLT<Mat6> llt(A);
  if (llt.info() != Eigen::Success) return false;
  *xi = llt.solve(-b);
  return xi->allFinite();
}

double trim_threshold(const std::vector<double>& sq_dists, double ratio) {
  std::vector<double> finite;
  finite.reserve(sq_dists.size());
  for (double d : sq_dists)
    if (std::isfinite(d)) finite.push_back(d);
  if (finite.empty()) return 0.0;
  // libpointmatcher TrimmedDistOutlierFilter: keep d² ≤ the ratio-quantile of all match distances.
  const std::size_t k = std::min(finite.size() - 1, static_cast<std::size_t>(ratio * static_cast<double>(finite.size())));
  std::nth_element(finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(k), finite.end());
  return finite[k];
}

}  // namespace detail
}  // namespace raydar
