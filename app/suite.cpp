#include "app/suite.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "odometry/methods.hpp"
#include "odometry/metrics.hpp"
#include "odometry/nees.hpp"
#include "odometry/scan_products.hpp"
#include "app/json_stats.hpp"
#include "sim/error.hpp"
#include "sim/so3.hpp"
#include "sim/tum.hpp"

namespace raydar {

namespace {
using Clock = std::chrono::steady_clock;

nlohmann::ordered_json rpe_json(const metrics::RpeResult& r) {
  return {{"trans_pct", to_json(r.trans_pct)}, {"rot_deg", to_json(r.rot_deg)}};
}
}  // namespace

OdometrySuite::OdometrySuite(const std::vector<std::string>& selected, const ConfigNode& odometry, std::uint64_t seed,
                             const std::vector<UserMethod>& user) {
  for (const auto& id : all_method_ids()) {
    auto m = make_method(id, odometry.section(id), seed);
    if (std::find(selected.begin(), selected.end(), id) != selected.end()) runs_.push_back(Run{id, std::move(m), {}, 0.0, 0, false, false, {}, {}});
  }
  for (const UserMethod& u : user) {
    const bool name_ok = !u.id.empty() && std::all_of(u.id.begin(), u.id.end(), [](unsigned char c) {
      return std::isalnum(c) || c == '_' || c == '-';
    });
    if (!name_ok) throw UsageError("user method id '" + u.id + "': use letters, digits, '_' and '-' (it names estimates/<id>.tum)");
    if (find_method(u.id)) throw UsageError("user method id '" + u.id + "' is a built-in method's id: choose another");
    if (std::any_of(runs_.begin(), runs_.end(), [&](const Run& r) { return r.id == u.id; }))
      throw UsageError("user method id '" + u.id + "' given twice");
    std::unique_ptr<OdometryMethod> m = u.make ? u.make(seed) : nullptr;
    if (!m) throw UsageError("user method '" + u.id + "': its factory returned no method");
    runs_.push_back(Run{u.id, std::move(m), {}, 0.0, 0, true, false, {}, {}});
  }
}

namespace {
// The events as a user's method gets them: each scan without its per-point truth (rule 2 of
// docs/ARCHITECTURE.md, enforced for code raydar does not review). Empty when nothing to strip.
std::vector<MeasurementEvent> without_truth(const std::vector<MeasurementEvent>& events) {
  const bool any = std::any_of(events.begin(), events.end(), [](const MeasurementEvent& e) {
    return e.kind == MeasurementEvent::Kind::radar && !e.scan.truth.empty();
  });
  if (!any) return {};
  std::vector<MeasurementEvent> out = events;
  for (MeasurementEvent& e : out) e.scan.truth.clear();
  return out;
}
}  // namespace

void OdometrySuite::set_calibration(const Calibration& calib) {
  for (auto& r : runs_)
    if (r.method) r.method->set_calibration(calib);
}

void OdometrySuite::add_external(const std::string& id, std::vector<OdometryEstimate> estimates, double wall_s,
                                 std::size_t scans, const std::string& status, const std::string& error) {
  if (std::any_of(runs_.begin(), runs_.end(), [&](const Run& r) { return r.id == id; }))
    throw UsageError("external method id '" + id + "' is also a user method's id: choose another");
  runs_.push_back(Run{id, nullptr, std::move(estimates), wall_s, scans, false, true, status, error});
}

void OdometrySuite::feed(const std::vector<MeasurementEvent>& events) {
  const bool any_user = std::any_of(runs_.begin(), runs_.end(), [](const Run& r) { return r.user; });
  const std::vector<MeasurementEvent> stripped = any_user ? without_truth(events) : std::vector<MeasurementEvent>{};
  // What the built-in methods derive from a scan alone is made once per scan and shared among them
  // (odometry/scan_products.hpp); a user's method gets none.
  std::vector<std::unique_ptr<ScanProducts>> products(events.size());
  for (std::size_t j = 0; j < events.size(); ++j)
    if (events[j].kind == MeasurementEvent::Kind::radar) products[j] = std::make_unique<ScanProducts>(events[j].scan);
  tbb::parallel_for(std::size_t(0), runs_.size(), [&](std::size_t i) {
    Run& m = runs_[i];
    if (!m.method) return;  // an external method reads the stream from disk
    const std::vector<MeasurementEvent>& own = m.user && !stripped.empty() ? stripped : events;
    const auto t0 = Clock::now();
    for (std::size_t j = 0; j < own.size(); ++j) {
      const MeasurementEvent& e = own[j];
      if (e.kind == MeasurementEvent::Kind::imu) {
        m.method->add_imu(e.imu);
      } else {
        if (!m.user) m.method->share_products(products[j].get());
        std::optional<OdometryEstimate> est = m.method->add_radar(e.scan);
        m.method->share_products(nullptr);
        if (est) m.estimates.push_back(*est);
        ++m.scans;
      }
    }
    m.busy_s += std::chrono::duration<double>(Clock::now() - t0).count();
  });
}

std::size_t stream_to_suite(MeasurementSource& source, OdometrySuite& suite,
                            const std::function<void(const MeasurementEvent&)>& observe) {
  constexpr std::size_t kMaxBatch = 1024;
  std::vector<MeasurementEvent> batch;
  // The batch being observed, and its observation: one at a time, in stream order, beside the
  // reading and feeding of the next batch (neither touches what the other writes). Declared in this
  // order so that, on any way out, the task group waits before the events it reads are freed. The
  // observation runs with this thread's floating-point settings, whichever thread takes it: a TBB
  // worker was measured running it with flush-to-zero and denormals-are-zero set (MXCSR 0x9ff3
  // against the caller's 0x1fb2), which changed the sign of zeros in the dataset's truth.
  std::vector<MeasurementEvent> observed;
  tbb::task_group_context observe_context(tbb::task_group_context::bound,
                                          tbb::task_group_context::default_traits | tbb::task_group_context::fp_settings);
  observe_context.capture_fp_settings();
  tbb::task_group observing(observe_context);
  std::size_t scans = 0;
  auto flush = [&]() {
    suite.feed(batch);
    observing.wait();  // the batch before is observed (rethrows what its observe threw)
    if (observe) {
      observed.swap(batch);
      observing.run([&observe, &observed] {
        for (const MeasurementEvent& e : observed) observe(e);
      });
    }
    batch.clear();
  };
  for (;;) {
    MeasurementEvent& e = batch.emplace_back();
    if (!source.next(e)) {
      batch.pop_back();
      break;
    }
    const bool scan = e.kind == MeasurementEvent::Kind::radar;
    scans += scan ? 1 : 0;
    if (scan || batch.size() == kMaxBatch) flush();
  }
  flush();
  observing.wait();
  return scans;
}

void OdometrySuite::write_estimates(const std::filesystem::path& dir) const {
  std::filesystem::create_directories(dir);
  for (const auto& m : runs_) {
    if (m.external && m.status != "ok") continue;  // no estimate: metrics.json says why
    // TUM needs increasing stamps: a filter that fuses several late scans at one IMU time claims
    // one pose for them, kept once (the same rule evaluate_one() applies).
    PoseTrajectory est;
    for (const auto& e : m.estimates)
      if (est.empty() || e.t > est.back().t) est.push_back({e.t, e.p_W, e.q_W_B});
    write_tum((dir / (m.id + ".tum")).string(), est);
  }
}

nlohmann::ordered_json OdometrySuite::busy_seconds() const {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& m : runs_) j[m.id] = m.busy_s;
  return j;
}

