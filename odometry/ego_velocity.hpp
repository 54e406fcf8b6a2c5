#pragma once
// Radar ego-velocity from one scan's Doppler: the 3-point RANSAC-LSQ of Doer & Trommer (REVE,
// radar_ego_velocity_estimator/src/radar_ego_velocity_estimator.cpp, github.com/christopherdoer/reve;
// docs/ODOMETRY_DOPPLER.md §1), restated for our radar frame R (x boresight, y left, z up) and our
// Doppler sign (positive = receding). For a static point in direction r̂ the range rate is
// v_d = −r̂·v_R (docs/CONVENTIONS.md), so every static detection gives one linear equation r̂ᵀ v_R = −v_d.
//
//   EgoVelocityConfig cfg;                       // REVE / ekf-rio defaults, documented below
//   Rng rng = Rng::stream(seed, "ego_velocity");
//   EgoVelocityResult ev = estimate_ego_velocity(scan, cfg, rng);
//   if (ev.ok()) use(ev.v_R, ev.P_R, ev.inliers);
//
// Outputs the radar's own velocity in R, its 3×3 covariance and the inlier indices into
// scan.points (moving actors and ghosts fall out as RANSAC outliers).
#include <cstdint>
#include <string>
#include <vector>

#include "sim/measurements.hpp"
#include "sim/rng.hpp"
#include "sim/types.hpp"

namespace raydar {

class ConfigNode;

struct EgoVelocityConfig {
  // --- Gates (REVE's RadarEgoVelocityEstimator::estimate, in this order). Azimuth and elevation are
  // measured from the radar's real boresight (+x), not REVE's +y boresight (its azimuth is
  // atan2(y, x) − 90°, so an x-forward sensor's forward points sit at −90°).
  double min_range_m = 0.25;       // REVE cfg 0.25
  double max_range_m = 100.0;      // REVE cfg 100 (the Hugin's short-range mode ends at 42 m)
  double min_snr_db = 3.0;         // ekf-rio yaml 3 (REVE cfg 5)
  double max_azimuth_deg = 60.0;   // |atan2(y, x)| below this; the Hugin's ±40° all pass
  double max_elevation_deg = 60.0; // |atan2(z, √(x²+y²))| below this; the Hugin's ±15° all pass
  double min_z_m = -100.0;         // height gate on the radar-frame z (REVE cfg ±100, C_stab = I)
  double max_z_m = 100.0;
  double doppler_scale = 1.0;      // REVE's doppler_velocity_correction_factor

  // --- Zero-velocity detection (REVE, before any fit): the (1 − allowed_outlier_fraction) quantile of |v_d| is
  // below zero_velocity_threshold_mps → v_R = 0 with sigma_zero_velocity_mps per axis.
  double zero_velocity_threshold_mps = 0.05;
  double allowed_outlier_fraction = 0.25;        // REVE / ekf-rio yaml 0.25
  double sigma_zero_velocity_mps = 0.025;        // yaml 0.025 per axis
  // Ours: a scan detected as still still gets the RANSAC-LSQ fit below (status kZeroVelocity), so
  // a radar creeping or rocking at a few cm/s is measured, not zeroed; v_R = 0 with
  // sigma_zero_velocity_mps (REVE's output) only when that fit fails, or always with false.
  bool zero_velocity_refit = true;

  // --- RANSAC (REVE's solve3DLsqRansac). Iterations N = ⌊ln(1 − success) / ln(1 − (1 − outlier)^k)⌋ (37 for these).
  bool use_ransac = true;
  int ransac_points = 3;
  double outlier_probability = 0.4;
  double success_probability = 0.9999;
  double inlier_threshold_mps = 0.15;
  // Ours: REVE's fixed band assumes Doppler noise well below it. At σ_d ≳ 0.05 m/s it keeps only
  // the points near a noisy 3-point hypothesis, the refit inherits that hypothesis's error and
  // the truncated residuals make σ̂ small: the covariance is overconfident (NEES in the hundreds at
  // σ_d = 0.1–0.2 m/s on the Hugin's scans, docs/ODOMETRY_DOPPLER.md §5). With this > 0 the set is
  // re-selected about the LSQ refit within max(inlier_threshold_mps, this × robust σ of the
  // residuals) and refitted. 3σ keeps 99.7 % of normal residuals [modelling choice]; 0 = REVE.
  double inlier_threshold_sigmas = 3.0;

  // --- LSQ refit and validity (REVE's solve3DLsq). P = σ̂²(HᵀH)⁻¹ + diag(offset²); reject when
  // cond(HᵀH) ≥ max_condition or a per-axis sigma before the offset exceeds max_sigma.
  // ekf-rio's offsets (x right, y forward, z up: 0.05/0.025/0.05) mapped to our x forward, y left.
  Vec3 sigma_offset_mps = Vec3(0.025, 0.05, 0.05);
  Vec3 max_sigma_mps = Vec3(0.2, 0.2, 0.2);  // ekf-rio yaml
  double max_condition = 1000.0;             // REVE's hard-coded limit on cond(HᵀH)

