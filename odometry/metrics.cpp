#include "odometry/metrics.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "sim/error.hpp"
#include "sim/so3.hpp"

namespace raydar::metrics {
namespace {

constexpr double kRad2Deg = 180.0 / M_PI;

Iso3 to_iso(const StampedPose& p) { return p.T_W_B(); }

double rot_angle_deg(const Mat3& R) {
  return so3::angle(Quat(R)) * kRad2Deg;
}

}  // namespace

Stats compute_stats(std::vector<double> v) {
  Stats s;
  s.count = v.size();
  if (v.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.rmse = s.mean = s.median = s.std = s.min = s.max = nan;
    return s;
  }
  const double n = static_cast<double>(v.size());
  double sum = 0, sq = 0;
  for (double x : v) {
    sum += x;
    sq += x * x;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(sq / n);
  double var = 0;
  for (double x : v) var += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(var / n);  // population, as numpy's default
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  const std::size_t m = v.size() / 2;
  s.median = (v.size() % 2) ? v[m] : 0.5 * (v[m - 1] + v[m]);
  return s;
}

Associated associate(const PoseTrajectory& ref, const PoseTrajectory& est, double max_diff, double offset) {
  // evo: the second (est) is "longer" only if strictly longer; the shorter one's stamps drive.
  const bool est_longer = est.size() > ref.size();
  const PoseTrajectory& lng = est_longer ? est : ref;
  const PoseTrajectory& sht = est_longer ? ref : est;
  // Offset is applied to est's stamps, i.e. to the long one if est is long, else subtracted.
  const double long_offset = est_longer ? offset : -offset;
  Associated out;
  for (const auto& s : sht) {
    const double t = s.t;
    // nearest long stamp (t_long + long_offset) to t; ties go to the earlier index (numpy argmin).
    auto it = std::lower_bound(lng.begin(), lng.end(), t, [&](const StampedPose& p, double tt) {
      return p.t + long_offset < tt;
    });
    std::size_t best = lng.size();
    double best_gap = std::numeric_limits<double>::infinity();
    for (auto cand : {it - 1, it}) {
      if (cand < lng.begin() || cand >= lng.end()) continue;
      const double gap = std::abs(cand->t + long_offset - t);
      if (gap < best_gap) {
        best_gap = gap;
        best = static_cast<std::size_t>(cand - lng.begin());
      }
    }
    if (best == lng.size() || best_gap > max_diff) continue;
    if (est_longer) {
      out.ref.push_back(s);
      out.est.push_back(lng[best]);
    } else {
      out.ref.push_back(lng[best]);
      out.est.push_back(s);
    }
  }
  if (out.ref.empty()) {
    std::ostringstream os;
    os << "no matching stamps between reference and estimate within max diff " << max_diff << " s";
    if (!ref.empty() && !est.empty())
      os << " (reference spans [" << ref.front().t << ", " << ref.back().t << "] s, estimate ["
         << est.front().t + offset << ", " << est.back().t + offset << "] s after offset)";
    throw DataError(os.str());
  }
  return out;
}

Similarity umeyama(const std::vector<Vec3>& x, const std::vector<Vec3>& y, bool with_scale) {
  const std::size_t n = x.size();
  if (n == 0 || n != y.size()) throw DataError("Umeyama alignment needs matched, non-empty point sets");
  Vec3 mx = Vec3::Zero(), my = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= double(n);
  my /= double(n);
  double sx = 0;
  Mat3 cov = Mat3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    sx += (x[i] - mx).squaredNorm();
    cov += (y[i] - my) * (x[i] - mx).transpose();
  }
  sx /= double(n);
  cov /= double(n);
  Eigen::JacobiSVD<Mat3> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 d = svd.singularValues();
  // numpy matrix_rank tolerance: S.max() * max(M, N) * eps
  const double tol = d.maxCoeff() * 3.0 * std::numeric_limits<double>::epsilon();
  const int rank = int(d(0) > tol) + int(d(1) > tol) + int(d(2) > tol);
  if (rank < 2) throw DataError("degenerate covariance rank, Umeyama alignment is not possible (e.g. a straight-line or too-short trajectory)");
  Mat3 S = Mat3::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1;
  Similarity out;
  out.R = svd.matrixU() * S * svd.matrixV().transpose();
  out.scale = with_scale ? (d.asDiagonal() * S).trace() / sx : 1.0;
  out.t = my - out.scale * out.R * mx;
  return out;
}

void align_trajectory(Align align, const PoseTrajectory& ref, PoseTrajectory& est) {
  if (align == Align::None || est.empty()) return;
  if (align == Align::Origin) {
    const Iso3 T = to_iso(ref.front()) * to_iso(est.front()).inverse();
    for (auto& p : est) {
      const Iso3 P = T * to_iso(p);
      p.p_W = P.translation();
      p.q_W_B = Quat(P.linear()).normalized();
    }
    return;
  }
  std::vector<Vec3> x, y;
  for (std::size_t i = 0; i < est.size(); ++i) {
    x.push_back(est[i].p_W);
    y.push_back(ref[i].p_W);
  }
  const Similarity s = umeyama(x, y, align == Align::Sim3);
  const Quat qR(s.R);
  for (auto& p : est) {
    p.p_W = s.R * (s.scale * p.p_W) + s.t;
    p.q_W_B = (qR * p.q_W_B).normalized();
  }
}

std::vector<double> cumulative_distance(const PoseTrajectory& poses) {
  std::vector<double> d(poses.size(), 0.0);
  for (std::size_t i = 1; i < poses.size(); ++i) d[i] = d[i - 1] + (poses[i].p_W - poses[i - 1].p_W).norm();
  return d;
}

std::vector<std::pair<std::size_t, std::size_t>> rpe_pairs(const PoseTrajectory& poses, double delta, DeltaUnit unit,
                                                           bool all_pairs, double rel_tol) {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  const std::size_t n = poses.size();
  if (unit == DeltaUnit::Frames) {
    const std::size_t step = static_cast<std::size_t>(std::llround(delta));
    if (step == 0) throw UsageError("--delta in frames must be a positive integer");
    if (all_pairs) {
      for (std::size_t i = 0; i + step < n; ++i) pairs.emplace_back(i, i + step);
    } else {
      for (std::size_t i = 0; i + step < n; i += step) pairs.emplace_back(i, i + step);
    }
    return pairs;
  }
  if (!(delta > 0)) throw UsageError("--delta in metres must be positive");
  if (all_pairs) {
    const auto s = cumulative_distance(poses);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      // j > i minimising |s_j − s_i − δ|; first minimum wins (numpy argmin).
      std::size_t best = i + 1;
      double best_dev = std::abs(s[i + 1] - s[i] - delta);
      for (std::size_t j = i + 2; j < n; ++j) {
        const double dev = std::abs(s[j] - s[i] - delta);
        if (dev < best_dev) {
          best_dev = dev;
          best = j;
        }
        if (s[j] - s[i] > delta + best_dev) break;  // s is non-decreasing: no better j beyond
      }
      if (best_dev > rel_tol * delta) continue;
      pairs.emplace_back(i, best);
    }
    return pairs;
  }
  // Consecutive: record the first pose where the running path reaches δ, reset the running path
  // to zero (the overshoot is discarded), pair consecutive recorded indices.
  std::vector<std::size_t> ids;
  double path = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) path += (poses[i].p_W - poses[i - 1].p_W).norm();
    if (path >= delta) {
      ids.push_back(i);
      path = 0.0;
    }
  }
  for (std::size_t k = 0; k + 1 < ids.size(); ++k) pairs.emplace_back(ids[k], ids[k + 1]);
  return pairs;
}

