#pragma once
// Trajectory metrics with evo's semantics (MichaelGrupp/evo: sync.associate_trajectories,
// geometry.umeyama_alignment, metrics.APE / RPE, filters.filter_pairs_by_*), plus our additions:
// RPE as % of the pair's reference path length, KITTI drift and final drift.
#include <optional>
#include <vector>

#include "sim/types.hpp"

namespace raydar::metrics {

// rmse, mean, median, std (population), min, max over an error array. count == 0 → all NaN.
struct Stats {
  std::size_t count = 0;
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0;
};
Stats compute_stats(std::vector<double> values);

enum class Align { None, Origin, SE3, Sim3 };
enum class DeltaUnit { Frames, Meters };

struct EvalOptions {
  Align align = Align::None;
  double t_max_diff_s = 0.01;
  double t_offset_s = 0.0;        // added to the estimate's stamps before association
  double delta = 1.0;
  DeltaUnit delta_unit = DeltaUnit::Frames;
  double delta_tol = 0.1;         // relative, all-pairs metres mode (evo's rel_delta_tol)
  bool all_pairs = false;
  bool pairs_from_ref = false;
};

// Poses matched one to one, same length, ref[i] ↔ est[i].
struct Associated {
  PoseTrajectory ref, est;
};
// evo's nearest-stamp association: for each stamp of the shorter trajectory, the longer one's pose
// nearest in time (est stamps + offset), accepted within max_diff. Throws DataError on no overlap.
Associated associate(const PoseTrajectory& ref, const PoseTrajectory& est, double max_diff_s, double offset_s);

// Umeyama (1991) on positions, est → ref: p_ref ≈ c·R·p_est + t. Throws DataError when degenerate.
struct Similarity {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  double scale = 1.0;
};
Similarity umeyama(const std::vector<Vec3>& est, const std::vector<Vec3>& ref, bool with_scale);
// Applies `align` to est in place (origin: left-multiply by P_ref,0 · P_est,0⁻¹).
void align_trajectory(Align align, const PoseTrajectory& ref, PoseTrajectory& est);

// Path length along the poses' positions, and its running sum (cumulative[0] = 0).
std::vector<double> cumulative_distance(const PoseTrajectory& poses);

// Index pairs (i, j) for RPE from one trajectory, by evo's consecutive or all-pairs rules.
std::vector<std::pair<std::size_t, std::size_t>> rpe_pairs(const PoseTrajectory& poses, double delta, DeltaUnit unit,
                                                           bool all_pairs, double rel_tol);

struct ApeResult {
  Stats trans_m, rot_deg;
  std::vector<double> trans_m_per_pose;
};
ApeResult ape(const PoseTrajectory& ref, const PoseTrajectory& est);

struct RpeResult {
  std::size_t pairs = 0;
  Stats trans_m, rot_deg, trans_pct;
};
RpeResult rpe(const PoseTrajectory& ref, const PoseTrajectory& est, const std::vector<std::pair<std::size_t, std::size_t>>& pairs);

struct KittiResult {
  double trans_pct = 0;
  double rot_deg_per_m = 0;
  std::size_t segments = 0;
};
// KITTI devkit drift on reference segments of 100…800 m starting every `step` poses; nullopt when
// no segment fits (path under 100 m).
std::optional<KittiResult> kitti(const PoseTrajectory& ref, const PoseTrajectory& est, std::size_t step = 10);

// End-point position error / reference path length, in %, after origin alignment.
double final_drift_pct(const PoseTrajectory& ref, const PoseTrajectory& est);

struct EvalResult {
  std::size_t matched_poses = 0;
  double path_length_m = 0;
  ApeResult ape;
  RpeResult rpe;
  std::optional<KittiResult> kitti;
  double final_drift_pct = 0;
};
// What `raydar eval` computes: associate, align, APE, RPE, KITTI, final drift.
EvalResult evaluate(const PoseTrajectory& ref, const PoseTrajectory& est, const EvalOptions& opt);

}  // namespace raydar::metrics
