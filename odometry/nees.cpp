#include "odometry/nees.hpp"

#include <Eigen/Cholesky>
#include <limits>

#include "sim/so3.hpp"

namespace raydar {

namespace {

template <int N>
double mahalanobis(const Eigen::Matrix<double, N, 1>& e, const Eigen::Matrix<double, N, N>& P) {
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(P);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return e.dot(llt.solve(e));
}

}  // namespace

Eigen::Matrix<double, 9, 1> nees_error(const OdometryEstimate& est, const Vec3& p_W, const Vec3& v_W, const Quat& q_W_B) {
  Eigen::Matrix<double, 9, 1> e;
  e.segment<3>(0) = p_W - est.p_W;
  e.segment<3>(3) = v_W - est.v_W;
  e.segment<3>(6) = so3::log(q_W_B * est.q_W_B.conjugate());
  return e;
}

double nees(const OdometryEstimate& est, const Vec3& p_W, const Vec3& v_W, const Quat& q_W_B) {
  if (!est.has_covariance) return std::numeric_limits<double>::quiet_NaN();
  return mahalanobis<9>(nees_error(est, p_W, v_W, q_W_B), est.P);
}

namespace {

// [e, P] of nees_with_body_velocity: J is the identity but for the velocity rows, R̂ᵀ[I, [v̂]×] on
// [δv, δθ] (full rank, so J P Jᵀ is positive definite when P is).
struct BodyVelocityForm {
  Eigen::Matrix<double, 9, 1> e;
  Eigen::Matrix<double, 9, 9> P;
};

BodyVelocityForm body_velocity_form(const OdometryEstimate& est, const Vec3& p_W, const Vec3& v_W, const Quat& q_W_B) {
  BodyVelocityForm f;
  f.e = nees_error(est, p_W, v_W, q_W_B);
  const Mat3 Rt_hat = est.q_W_B.toRotationMatrix().transpose();
  f.e.segment<3>(3) = q_W_B.toRotationMatrix().transpose() * v_W - Rt_hat * est.v_W;
  Eigen::Matrix<double, 9, 9> J = Eigen::Matrix<double, 9, 9>::Identity();
  J.block<3, 3>(3, 3) = Rt_hat;
  J.block<3, 3>(3, 6) = Rt_hat * so3::hat(est.v_W);
  f.P = J * est.P * J.transpose();
  return f;
}

}  // namespace

double nees_with_body_velocity(const OdometryEstimate& est, const Vec3& p_W, const Vec3& v_W, const Quat& q_W_B) {
  if (!est.has_covariance) return std::numeric_limits<double>::quiet_NaN();
  const BodyVelocityForm f = body_velocity_form(est, p_W, v_W, q_W_B);
  return mahalanobis<9>(f.e, f.P);
}

double nees_body_velocity(const OdometryEstimate& est, const Vec3& v_W, const Quat& q_W_B) {
  if (!est.has_covariance) return std::numeric_limits<double>::quiet_NaN();
  const BodyVelocityForm f = body_velocity_form(est, est.p_W, v_W, q_W_B);
  return mahalanobis<3>(Vec3(f.e.segment<3>(3)), Mat3(f.P.block<3, 3>(3, 3)));
}

}  // namespace raydar
