// scan_realism on synthetic planes with known sampling and noise: exact repeats give 1 and 0; a
// Poisson sampling of density ρ repeats within r with probability 1 − exp(−ρπr²); Gaussian noise σ
// normal to the plane gives a median point-to-plane distance of 0.674·σ·√(1 + 1/k) (the point's
// and the k-point plane fit's errors). And the neighbour grid is exact: a brute-force search gives
// the same numbers to the bit.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "sensors/scan_realism.hpp"
#include "sim/rng.hpp"

using namespace raydar;

namespace {

// Poisson samples of density rho (per m²) on the plane z = 0 over [−h, h]², normal noise sigma,
// in world coordinates.
std::vector<Vec3> plane_samples(double rho, double h, double sigma, Rng& rng, double inner = 1e9) {
  const auto n = static_cast<std::size_t>(rho * 4.0 * h * h);
  std::vector<Vec3> p;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 q(rng.uniform(-h, h), rng.uniform(-h, h), sigma * rng.normal());
    if (std::abs(q.x()) < inner && std::abs(q.y()) < inner) p.push_back(q);
  }
  return p;
}

std::vector<Vec3> in_frame(const Iso3& T_W_S, const std::vector<Vec3>& pts_W) {
  std::vector<Vec3> out;
  for (const Vec3& p : pts_W) out.push_back(T_W_S.inverse() * p);
  return out;
}

Iso3 pose(const Vec3& t, double yaw, double pitch) {
  Iso3 T = Iso3::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY())).toRotationMatrix();
  T.translation() = t;
  return T;
}

}  // namespace

TEST(ScanRealism, TheSameCloudMovedExactlyRepeatsEveryPointOnZeroThickness) {
  Rng rng(1);
  const std::vector<Vec3> w = plane_samples(100, 5, 0.0, rng);
  const Iso3 T_W_prev = pose(Vec3(0, 0, 2), 0.1, 0.3), T_W_curr = pose(Vec3(0.4, 0.1, 2.1), 0.15, 0.25);
  const ScanRealism r = scan_realism(in_frame(T_W_prev, w), in_frame(T_W_curr, w), T_W_prev.inverse() * T_W_curr);
  EXPECT_EQ(r.points, w.size());
  EXPECT_DOUBLE_EQ(r.repeatability, 1.0);
  EXPECT_LT(r.median_point_to_plane_m, 1e-9);
  EXPECT_GT(r.with_plane, w.size() * 9 / 10);
}

// Independent samplings of one plane, current points inside a margin so that every one has its
// full neighbourhood. Tolerance: 5 binomial standard errors.
TEST(ScanRealism, IndependentSamplingsRepeatAsAPoissonProcess) {
  Rng rng(2);
  const double rho = 100, r = 0.1;
  const std::vector<Vec3> prev = plane_samples(rho, 6, 0.0, rng), curr = plane_samples(rho, 6, 0.0, rng, 5.0);
  const ScanRealism s = scan_realism(prev, curr, Iso3::Identity());
  const double p = 1.0 - std::exp(-rho * std::numbers::pi * r * r);
  EXPECT_NEAR(s.repeatability, p, 5.0 * std::sqrt(p * (1 - p) / curr.size()));
}

// The distance of a noisy point to the plane through k noisy neighbours is N(0, σ²(1 + 1/k)) to
// first order (the fit's offset error; its tilt adds a little more at the neighbours' spread), so
// the median is 0.674·σ·√(1 + 1/k) and at most ~10 % above it; and it is not fooled by the
// sensor frames: the same scans seen from two poses give the same numbers.
TEST(ScanRealism, MedianPointToPlaneIsTheNoiseOfPointAndFit) {
  Rng rng(3);
  const double sigma = 0.02;
  const int k = ScanRealismConfig{}.plane_neighbours;
  const std::vector<Vec3> prev = plane_samples(200, 6, sigma, rng), curr = plane_samples(200, 6, sigma, rng, 5.0);
  const ScanRealism s = scan_realism(prev, curr, Iso3::Identity());
  const double expected = 0.6745 * sigma * std::sqrt(1.0 + 1.0 / k);
  EXPECT_GT(s.median_point_to_plane_m, 0.97 * expected);
  EXPECT_LT(s.median_point_to_plane_m, 1.10 * expected);
  const Iso3 T_W_prev = pose(Vec3(1, 2, 3), 0.4, -0.2), T_W_curr = pose(Vec3(1.5, 2, 3), 0.5, -0.1);
  const ScanRealism moved = scan_realism(in_frame(T_W_prev, prev), in_frame(T_W_curr, curr), T_W_prev.inverse() * T_W_curr);
  EXPECT_NEAR(moved.median_point_to_plane_m, s.median_point_to_plane_m, 1e-3 * sigma);
  EXPECT_NEAR(moved.repeatability, s.repeatability, 2.0 / curr.size());
}

