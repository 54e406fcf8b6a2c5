#include "odometry/registration.hpp"

#include <Eigen/Cholesky>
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
  if (four_dof) {
    // Free coordinates: ω_z (index 2) and v (3, 4, 5).
    static constexpr int kIdx[4] = {2, 3, 4, 5};
    Eigen::Matrix4d A;
    Eigen::Vector4d g;
    for (int r = 0; r < 4; ++r) {
      g(r) = b(kIdx[r]);
      for (int c = 0; c < 4; ++c) A(r, c) = H(kIdx[r], kIdx[c]);
    }
    A.diagonal().array() += lambda;
    const Eigen::LLT<Eigen::Matrix4d> llt(A);
    if (llt.info() != Eigen::Success) return false;
    const Eigen::Vector4d x = llt.solve(-g);
    if (!x.allFinite()) return false;
    for (int r = 0; r < 4; ++r) (*xi)(kIdx[r]) = x(r);
    return true;
  }
  Mat6 A = H;
  A.diagonal().array() += lambda;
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
