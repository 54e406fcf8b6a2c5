// The exact neighbour searches over a fixed cloud (odometry/kdtree.hpp, odometry/cloud_knn.hpp)
// against brute force, on random clouds and on integer lattices with duplicated points, where many
// distances tie exactly: the answer must be the canonical one, ordered by squared distance and then
// by index, whatever the tree's shape or the voxel size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <utility>

#include "odometry/cloud_knn.hpp"
#include "odometry/kdtree.hpp"
#include "sim/rng.hpp"

namespace raydar {
namespace {

using Answer = std::vector<std::pair<double, std::size_t>>;

// The first k of all points ordered by (squared distance, index), only those closer than limit2.
Answer brute_force(const std::vector<Vec3>& pts, const Vec3& q, std::size_t k, double limit2) {
  Answer all;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (sq_dist(q, pts[i]) < limit2) all.emplace_back(sq_dist(q, pts[i]), i);
  std::sort(all.begin(), all.end());
  if (all.size() > k) all.resize(k);
  return all;
}

Answer tree_knn(const KdTree& tree, const Vec3& q, std::size_t k) {
  std::vector<std::size_t> idx(k);
  std::vector<double> d2(k);
  const std::size_t n = tree.knn(q, k, idx.data(), d2.data());
  Answer a;
  for (std::size_t j = 0; j < n; ++j) a.emplace_back(d2[j], idx[j]);
  return a;
}

std::vector<Vec3> random_cloud(std::size_t n, Rng& rng) {
  std::vector<Vec3> p(n);
  for (auto& x : p) x = Vec3(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-3, 3));
  return p;
}

// Points on a 0.5 m lattice (exactly representable, so lattice distances tie bit for bit), a third
// of them duplicated, in shuffled order.
std::vector<Vec3> lattice_cloud(Rng& rng) {
  std::vector<Vec3> p;
  for (int x = -6; x <= 6; ++x)
    for (int y = -6; y <= 6; ++y)
      for (int z = -2; z <= 2; ++z)
        if (rng.uniform(0, 1) < 0.6) p.emplace_back(0.5 * x, 0.5 * y, 0.5 * z);
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; i += 3) p.push_back(p[i]);
  for (std::size_t i = p.size() - 1; i > 0; --i)
    std::swap(p[i], p[static_cast<std::size_t>(rng.uniform(0, 1) * static_cast<double>(i + 1)) % (i + 1)]);
  return p;
}

std::vector<Vec3> queries(const std::vector<Vec3>& pts, Rng& rng) {
  std::vector<Vec3> q(pts.begin(), pts.begin() + 100);  // on points (and on duplicates)
  for (int i = 0; i < 100; ++i) q.emplace_back(rng.uniform(-12, 12), rng.uniform(-12, 12), rng.uniform(-4, 4));
  for (int i = 0; i < 100; ++i) q.emplace_back(0.25 * std::round(rng.uniform(-30, 30)), 0.25 * std::round(rng.uniform(-30, 30)), 0.25);
  return q;
}

TEST(KdTree, KnnAndNearestAreTheCanonicalBruteForceAnswerWithTiesAndDuplicates) {
  Rng rng = Rng::stream(3, "knn_test");
  for (const std::vector<Vec3>& pts : {random_cloud(1500, rng), lattice_cloud(rng)}) {
    const KdTree tree(pts);
    ASSERT_EQ(tree.size(), pts.size());
    for (const Vec3& q : queries(pts, rng)) {
      for (std::size_t k : {1u, 7u, 20u}) ASSERT_EQ(tree_knn(tree, q, k), brute_force(pts, q, k, 1e300));
      for (double radius : {0.5, 0.75, 3.0}) {
        std::size_t i = 0;
        double d2 = 0.0;
        const Answer want = brute_force(pts, q, 1, radius * radius);
        ASSERT_EQ(tree.nearest(q, radius, &i, &d2), !want.empty());
        if (!want.empty()) {
          ASSERT_EQ(Answer({{d2, i}}), want);
        }
      }
    }
  }
}

