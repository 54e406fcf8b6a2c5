#pragma once
// Radar-inertial error-state EKF: the ekf-rio equivalent (Doer & Trommer, "An EKF Based Approach to
// Radar Inertial Odometry", MFI 2020; ekf_rio/src/ekf_rio_filter.cpp, github.com/christopherdoer/rio)
// and our late-scan compensation. Files: ekf_model.cpp (propagation and measurement model),
// ekf_update.cpp (the Doppler update and its gate), ekf_lagcomp.cpp (fusion at a scan's stamp),
// ekf.cpp (initialisation, IMU and scan entry points, the estimate).
//
// State (nominal): p_W, v_W, q_W_S of the IMU frame S, accelerometer bias b_a, gyro bias b_g.
// Error state δx = [δp, δv, δθ, δb_a, δb_g, δl, δφ] (21), with the true state p = p̂ + δp, v = v̂ + δv,
// R = Exp(δθ) R̂ (attitude error in the world frame, as OdometryEstimate::P expects), b = b̂ + δb,
// and the radar extrinsic in the IMU frame t_S_R = l̂ + δl, R_S_R = Exp(δφ) R̂_S_R. The extrinsic
// starts from /tf_static; with estimate_radar_extrinsic (ekf-rio's online calibration) it has an
// initial σ and no process noise, a random constant learned from the Doppler residuals; without,
// its covariance is zero and the filter is exactly the 15-state one.
//
// Propagation: strapdown on raw IMU samples (trapezoidal rates between consecutive samples),
// Φ to second order, Q_d = σ²·dt for white noise and bias random walks (the standard
// discretisation; ekf-rio divides the bias terms by dt, see docs/ODOMETRY_DOPPLER.md).
// Update: the radar ego-velocity z = v_R with REVE's covariance, predicted as
//   h = R_R_S (R_W_Sᵀ v_W + (ω_m − b_g) × t_S_R),
// with correct Jacobians (H_bg = +R_R_S [t_S_R]×; ekf-rio has the opposite sign), a χ²(3) gate,
// and the Joseph-form covariance update.
//
// Timing modes (when and where a scan is fused; its stamp τ = stamp + stamp_offset_s):
//   arrival  fused on arrival, as if measured at the filter's current time (ekf-rio without a
//            trigger: what the study ran). Late scans are fused ~latency late.
//   stamp    stochastic clone at τ taken from the IMU-rate history (what ekf-rio's trigger clone
//            would have been), updated, the correction carried to now through the clone's cross-
//            covariance Φ(now, τ) P(τ). Linear transfer; the history is not rewritten.
//   lagcomp  ours: roll back to τ in the history, update there, re-propagate the nominal state and
//            covariance through the buffered IMU samples to now (re-linearised).
#include <cstddef>
#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "odometry/ego_velocity.hpp"
#include "odometry/method.hpp"
#include "sim/rng.hpp"

namespace raydar {

// Error states: [δp, δv, δθ, δb_a, δb_g] and the radar extrinsic [δl, δφ] (ekf_model.hpp).
inline constexpr int kErrorStates = 21;
using MatE = Eigen::Matrix<double, kErrorStates, kErrorStates>;
using VecE = Eigen::Matrix<double, kErrorStates, 1>;

enum class EkfTiming { kArrival, kStamp, kLagComp };
const char* to_string(EkfTiming t);

struct EkfConfig {
  std::string id = "ekf";
  EgoVelocityConfig ego;
  EkfTiming timing = EkfTiming::kArrival;
  double stamp_offset_s = 0.0;    // τ = scan.stamp + stamp_offset_s
  double history_s = 1.0;         // stamp / lagcomp: IMU-rate history kept (scans older are fused on arrival)

  // --- Static initialisation (ekf-rio's EkfRioFilter::init): mean specific force → roll, pitch;
  // mean rate → b_g.
  double init_duration_s = 10.0;  // T_init; ends early when a scan shows motion
  double init_min_s = 0.5;        // least standstill data for an early end
  double init_motion_speed_mps = 0.05;  // a scan faster than this, significantly (ekf.cpp), ends the standstill
  // REVE reports zero velocity below 5 cm/s, so the last "still" scans may already see the start
  // of a drive-off; the IMU samples of this final stretch are left out of the averages.
  double init_standstill_margin_s = 0.5;
  double yaw_0_deg = 0.0;         // initial heading of the body x axis
  bool init_yaw_from_ahrs = false;  // heading from the AHRS orientation instead of yaw_0_deg
  bool calibrate_gyro_bias = true;
  double gravity_mps2 = kGravity;   // ekf-rio uses 9.81

