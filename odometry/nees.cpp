#include "odometry/nees.hpp"

#include <Eigen/Cholesky>
#include <limits>

#include "sim/so3.hpp"

namespace raydar {

Eigen::Matrix<double, 9, 1> nees_error(const OdometryEstimate& est, const Vec3& p_W, const Vec3& v_W, const Quat& q_W_B) {
  Eigen::Matrix<double, 9, 1> e;
  e.segment<3>(0) = p_W - est.p_W;
  e.segment<3>(3) = v_W - est.v_W;
  e.segment<3>(6) = so3::log(q_W_B * est.q_W_B.conjugate());
  return e;
}

double nees(const OdometryEstimate& est, const Vec3& p_W, const Vec3& v_W, const Quat& q_W_B) {
  if (!est.has_covariance) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::LLT<Eigen::Matrix<double, 9, 9>> llt(est.P);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Matrix<double, 9, 1> e = nees_error(est, p_W, v_W, q_W_B);
  return e.dot(llt.solve(e));
}

double nees_body_velocity(const OdometryEstimate& est, const Vec3& v_W, const Quat& q_W_B) {
  if (!est.has_covariance) return std::numeric_limits<double>::quiet_NaN();
  const Mat3 Rt_hat = est.q_W_B.toRotationMatrix().transpose();
  const Vec3 e = q_W_B.toRotationMatrix().transpose() * v_W - Rt_hat * est.v_W;
  Eigen::Matrix<double, 3, 6> J;  // on [δv, δθ]
  J.leftCols<3>() = Rt_hat;
  J.rightCols<3>() = Rt_hat * so3::hat(est.v_W);
  const Mat3 P = J * est.P.block<6, 6>(3, 3) * J.transpose();
  const Eigen::LLT<Mat3> llt(P);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return e.dot(llt.solve(e));
}

}  // namespace raydar