TEST(KdTree, SmallAndEmptyClouds) {
  const KdTree empty;
  std::size_t i = 0;
  double d2 = 0.0;
  EXPECT_FALSE(empty.nearest(Vec3::Zero(), 10.0, &i, &d2));
  EXPECT_EQ(tree_knn(empty, Vec3::Zero(), 3).size(), 0u);
  const std::vector<Vec3> two{Vec3(1, 0, 0), Vec3(1, 0, 0)};
  const KdTree tree(two);
  EXPECT_EQ(tree_knn(tree, Vec3::Zero(), 5), Answer({{1.0, 0}, {1.0, 1}}));  // fewer than k: all of them
  EXPECT_FALSE(tree.nearest(Vec3::Zero(), 1.0, &i, &d2));                     // strictly closer than the radius
}

// for_each_knn on pts must give every point, once, the brute-force answer, for voxels smaller than,
// like and larger than the neighbourhoods.
void expect_canonical_cloud_knn(const std::vector<Vec3>& pts, const std::vector<std::size_t>& ks) {
  const KdTree tree(pts);
  for (double cell_m : {0.3, 1.0, 4.0}) {
    for (std::size_t k : ks) {
      std::vector<Answer> got(pts.size());
      std::vector<int> visits(pts.size(), 0);
      std::mutex m;
      for_each_knn(pts, tree, k, cell_m, [&](std::size_t i, const std::size_t* idx, std::size_t n) {
        Answer a;
        for (std::size_t j = 0; j < n; ++j) a.emplace_back(sq_dist(pts[i], pts[idx[j]]), idx[j]);
        const std::lock_guard<std::mutex> lock(m);
        got[i] = a;
        ++visits[i];
      });
      for (std::size_t i = 0; i < pts.size(); ++i) {
        ASSERT_EQ(visits[i], 1) << i;
        ASSERT_EQ(got[i], brute_force(pts, pts[i], k, 1e300)) << "point " << i << " cell " << cell_m << " k " << k;
      }
    }
  }
}

TEST(CloudKnn, EveryPointGetsTheTreesAnswerForAnyVoxelSize) {
  Rng rng = Rng::stream(4, "knn_test");
  for (const std::vector<Vec3>& pts : {random_cloud(1500, rng), lattice_cloud(rng)}) expect_canonical_cloud_knn(pts, {1, 20});
}

// Where single precision cannot order the candidates (odometry/cloud_knn.cpp filters them in
// float): a kilometre from the origin, on a 0.1 m lattice (not binary, so lattice distances differ
// in their last bits), with copies moved by 1e-9 to 1e-7 m (below float resolution at the block's
// scale, so float distances tie where double ones do not), exact duplicates, and whole-metre
// coordinates on the voxels' faces.
TEST(CloudKnn, TheSinglePrecisionFilterKeepsTheExactAnswerFarFromTheOrigin) {
  Rng rng = Rng::stream(5, "knn_test");
  const Vec3 far(1000.0, -2000.0, 500.0);
  std::vector<Vec3> pts;
  for (int x = -8; x <= 8; ++x)
    for (int y = -8; y <= 8; ++y)
      for (int z = -3; z <= 3; ++z)
        if (rng.uniform(0, 1) < 0.4) pts.push_back(far + Vec3(0.1 * x, 0.1 * y, 0.1 * z));
  const std::size_t n = pts.size();
  for (std::size_t i = 0; i < n; i += 4) {
    const double step = std::pow(10.0, rng.uniform(-9, -7));
    pts.push_back(pts[i] + step * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
  }
  for (std::size_t i = 1; i < n; i += 5) pts.push_back(pts[i]);
  for (std::size_t i = pts.size() - 1; i > 0; --i)
    std::swap(pts[i], pts[static_cast<std::size_t>(rng.uniform(0, 1) * static_cast<double>(i + 1)) % (i + 1)]);
  expect_canonical_cloud_knn(pts, {1, 7, 20});
  std::vector<Vec3> random = random_cloud(1500, rng);
  for (Vec3& p : random) p += far;
  expect_canonical_cloud_knn(random, {7, 20});
}

TEST(CloudKnn, ACloudSmallerThanKGivesEveryPointAllOfIt) {
  const std::vector<Vec3> pts{Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(5, 5, 5)};
  const KdTree tree(pts);
  std::vector<std::size_t> counts(pts.size(), 99);
  for_each_knn(pts, tree, 20, 1.0, [&](std::size_t i, const std::size_t*, std::size_t n) { counts[i] = n; });
  EXPECT_EQ(counts, std::vector<std::size_t>(3, 3));
}

}  // namespace
}  // namespace raydar