namespace {
bool finite_pose(const OdometryEstimate& e) { return e.p_W.allFinite() && e.q_W_B.coeffs().allFinite(); }
bool in_span(double t, const Trajectory& truth) {
  return t >= truth.t_begin() - kTruthSpanTolerance_s && t <= truth.t_end() + kTruthSpanTolerance_s;
}
std::string span(double a, double b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.6f, %.6f] s", a, b);
  return buf;
}
}  // namespace

nlohmann::ordered_json OdometrySuite::evaluate(const Trajectory* truth, const std::string& truth_name) const {
  if (truth) {
    // Scoring against a truth that covers none of the estimates would compare them all with its
    // end poses: an error, not a number.
    double lo = INFINITY, hi = -INFINITY;
    bool any_inside = false;
    for (const auto& m : runs_)
      for (const auto& e : m.estimates)
        if (finite_pose(e)) {
          lo = std::min(lo, e.t);
          hi = std::max(hi, e.t);
          any_inside = any_inside || in_span(e.t, *truth);
        }
    if (lo <= hi && !any_inside)
      throw DataError(truth_name + ": the truth covers t = " + span(truth->t_begin(), truth->t_end()) +
                      " and the estimates t = " + span(lo, hi) + ": no time overlap to score them against");
  }
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& m : runs_) j[m.id] = evaluate_one(m, truth);
  return j;
}

