#pragma once
// Exact nearest-neighbour search over a fixed set of points: a k-d tree with leaf buckets (Friedman,
// Bentley & Finkel 1977), each subtree's points contiguous in tree order, and the incremental
// box distance of Arya & Mount (1993) to skip subtrees that cannot hold a closer point. No
// allocation per query.
//
// The answer is canonical: neighbours ordered by squared distance, equal distances by ascending
// index, so the k nearest are the first k of that order whatever the tree's shape (and a tie at the
// k-th place goes to the lower index). nanoflann, which this replaces, gave the same answers except
// on exact ties, where its order followed the traversal.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "sim/types.hpp"

namespace raydar {

// The k best (squared distance, index) pairs offered so far, in canonical order (distance, then
// index), kept in the caller's arrays; only points strictly closer than limit2 enter. Shared by
// every exact k-NN here, so they all break ties the same way.
struct KBest {
  std::size_t* idx;
  double* d2;
  std::size_t k, n = 0;
  double limit2;

  // The distance a candidate must beat (ties then go by index).
  double worst() const { return n < k ? limit2 : d2[k - 1]; }
  void offer(double d, std::size_t i) {
    if (n < k ? !(d < limit2) : !before(d, i, k - 1)) return;
    std::size_t s = n < k ? n++ : k - 1;
    for (; s > 0 && before(d, i, s - 1); --s) {
      d2[s] = d2[s - 1];
      idx[s] = idx[s - 1];
    }
    d2[s] = d;
    idx[s] = i;
  }

 private:
  bool before(double d, std::size_t i, std::size_t slot) const { return d < d2[slot] || (d == d2[slot] && i < idx[slot]); }
};

class KdTree {
 public:
  KdTree() = default;
  // Copies the points (in tree order); the caller's buffer may change afterwards.
  explicit KdTree(const std::vector<Vec3>& points);

  std::size_t size() const { return points_.size(); }

  // The nearest point closer than radius_m (every neighbour search takes a plain radius in metres;
  // LocalMap::nearest too). False if there is none.
  bool nearest(const Vec3& q, double radius_m, std::size_t* index, double* sq_dist_m2) const;
  // Up to k nearest points closer than radius_m, closest first; returns how many were found (< k
  // only if fewer than k points are that close). `indices` and `sq_dists_m2` must hold k entries.
  // A caller that knows k points within some distance passes it: the same answer, found sooner.
  std::size_t knn(const Vec3& q, std::size_t k, std::size_t* indices, double* sq_dists_m2,
                  double radius_m = std::numeric_limits<double>::infinity()) const;

 private:
  // A leaf holds points [begin, end); an inner node splits on `dim` at `split`: its children are
  // nodes `begin` (coordinates ≤ split) and `end` (≥ split).
  struct Node {
    double split = 0.0;
    std::uint32_t begin = 0, end = 0;
    int dim = -1;  // −1: leaf
  };
  std::uint32_t build(std::uint32_t lo, std::uint32_t hi);
  void search(std::uint32_t node, const Vec3& q, double* gap2, double min2, KBest& best) const;

  std::vector<Vec3> points_;        // tree order
  std::vector<std::uint32_t> ids_;  // ids_[i]: points_[i]'s index in the caller's points
  std::vector<Node> nodes_;         // nodes_[0] is the root
};

// The squared distance, summed x, y, z in that order (the order every search here uses, so equal
// points give equal distances bit for bit).
inline double sq_dist(const Vec3& a, const Vec3& b) {
  const double dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace raydar
