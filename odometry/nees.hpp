#pragma once
// Normalised estimation error squared (Bar-Shalom, Li & Kirubarajan 2001, §5.4): for an estimate
// with covariance P of [δp_W, δv_W, δθ] and the exact truth, ε = eᵀ P⁻¹ e with
//   e = [p − p̂, v − v̂, Log(R R̂ᵀ)]   (R_true = Exp(δθ) R̂, OdometryEstimate's convention).
// A consistent filter gives mean ε ≈ kNeesDof; much larger means its covariance cannot be trusted.
// An evaluation helper: the caller expresses the truth in the estimate's world frame.
#include "odometry/method.hpp"

namespace raydar {

inline constexpr int kNeesDof = 9;

// NaN when the estimate has no covariance or P is not positive definite.
double nees(const OdometryEstimate& est, const Vec3& p_W, const Vec3& v_W, const Quat& q_W_B);

// The 9-vector e above.
Eigen::Matrix<double, 9, 1> nees_error(const OdometryEstimate& est, const Vec3& p_W, const Vec3& v_W, const Quat& q_W_B);

// The same with the velocity in the estimate's own axes: e = [p − p̂, Rᵀv − R̂ᵀv̂, Log(R R̂ᵀ)] against
// the estimate's covariance carried to first order, δv_B = R̂ᵀ(δv + [v̂]× δθ). Unlike the world-frame
// velocity, the body one holds no heading: a heading error ψ turns the world-frame velocity by ψ,
// and the part of that turn no covariance of [δv, δθ] can hold, |v|(1 − cos ψ) ≈ |v|ψ²/2 along the
// track, is absent here (docs/ODOMETRY_DOPPLER.md §5). 9 DOF, and the velocity block's 3 DOF alone;
// NaN as nees().
double nees_with_body_velocity(const OdometryEstimate& est, const Vec3& p_W, const Vec3& v_W, const Quat& q_W_B);
double nees_body_velocity(const OdometryEstimate& est, const Vec3& v_W, const Quat& q_W_B);

}  // namespace raydar