std::vector<double> truth_distance_at(const Trajectory& truth, const std::vector<double>& times) {
  std::vector<double> out(times.size(), 0.0);
  double dist = 0.0;
  double t = truth.t_begin();
  Vec3 p = truth.pose(t).p_W;
  const double step = 0.05;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double target = std::clamp(times[i], truth.t_begin(), truth.t_end());
    while (t < target) {
      const double tn = std::min(target, t + step);
      const Vec3 pn = truth.pose(tn).p_W;
      dist += (pn - p).norm();
      p = pn;
      t = tn;
    }
    out[i] = dist;
  }
  return out;
}

nlohmann::ordered_json OdometrySuite::evaluate_one(const Run& m, const Trajectory* truth) const {
  nlohmann::ordered_json j;
  if (m.external) {
    j["status"] = m.status;
    if (m.status != "ok") {
      // The schema's keys, all without a value: the command gave no estimate to score.
      j["error"] = m.error;
      for (const char* k : {"final_drift_pct", "ape_trans_m", "rpe_1m", "rpe_10m", "kitti", "nees", "heading", "runtime_ms_per_scan"})
        j[k] = nullptr;
      j["diverged"] = false;
      return j;
    }
  }
  const bool says_diverged = m.method && m.method->diverged();
  const bool has_covariance = m.method && m.method->has_covariance();
  const double runtime = m.scans ? 1000.0 * m.busy_s / double(m.scans) : 0.0;
  PoseTrajectory est, ref;
  std::vector<double> times;
  bool finite = true;
  std::size_t outside = 0;  // finite estimates outside the truth's span: not scored
  double t_last = -INFINITY;
  for (const auto& e : m.estimates) {
    StampedPose p{e.t, e.p_W, e.q_W_B};
    if (!finite_pose(e)) {
      finite = false;
      continue;
    }
    if (!(p.t > t_last)) continue;  // keep stamps increasing
    t_last = p.t;
    if (truth && !in_span(e.t, *truth)) {
      ++outside;
      continue;
    }
    est.push_back(p);
    if (truth) ref.push_back(truth->pose(std::clamp(e.t, truth->t_begin(), truth->t_end())));
    times.push_back(e.t);
  }
  auto note_outside = [&]() {
    if (outside) j["estimates_outside_truth"] = outside;
  };
  if (!truth || est.size() < 2) {
    for (const char* k : {"final_drift_pct", "ape_trans_m", "rpe_1m", "rpe_10m", "kitti", "nees", "heading"}) j[k] = nullptr;
    j["runtime_ms_per_scan"] = runtime;
    j["diverged"] = truth ? true : says_diverged;
    // Without truth every method's metrics are null (docs/RUN.md); with it, say why this one has none.
    if (truth) {
      note_outside();
      j["no_metrics_reason"] = std::to_string(est.size()) + " finite estimate" + (est.size() == 1 ? "" : "s") +
                               " in the truth's span, of " + std::to_string(m.estimates.size()) + " from " +
                               std::to_string(m.scans) + " scans: metrics need at least 2";
    }
    return j;
  }
  PoseTrajectory aligned = est;
  metrics::align_trajectory(metrics::Align::Origin, ref, aligned);
  const metrics::ApeResult ape = metrics::ape(ref, aligned);
  const auto pairs1 = metrics::rpe_pairs(ref, 1.0, metrics::DeltaUnit::Meters, false, 0.1);
  const auto pairs10 = metrics::rpe_pairs(ref, 10.0, metrics::DeltaUnit::Meters, false, 0.1);
  // Divergence (docs/RUN.md): the method says so, a pose is not finite, or the origin-aligned
  // position error exceeds 5 m + 10 % of the distance travelled at any scan.
  const std::vector<double> dist = truth_distance_at(*truth, times);
  bool diverged = !finite || says_diverged;
  for (std::size_t i = 0; i < ape.trans_m_per_pose.size() && !diverged; ++i)
    if (ape.trans_m_per_pose[i] > 5.0 + 0.10 * dist[i]) diverged = true;

  j["final_drift_pct"] = metrics::final_drift_pct(ref, est);
  j["ape_trans_m"] = to_json(ape.trans_m);
  j["rpe_1m"] = rpe_json(metrics::rpe(ref, est, pairs1));
  j["rpe_10m"] = rpe_json(metrics::rpe(ref, est, pairs10));
  j["kitti"] = to_json(metrics::kitti(ref, est));
  j["nees"] = nullptr;
  // Heading: the world-z part of the last estimate's attitude error Log(R R̂ᵀ) (origin-aligned, as
  // the APE; positive: the estimate is turned clockwise of the truth), and for a filter its own σ of
  // that angle and the 1-DOF NEES of it over the run.
  const double kDeg = 180.0 / M_PI;
  nlohmann::ordered_json heading;
  heading["final_error_deg"] = kDeg * so3::log(ref.back().q_W_B * aligned.back().q_W_B.conjugate()).z();
  heading["final_sigma_deg"] = nullptr;
  heading["nees_mean"] = nullptr;
  if (has_covariance) {
    // A method's world frame is its own (its start pose); NEES needs the estimate in W, so each
    // estimate (and its covariance) is moved by the same origin alignment as the APE's.
    const Iso3 T_align = ref.front().T_W_B() * est.front().T_W_B().inverse();
    const Mat3 R = T_align.linear();
    Eigen::Matrix<double, 9, 9> Rb = Eigen::Matrix<double, 9, 9>::Zero();
    for (int b = 0; b < 3; ++b) Rb.block<3, 3>(3 * b, 3 * b) = R;
    double sum = 0, sum_heading = 0;
    std::size_t n = 0, n_heading = 0;
    double block_sum[3] = {0, 0, 0};  // the 3-DOF NEES of position, velocity and attitude alone
    double body_sum = 0, body_velocity_sum = 0;  // with the velocity in the estimate's own axes (nees.hpp)
    for (const auto& e_in : m.estimates) {
      if (!e_in.has_covariance || !in_span(e_in.t, *truth)) continue;
      OdometryEstimate e = e_in;
      e.p_W = T_align * e_in.p_W;
      e.v_W = R * e_in.v_W;
      e.q_W_B = Quat(R) * e_in.q_W_B;
      e.P = Rb * e_in.P * Rb.transpose();
      const TrajectoryState s = truth->state(std::clamp(e.t, truth->t_begin(), truth->t_end()));
      const double v = nees(e, s.p_W, s.v_W, s.q_W_B);
      const Eigen::Matrix<double, 9, 1> err = nees_error(e, s.p_W, s.v_W, s.q_W_B);
      if (std::isfinite(v)) {
        sum += v;
        ++n;
        // P is positive definite here (nees() is finite), so each diagonal block is too, and so is
        // its carriage to the body velocity (full-rank J, odometry/nees.cpp).
        for (int b = 0; b < 3; ++b)
          block_sum[b] += err.segment<3>(3 * b).dot(e.P.block<3, 3>(3 * b, 3 * b).llt().solve(err.segment<3>(3 * b)));
        body_sum += nees_with_body_velocity(e, s.p_W, s.v_W, s.q_W_B);
        body_velocity_sum += nees_body_velocity(e, s.v_W, s.q_W_B);
      }
      const double var_z = e.P(8, 8);  // the attitude block's world-z variance
      if (std::isfinite(var_z) && var_z > 0.0) {
        const double ez = err(8);
        if (std::isfinite(ez)) {
          sum_heading += ez * ez / var_z;
          ++n_heading;
          heading["final_sigma_deg"] = kDeg * std::sqrt(var_z);
        }
      }
    }
    if (n)
      j["nees"] = {{"mean", sum / double(n)},
                   {"dof", 9},
                   {"position_mean", block_sum[0] / double(n)},
                   {"velocity_mean", block_sum[1] / double(n)},
                   {"attitude_mean", block_sum[2] / double(n)},
                   {"mean_with_body_velocity", body_sum / double(n)},
                   {"velocity_body_mean", body_velocity_sum / double(n)}};
    if (n_heading) heading["nees_mean"] = sum_heading / double(n_heading);
  }
  j["heading"] = heading;
  j["runtime_ms_per_scan"] = runtime;
  j["diverged"] = diverged;
  note_outside();
  return j;
}

}  // namespace raydar