  // --- IMU noise, continuous-time densities. White noise: the ekf-rio yaml values (noise_psd_a
  // 0.03 m/s²·√s, noise_psd_w 0.2 °/s·√s). Bias random walks: the yaml's 1e-5 under its σ²/dt
  // discretisation at 400 Hz re-expressed as standard σ_c²·dt densities (σ_c = σ/dt = 4e-3).
  double accel_noise_density = 0.03;        // m/s²/√Hz
  double gyro_noise_density_deg = 0.2;      // °/s/√Hz
  double accel_bias_random_walk = 4e-3;     // m/s³/√Hz
  double gyro_bias_random_walk_deg = 4e-3;  // °/s²/√Hz

  // --- Initial standard deviations (the static init is exact to the IMU's noise; ekf-rio's yaml
  // uses zeros, which makes P singular, so we use small floors).
  double sigma0_p_m = 1e-3;
  double sigma0_v_mps = 0.02;
  double sigma0_roll_pitch_deg = 0.2;
  double sigma0_yaw_deg = 0.01;
  double sigma0_accel_bias_mps2 = 0.02;  // ekf-rio yaml
  double sigma0_gyro_bias_deg = 0.01;    // °/s

  // --- Radar update.
  double measurement_sigma_scale = 1.0;  // R = scale² · P_R; ekf_dampened inflates it
  bool full_measurement_covariance = false;  // ekf-rio: diagonal of REVE's sigmas; x-rio: full
  bool lever_arm_uses_gyro = true;       // ekf-rio use_w
  double outlier_percentile = 0.05;      // χ²(3) gate at 1 − this (7.81); ≤ 0 disables the gate
  int max_consecutive_rejections = 16;   // then the next scan is fused ungated (re-acquire, 1 s)

  // --- Radar extrinsic online (ekf-rio's l_b_r and C_b_r states; initial σ from its default yaml
  // at christopherdoer/rio 9d57b3c: 1 cm per axis, 0.25° per angle; no process noise as there).
  bool estimate_radar_extrinsic = false;  // ours: off (the simulated calibration is exact)
  double sigma0_radar_lever_arm_m = 0.01;
  double sigma0_radar_mount_deg = 0.25;
  double divergence_speed_mps = 100.0;   // |v| above this (or a non-finite state) → diverged()
};

struct EkfStats {
  std::size_t scans = 0, accepted = 0, rejected = 0, forced = 0, ego_failed = 0;
  std::size_t before_init = 0;   // scans seen before the static initialisation finished
  std::size_t beyond_history = 0;  // stamp/lagcomp scans older than the history, fused on arrival
};

// Nominal navigation state of the IMU frame.
struct NavState {
  double t = 0.0;
  Vec3 p_W = Vec3::Zero();
  Vec3 v_W = Vec3::Zero();
  Quat q_W_S = Quat::Identity();
  Vec3 b_a = Vec3::Zero();
  Vec3 b_g = Vec3::Zero();
  Vec3 t_S_R = Vec3::Zero();      // radar position in the IMU frame
  Quat q_S_R = Quat::Identity();  // radar orientation in the IMU frame
};

// One strapdown step from sample a to sample b (stamps), nominal and covariance; Φ optional.
void ekf_propagate(NavState& x, MatE& P, const ImuSample& a, const ImuSample& b, const EkfConfig& cfg,
                   double gravity_mps2, MatE* Phi = nullptr);

// Predicted radar velocity and its Jacobian for a state (with its IMU→radar extrinsic) and gyro reading (S).
struct RadarVelocityPrediction {
  Vec3 v_R = Vec3::Zero();
  Eigen::Matrix<double, 3, kErrorStates> H = Eigen::Matrix<double, 3, kErrorStates>::Zero();
};
RadarVelocityPrediction predict_radar_velocity(const NavState& x, const Vec3& gyro_S, bool use_gyro);

// The body-frame estimate of a state: the body origin's position and velocity (lever arm t_S_B,
// rotating at the bias-corrected gyro rate ω = gyro_S − b_g) and the body attitude, with the
// covariance carried to them to first order, P_B = J P Jᵀ (errors as in the filter: world-frame
// δp, δv, left δθ; the Jacobian is checked against finite differences in the tests).
OdometryEstimate body_estimate(const NavState& x, const MatE& P, const Vec3& gyro_S, const Iso3& T_S_B);

class RadarInertialEkf : public OdometryMethod {
 public:
  explicit RadarInertialEkf(EkfConfig cfg = {}, std::uint64_t seed = 0);