ApeResult ape(const PoseTrajectory& ref, const PoseTrajectory& est) {
  ApeResult r;
  std::vector<double> rot;
  r.trans_m_per_pose.reserve(ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    r.trans_m_per_pose.push_back((est[i].p_W - ref[i].p_W).norm());
    rot.push_back(so3::angle(est[i].q_W_B.conjugate() * ref[i].q_W_B) * kRad2Deg);
  }
  r.trans_m = compute_stats(r.trans_m_per_pose);
  r.rot_deg = compute_stats(std::move(rot));
  return r;
}

RpeResult rpe(const PoseTrajectory& ref, const PoseTrajectory& est,
              const std::vector<std::pair<std::size_t, std::size_t>>& pairs) {
  RpeResult r;
  r.pairs = pairs.size();
  std::vector<double> tr, rot, pct;
  const auto s = cumulative_distance(ref);
  for (auto [i, j] : pairs) {
    const Iso3 Q = to_iso(ref[i]).inverse() * to_iso(ref[j]);
    const Iso3 P = to_iso(est[i]).inverse() * to_iso(est[j]);
    const Iso3 E = Q.inverse() * P;
    const double t = E.translation().norm();
    tr.push_back(t);
    rot.push_back(rot_angle_deg(E.linear()));
    const double len = s[j] - s[i];
    if (len > 0) pct.push_back(100.0 * t / len);
  }
  r.trans_m = compute_stats(std::move(tr));
  r.rot_deg = compute_stats(std::move(rot));
  r.trans_pct = compute_stats(std::move(pct));
  return r;
}