TEST(ScanRealism, EmptyCloudsGiveZeros) {
  const ScanRealism s = scan_realism({}, {}, Iso3::Identity());
  EXPECT_EQ(s.points, 0u);
  EXPECT_EQ(s.repeatability, 0.0);
  const ScanRealism t = scan_realism({}, {Vec3(1, 2, 3)}, Iso3::Identity());
  EXPECT_EQ(t.repeatability, 0.0);
  EXPECT_EQ(t.with_plane, 0u);
}

namespace {

// The definition computed without a grid: every previous point against every current one, the
// neighbours ordered by (squared distance, index), the plane of the nearest k.
ScanRealism brute_force_realism(const std::vector<Vec3>& prev, const std::vector<Vec3>& curr, const ScanRealismConfig& cfg) {
  ScanRealism out;
  out.points = curr.size();
  const double r = std::max(cfg.plane_radius_m, cfg.repeat_radius_m);
  std::vector<double> dist;
  std::size_t repeated = 0;
  for (const Vec3& q : curr) {
    std::vector<std::pair<double, std::uint32_t>> nb;
    for (std::uint32_t i = 0; i < prev.size(); ++i)
      if ((prev[i] - q).squaredNorm() <= r * r) nb.emplace_back((prev[i] - q).squaredNorm(), i);
    if (nb.empty()) continue;
    std::sort(nb.begin(), nb.end());
    const std::size_t k = std::min<std::size_t>(nb.size(), static_cast<std::size_t>(cfg.plane_neighbours));
    if (nb[0].first <= cfg.repeat_radius_m * cfg.repeat_radius_m) ++repeated;
    if (nb[k - 1].first > cfg.plane_radius_m * cfg.plane_radius_m || k < static_cast<std::size_t>(cfg.min_plane_neighbours)) continue;
    Vec3 mean = Vec3::Zero();
    for (std::size_t j = 0; j < k; ++j) mean += prev[nb[j].second];
    mean /= static_cast<double>(k);
    Mat3 cov = Mat3::Zero();
    for (std::size_t j = 0; j < k; ++j) cov += (prev[nb[j].second] - mean) * (prev[nb[j].second] - mean).transpose();
    dist.push_back(std::abs(Eigen::SelfAdjointEigenSolver<Mat3>(cov).eigenvectors().col(0).dot(q - mean)));
  }
  out.repeatability = curr.empty() ? 0.0 : static_cast<double>(repeated) / static_cast<double>(curr.size());
  out.with_plane = dist.size();
  if (!dist.empty()) {
    std::nth_element(dist.begin(), dist.begin() + static_cast<std::ptrdiff_t>(dist.size() / 2), dist.end());
    out.median_point_to_plane_m = dist[dist.size() / 2];
  }
  return out;
}

}  // namespace

// Clustered clouds around the origin (negative cells too), on a 0.05 m lattice so that points fall
// on cell faces, repeat exactly and tie in distance; some previous points duplicated.
TEST(ScanRealism, TheGridGivesTheBruteForceNumbersToTheBit) {
  Rng rng(4);
  const auto lattice = [&](double h) { return 0.05 * std::round(rng.uniform(-h, h) / 0.05); };
  for (int trial = 0; trial < 6; ++trial) {
    std::vector<Vec3> prev, curr;
    for (int i = 0; i < 600; ++i) prev.emplace_back(lattice(2.0), lattice(2.0), lattice(0.6));
    for (int i = 0; i < 40; ++i) prev.push_back(prev[static_cast<std::size_t>(i * 7)]);
    for (int i = 0; i < 300; ++i) curr.emplace_back(trial % 2 ? lattice(2.2) : rng.uniform(-2.2, 2.2), lattice(2.2), lattice(0.7));
    const Iso3 T = trial < 2 ? Iso3::Identity() : pose(Vec3(0.05 * trial, -0.1, 0.0), 0.02 * trial, 0.0);
    ScanRealismConfig cfg;
    if (trial >= 4) cfg.plane_radius_m = 0.3, cfg.repeat_radius_m = 0.15;
    std::vector<Vec3> curr_prev;
    for (const Vec3& c : curr) curr_prev.push_back(T * c);
    const ScanRealism grid = scan_realism(prev, curr, T, cfg), brute = brute_force_realism(prev, curr_prev, cfg);
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_EQ(grid.points, brute.points);
    EXPECT_EQ(grid.with_plane, brute.with_plane);
    EXPECT_GT(brute.with_plane, 30u);
    EXPECT_EQ(grid.repeatability, brute.repeatability);
    EXPECT_GT(brute.repeatability, 0.0);
    EXPECT_EQ(grid.median_point_to_plane_m, brute.median_point_to_plane_m);
  }
}