  std::string id() const override { return cfg_.id; }
  void set_calibration(const Calibration& calib) override;
  void add_imu(const ImuSample& sample) override;
  std::optional<OdometryEstimate> add_radar(const RadarScan& scan) override;
  bool has_covariance() const override { return true; }
  bool diverged() const override;

  bool initialized() const { return initialized_; }
  const NavState& state() const { return x_; }
  const MatE& covariance() const { return P_; }
  const EkfStats& stats() const { return stats_; }
  const EkfConfig& config() const { return cfg_; }
  // The body-frame estimate at the filter's current time.
  OdometryEstimate estimate() const;

 private:
  struct Entry {  // the state after integrating `imu` (stamp = x.t)
    ImuSample imu;
    NavState x;
    MatE P;
    MatE Phi;  // from the previous entry to this one
  };
  // Static init from the IMU samples up to t_end (the end of the standstill); later buffered
  // samples are then propagated.
  void initialize(double t_end);

  // The radar-velocity residual r = z − h(x) with its Jacobian H, measurement covariance R, its
  // covariance S = H P Hᵀ + R and Mahalanobis distance γ = rᵀS⁻¹r; `forced` once gated.
  struct Innovation {
    Vec3 r;
    Eigen::Matrix<double, 3, kErrorStates> H;
    Mat3 R, S;
    double gamma = 0.0;
    bool forced = false;  // accepted past the gate to re-acquire (see gate_and_count)
  };
  Innovation innovation(const NavState& x, const MatE& P, const Vec3& gyro_S, const EgoVelocityResult& ev) const;
  Mat3 measurement_covariance(const EgoVelocityResult& ev) const;
  bool gate_and_count(double gamma, bool* forced);
  // The innovation if the χ²(3) gate passes it (counting rejections and forced re-acquires).
  std::optional<Innovation> gated_innovation(const NavState& x, const MatE& P, const Vec3& gyro_S,
                                             const EgoVelocityResult& ev);
  // Gate and Joseph-form update of (x, P); false if the gate rejected the scan.
  bool update(NavState& x, MatE& P, const Vec3& gyro_S, const EgoVelocityResult& ev);
  void fuse_now(const EgoVelocityResult& ev);
  // Whether a scan before the initialisation ends the standstill (see ekf.cpp).
  bool shows_motion(const EgoVelocityResult& ev) const;

  // Fusion at the stamp τ (timings stamp and lagcomp, ekf_lagcomp.cpp).
  struct StateAt {  // the state at τ, from the last history entry j at or before it
    std::size_t j = 0;
    bool between = false;  // τ > t_j: propagated from entry j (else it is entry j's own state)
    ImuSample imu;         // the IMU sample at τ
    NavState x;
    MatE P;
    MatE Phi_j;  // Φ(τ, t_j)
  };
  bool fuse_at(double tau, const EgoVelocityResult& ev);
  StateAt state_at(double tau) const;
  bool fuse_by_clone(const StateAt& s, const EgoVelocityResult& ev);
  bool fuse_by_repropagation(StateAt s, const EgoVelocityResult& ev);
  // Φ(t, τ) of the step from τ to the IMU sample `to`.
  MatE transition_from(const StateAt& s, const ImuSample& to) const;
  // Stores (x, P) as the history entry at τ (a new one after j, or entry j when τ = t_j); returns
  // the index of the entry after it.
  std::size_t keep_at(const StateAt& s, const NavState& x, const MatE& P);

  EkfConfig cfg_;
  Rng rng_;
  Calibration calib_;
  Iso3 T_S_R_ = Iso3::Identity();
  Iso3 T_S_B_ = Iso3::Identity();
  double gate_ = 7.8147;

  std::vector<ImuSample> init_samples_;
  double t_still_ = std::numeric_limits<double>::quiet_NaN();  // stamp of the last zero-velocity scan
  bool initialized_ = false;
  NavState x_;
  MatE P_ = MatE::Identity();
  bool have_last_ = false;
  ImuSample last_imu_;
  std::deque<Entry> history_;
  int consecutive_rejections_ = 0;
  EkfStats stats_;
};

// χ² quantile with 3 degrees of freedom: the x with P(χ²₃ ≤ x) = p.
double chi2_3dof_quantile(double p);

}  // namespace raydar