std::optional<KittiResult> kitti(const PoseTrajectory& ref, const PoseTrajectory& est, std::size_t step) {
  static constexpr double kLengths[] = {100, 200, 300, 400, 500, 600, 700, 800};
  const auto dist = cumulative_distance(ref);
  double t_sum = 0, r_sum = 0;
  std::size_t count = 0;
  for (std::size_t f = 0; f < ref.size(); f += std::max<std::size_t>(step, 1)) {
    for (double L : kLengths) {
      // first l with dist[l] > dist[f] + L (strict)
      auto it = std::upper_bound(dist.begin() + f, dist.end(), dist[f] + L);
      if (it == dist.end()) continue;
      const std::size_t l = static_cast<std::size_t>(it - dist.begin());
      const Iso3 dQ = to_iso(ref[f]).inverse() * to_iso(ref[l]);
      const Iso3 dP = to_iso(est[f]).inverse() * to_iso(est[l]);
      const Iso3 E = dP.inverse() * dQ;
      const double tr = (E.linear().trace() - 1.0) / 2.0;
      const double r_err = std::acos(std::clamp(tr, -1.0, 1.0));
      t_sum += E.translation().norm() / L;
      r_sum += r_err / L;
      ++count;
    }
  }
  if (count == 0) return std::nullopt;
  KittiResult k;
  k.segments = count;
  k.trans_pct = 100.0 * t_sum / double(count);
  k.rot_deg_per_m = r_sum / double(count) * kRad2Deg;
  return k;
}

double final_drift_pct(const PoseTrajectory& ref, const PoseTrajectory& est_in) {
  if (ref.size() < 2) return 0.0;
  PoseTrajectory est = est_in;
  align_trajectory(Align::Origin, ref, est);
  const double len = cumulative_distance(ref).back();
  if (!(len > 0)) return 0.0;
  return 100.0 * (est.back().p_W - ref.back().p_W).norm() / len;
}

EvalResult evaluate(const PoseTrajectory& ref_in, const PoseTrajectory& est_in, const EvalOptions& opt) {
  Associated a = associate(ref_in, est_in, opt.t_max_diff_s, opt.t_offset_s);
  EvalResult r;
  r.matched_poses = a.ref.size();
  r.path_length_m = cumulative_distance(a.ref).back();
  r.final_drift_pct = final_drift_pct(a.ref, a.est);
  align_trajectory(opt.align, a.ref, a.est);
  r.ape = ape(a.ref, a.est);
  const auto pairs = rpe_pairs(opt.pairs_from_ref ? a.ref : a.est, opt.delta, opt.delta_unit, opt.all_pairs, opt.delta_tol);
  r.rpe = rpe(a.ref, a.est, pairs);
  r.kitti = kitti(a.ref, a.est);
  return r;
}

}  // namespace raydar::metrics