// Where single precision cannot decide (scan_realism drops candidates on float distances first,
// sim/float_distances.hpp): a kilometre from the origin, a 0.1 m lattice (not binary, so lattice
// distances differ in their last bits) with copies moved by 1e-9 to 1e-7 m (ties in float, not in
// double) and exact duplicates, where the 10 nearest are picked among near-ties; and a 0.5 m lattice
// (the cells' side: points on cell faces) with queries at the radius (0.5 m) or the repeat radius
// (0.1 m) of a lattice point in a random direction, so whether that point counts turns on the last
// bits of its distance, and with it the query's plane. One query a call, so every query's repeat,
// plane and distance are compared, not only the median.
TEST(ScanRealism, TheSinglePrecisionFilterKeepsTheExactAnswerFarFromTheOrigin) {
  Rng rng(7);
  const Vec3 far(1000.0, -2000.0, 500.0);
  std::vector<Vec3> dense, sparse;
  for (int x = -6; x <= 6; ++x)
    for (int y = -6; y <= 6; ++y)
      for (int z = -3; z <= 3; ++z)
        if (rng.uniform(0, 1) < 0.4) dense.push_back(far + Vec3(0.1 * x, 0.1 * y, 0.1 * z));
  const std::size_t n = dense.size();
  for (std::size_t i = 0; i < n; i += 4)
    dense.push_back(dense[i] + std::pow(10.0, rng.uniform(-9, -7)) * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
  for (std::size_t i = 1; i < n; i += 5) dense.push_back(dense[i]);
  for (int x = -3; x <= 3; ++x)
    for (int y = -3; y <= 3; ++y)
      for (int z = -2; z <= 2; ++z)
        if (rng.uniform(0, 1) < 0.8) sparse.push_back(far + Vec3(0.5 * x, 0.5 * y, 0.5 * z));
  const auto cell = [&](int h) { return static_cast<double>(static_cast<int>(std::floor(rng.uniform(-h, h + 1)))); };
  const auto unit = [&] {
    const Vec3 u(rng.normal(), rng.normal(), rng.normal());
    return Vec3(u / u.norm());
  };
  const ScanRealismConfig cfg;
  ScanRealismConfig few = cfg;  // on the 0.5 m lattice a query has a handful of neighbours within 0.5 m
  few.min_plane_neighbours = 3;
  std::size_t planar[2] = {0, 0}, repeated[2] = {0, 0}, queries[2] = {0, 0};
  for (int trial = 0; trial < 400; ++trial) {
    const bool on_sparse = trial % 2 == 1;
    const Vec3 q = on_sparse ? Vec3(far + 0.5 * Vec3(cell(2), cell(2), cell(1)) + (trial % 3 ? 0.5 : 0.1) * unit())
                   : trial % 4 == 0 ? Vec3(far + 0.1 * Vec3(cell(4), cell(4), cell(2)))
                                    : Vec3(far + Vec3(rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(-0.2, 0.2)));
    const std::vector<Vec3>& prev = on_sparse ? sparse : dense;
    const ScanRealism grid = scan_realism(prev, {q}, Iso3::Identity(), on_sparse ? few : cfg),
                      brute = brute_force_realism(prev, {q}, on_sparse ? few : cfg);
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_EQ(grid.with_plane, brute.with_plane);
    EXPECT_EQ(grid.repeatability, brute.repeatability);
    EXPECT_EQ(grid.median_point_to_plane_m, brute.median_point_to_plane_m);
    planar[on_sparse] += brute.with_plane;
    repeated[on_sparse] += brute.repeatability > 0.0 ? 1 : 0;
    ++queries[on_sparse];
  }
  // Both kinds of answer occur on the sparse lattice, and the dense one fits planes throughout.
  EXPECT_GT(planar[1], 20u);
  EXPECT_GT(repeated[1], 20u);
  EXPECT_EQ(planar[0], queries[0]);
}
