#include "odometry/scan_matcher.hpp"

namespace raydar {

ScanMatcher::ScanMatcher(const ImuDopplerConfig& prior, std::uint64_t seed, int divergence_streak)
    : prior_(prior, seed), divergence_streak_(divergence_streak) {}

void ScanMatcher::set_calibration(const Calibration& calib) {
  calib_ = calib;
  prior_.set_calibration(calib);
}

void ScanMatcher::add_imu(const ImuSample& sample) { prior_.add_imu(sample); }

std::optional<OdometryEstimate> ScanMatcher::add_radar(const RadarScan& scan) {
  advance_prior(scan);
  const Match m = match(scan);
  count(m.fresh);
  OdometryEstimate e;
  e.t = scan.stamp;
  e.p_W = m.T_W_B.translation();
  e.q_W_B = Quat(m.T_W_B.linear()).normalized();
  e.fresh = m.fresh;
  return e;
}

void ScanMatcher::advance_prior(const RadarScan& scan) {
  // Dead reckoning first: its pose at this scan (held when it has no attitude yet).
  prior_.share_products(products_);
  const std::optional<OdometryEstimate> dr = prior_.add_radar(scan);
  prior_.share_products(nullptr);
  if (D_) D_prev_ = D_;
  D_ = dr ? std::optional<Iso3>(make_iso(dr->q_W_B, dr->p_W)) : std::nullopt;
}

Iso3 ScanMatcher::prior_increment_B() const {
  return D_ && D_prev_ ? Iso3(D_prev_->inverse() * *D_) : Iso3::Identity();
}

Iso3 ScanMatcher::prior_increment_R() const {
  const Iso3& T_B_R = calib_.T_B_radar;
  return D_ && D_prev_ ? Iso3(T_B_R.inverse() * D_prev_->inverse() * *D_ * T_B_R) : Iso3::Identity();
}

void ScanMatcher::count(bool fresh) {
  if (fresh) {
    streak_ = 0;
  } else {
    ++failed_;
    if (++streak_ >= divergence_streak_) diverged_ = true;
  }
}

}  // namespace raydar
