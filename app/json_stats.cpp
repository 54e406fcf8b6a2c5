#include "app/json_stats.hpp"

namespace raydar {

nlohmann::ordered_json to_json(const metrics::Stats& s) {
  if (s.count == 0) return nullptr;
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std}, {"min", s.min}, {"max", s.max}};
}

nlohmann::ordered_json to_json(const std::optional<metrics::KittiResult>& k) {
  if (!k) return nullptr;
  return {{"trans_pct", k->trans_pct}, {"rot_deg_per_m", k->rot_deg_per_m}};
}

nlohmann::ordered_json to_json(const metrics::EvalResult& r) {
  return {{"matched_poses", r.matched_poses},
          {"path_length_m", r.path_length_m},
          {"ape", {{"trans_m", to_json(r.ape.trans_m)}, {"rot_deg", to_json(r.ape.rot_deg)}}},
          {"rpe",
           {{"pairs", r.rpe.pairs},
            {"trans_m", to_json(r.rpe.trans_m)},
            {"rot_deg", to_json(r.rpe.rot_deg)},
            {"trans_pct", to_json(r.rpe.trans_pct)}}},
          {"kitti", to_json(r.kitti)},
          {"final_drift_pct", r.final_drift_pct}};
}

}  // namespace raydar
