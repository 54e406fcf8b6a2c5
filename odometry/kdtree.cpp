#include "odometry/kdtree.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace raydar {

namespace {
// Points per leaf: a leaf's distances are one short loop over contiguous points. [modelling choice:
// speed only, measured on mine scans with tests/bench/bench_registration.cpp; the answers do not
// depend on it]
constexpr std::uint32_t kLeafSize = 8;
// Rounding slack of the incremental box distance: a subtree whose bound is within it of the
// current worst distance is still searched, so a tie is never lost.
constexpr double kBoundSlack = 1e-9;
}  // namespace

KdTree::KdTree(const std::vector<Vec3>& points) {
  if (points.empty()) return;
  ids_.resize(points.size());
  std::iota(ids_.begin(), ids_.end(), 0u);
  points_ = points;
  nodes_.reserve(2 * points.size() / kLeafSize + 2);
  build(0, static_cast<std::uint32_t>(points.size()));
  std::vector<Vec3> ordered(points.size());
  for (std::size_t i = 0; i < ids_.size(); ++i) ordered[i] = points[ids_[i]];
  points_ = std::move(ordered);
}

// Splits [lo, hi) of ids_ at its median along the widest axis of its bounding box.
std::uint32_t KdTree::build(std::uint32_t lo, std::uint32_t hi) {
  const auto node = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  if (hi - lo <= kLeafSize) {
    nodes_[node].begin = lo;
    nodes_[node].end = hi;
    return node;
  }
  Vec3 mn = points_[ids_[lo]], mx = mn;
  for (std::uint32_t i = lo + 1; i < hi; ++i) {
    mn = mn.cwiseMin(points_[ids_[i]]);
    mx = mx.cwiseMax(points_[ids_[i]]);
  }
  int dim = 0;
  (mx - mn).maxCoeff(&dim);
  const std::uint32_t mid = lo + (hi - lo) / 2;
  std::nth_element(ids_.begin() + lo, ids_.begin() + mid, ids_.begin() + hi,
                   [&](std::uint32_t a, std::uint32_t b) { return points_[a][dim] < points_[b][dim]; });
  const double split = points_[ids_[mid]][dim];
  const std::uint32_t left = build(lo, mid);
  const std::uint32_t right = build(mid, hi);
  nodes_[node] = Node{split, left, right, dim};
  return node;
}

// Depth first, nearer child first; gap2[d] is the squared gap from q to this subtree's box along
// axis d and min2 their sum, a lower bound on the distance to every point in the subtree.
void KdTree::search(std::uint32_t node_index, const Vec3& q, double* gap2, double min2, KBest& best) const {
  const Node& node = nodes_[node_index];
  if (node.dim < 0) {
    for (std::uint32_t i = node.begin; i < node.end; ++i) best.offer(sq_dist(q, points_[i]), ids_[i]);
    return;
  }
  const double diff = q[node.dim] - node.split;
  const std::uint32_t near = diff < 0.0 ? node.begin : node.end;
  const std::uint32_t far = diff < 0.0 ? node.end : node.begin;
  search(near, q, gap2, min2, best);
  const double cut2 = diff * diff;
  const double far_min2 = min2 - gap2[node.dim] + cut2;
  if (far_min2 > best.worst() * (1.0 + kBoundSlack)) return;
  const double saved = gap2[node.dim];
  gap2[node.dim] = cut2;
  search(far, q, gap2, far_min2, best);
  gap2[node.dim] = saved;
}

bool KdTree::nearest(const Vec3& q, double radius_m, std::size_t* index, double* sq_dist_m2) const {
  if (nodes_.empty()) return false;
  KBest best{index, sq_dist_m2, 1, 0, radius_m * radius_m};
  double gap2[3] = {0.0, 0.0, 0.0};
  search(0, q, gap2, 0.0, best);
  return best.n == 1;
}

std::size_t KdTree::knn(const Vec3& q, std::size_t k, std::size_t* indices, double* sq_dists_m2, double radius_m) const {
  if (nodes_.empty() || k == 0) return 0;
  KBest best{indices, sq_dists_m2, k, 0, radius_m * radius_m};
  double gap2[3] = {0.0, 0.0, 0.0};
  search(0, q, gap2, 0.0, best);
  return best.n;
}

}  // namespace raydar