  // --- ODR refinement (REVE's solve3DOdr; docs/ODOMETRY_DOPPLER.md §1). A moving scan faster than
  // odr_min_speed_mps with more than 10 inliers is refitted on its inliers by orthogonal distance
  // regression: errors in the Doppler (σ odr_sigma_doppler_mps) and in each direction component
  // (σ_j = offset + scale·(1 − |r̂_j|), radians of a unit-vector component), P its covariance
  // scaled by the residual variance plus sigma_offset_mps², rejected above max_sigma_mps.
  bool use_odr = false;                          // ours: off (REVE cfg and ekf-rio yaml: on)
  double odr_min_speed_mps = 4.0;                // REVE cfg / ekf-rio yaml min_speed_odr
  double odr_sigma_doppler_mps = 0.125;          // REVE cfg sigma_v_d (ekf-rio's yaml sets sigma_v_r, which REVE does not read)
  double odr_direction_noise_offset_deg = 2.0;   // ekf-rio yaml model_noise_offset_deg (REVE cfg 1)
  double odr_direction_noise_scale_deg = 10.0;   // ekf-rio yaml model_noise_scale_deg (REVE cfg 1)
  // The covariance of the refit: ODRPACK's (REVE's; overconfident where the direction errors are
  // comparable to the field of view's spread) or the errors-in-variables one (consistent when the
  // assumed direction noise is the data's; a scan whose directions scatter less than that noise
  // alone would make them has no positive definite M and is rejected as kSigmaTooLarge).
  enum class OdrCovariance : std::uint8_t { kOdrpack, kErrorsInVariables };
  OdrCovariance odr_covariance = OdrCovariance::kOdrpack;

  bool operator==(const EgoVelocityConfig&) const = default;
};

enum class EgoVelocityStatus : std::uint8_t {
  kOk = 0,              // moving: RANSAC-LSQ solution
  kZeroVelocity,        // standstill detected (zero-velocity detection above); v_R as zero_velocity_refit says
  kTooFewPoints,        // fewer than 3 (RANSAC: ransac_points) detections passed the gates
  kNoConsensus,         // RANSAC found fewer than 4 inliers (σ̂ needs N > 3)
  kIllConditioned,      // cond(HᵀH) ≥ max_condition
  kSigmaTooLarge,       // a per-axis sigma above max_sigma_mps
  kOdrFailed,           // the ODR refinement did not converge (REVE drops the scan likewise)
};
const char* to_string(EgoVelocityStatus s);

struct EgoVelocityResult {
  EgoVelocityStatus status = EgoVelocityStatus::kTooFewPoints;
  Vec3 v_R = Vec3::Zero();  // radar velocity in the radar frame, m/s
  Mat3 P_R = Mat3::Identity();  // its covariance, (m/s)²
  double sigma_doppler_mps = 0.0;  // σ̂ of the inlier residuals (0 for zero-velocity)
  std::size_t valid_points = 0;    // detections that passed the gates
  std::vector<std::uint32_t> inliers;  // indices into scan.points
  bool ok() const { return status == EgoVelocityStatus::kOk || status == EgoVelocityStatus::kZeroVelocity; }
};

// Orthogonal distance regression of the static-world model h_iᵀ v = y_i with independent normal
// errors in y_i (σ_y) and in each component of h_i (σ_h,i per component), from the start v0: the
// maximum-likelihood v under that model (Boggs & Rogers 1990, the problem ODRPACK solves).
// Eliminating each point's direction correction in closed form leaves S(v) = Σ e_i²/w_i with
// e_i = y_i − h_iᵀv, w_i = σ_y² + Σ_j σ_h,ij² v_j², minimised by Newton-like steps. Two covariances,
// both scaled by the residual variance S/(n − 3): ODRPACK's A⁻¹ (A = Σ h̃_i h̃_iᵀ/w_i over the
// corrected directions h̃_i), what REVE fuses; and the errors-in-variables one M⁻¹ + M⁻¹BM⁻¹ with
// M = A − B (Fuller 1987, Thm 2.3.2; B in ego_velocity.cpp), which stays consistent where the
// direction errors are comparable to the directions' spread and A⁻¹ is overconfident.
struct OdrFit {
  bool converged = false;
  Vec3 v = Vec3::Zero();
  Mat3 P = Mat3::Zero();          // errors-in-variables covariance; infinite when M is not positive definite
  Mat3 P_odrpack = Mat3::Zero();  // ODRPACK's (REVE's)
  double weighted_sse = 0.0;      // S at v
  int iterations = 0;
};
OdrFit orthogonal_distance_regression(const std::vector<Vec3>& h, const std::vector<double>& y,
                                      const std::vector<Vec3>& sigma_h, double sigma_y, const Vec3& v0);

// REVE's direction noise of one unit direction r̂, per component: offset + scale·(1 − |r̂_j|), in radians.
Vec3 odr_direction_sigma(const Vec3& r_hat, const EgoVelocityConfig& cfg);

// RANSAC iteration count N above (at least 1).
int ransac_iterations(const EgoVelocityConfig& cfg);

// The estimator. Deterministic for a given rng state; draws only from `rng`.
EgoVelocityResult estimate_ego_velocity(const RadarScan& scan, const EgoVelocityConfig& cfg, Rng& rng);

// Body velocity from radar velocity, the lever arm and the body rate (REVE's
// radar_body_velocity_estimator.cpp):
//   v_B = R_B_R v_R − ω_B × t_B_R,   P_B = R_B_R P_R R_B_Rᵀ (gyro noise and lever-arm
// uncertainty neglected, as REVE does).
struct BodyVelocity {
  Vec3 v_B = Vec3::Zero();
  Mat3 P_B = Mat3::Identity();
};
BodyVelocity body_velocity_from_radar(const Vec3& v_R, const Mat3& P_R, const Iso3& T_B_radar, const Vec3& omega_B);

// Reads an `ego_velocity:` section (keys as the fields above; vectors as [x, y, z]). Unknown keys
// are left for Config::check_unused to report. Defined with the method factories.
EgoVelocityConfig parse_ego_velocity_config(const ConfigNode& node, EgoVelocityConfig defaults = {});

}  // namespace raydar
