#include <gtest/gtest.h>

#include <sstream>

#include "sim/error.hpp"
#include "sim/tum.hpp"

using namespace raydar;

namespace {
std::string error_of(const std::string& text) {
  std::istringstream in(text);
  try {
    parse_tum(in, "traj.tum");
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Tum, RoundTripKeepsNineDecimals) {
  PoseTrajectory p(2);
  p[0].t = 0.123456789;
  p[0].p_W = Vec3(1.000000001, -2.5, 3.25);
  p[1].t = 1.5;
  p[1].q_W_B = Quat(Eigen::AngleAxisd(0.7, Vec3::UnitZ()));
  std::stringstream ss;
  write_tum(ss, p);
  const PoseTrajectory q = parse_tum(ss, "mem");
  ASSERT_EQ(q.size(), 2u);
  EXPECT_DOUBLE_EQ(q[0].t, 0.123456789);
  EXPECT_NEAR(q[0].p_W.x(), 1.000000001, 1e-12);
  EXPECT_NEAR(q[1].q_W_B.angularDistance(p[1].q_W_B), 0.0, 1e-8);
}

TEST(Tum, FileOrderIsXyzwAndCommentsAreSkipped) {
  std::istringstream in("# header\n\n0 1 2 3 0 0 0.7071067811865476 0.7071067811865476\n");
  const PoseTrajectory q = parse_tum(in, "mem");
  ASSERT_EQ(q.size(), 1u);
  EXPECT_NEAR(q[0].q_W_B.w(), 0.7071067811865476, 1e-12);
  EXPECT_NEAR(q[0].q_W_B.z(), 0.7071067811865476, 1e-12);
}

TEST(Tum, MalformedLinesNameFileAndLine) {
  EXPECT_NE(error_of("0 0 0 0 0 0 0 1\n1 0 0 0 0 0 1\n").find("traj.tum:2: expected 8 columns"), std::string::npos);
  EXPECT_NE(error_of("0 0 0 x 0 0 0 1\n").find("traj.tum:1: column 4 is not a finite number"), std::string::npos);
  EXPECT_NE(error_of("0 0 0 0 0 0 0 1.01\n").find("traj.tum:1: quaternion norm"), std::string::npos);
  EXPECT_NE(error_of("0 0 0 0 0 0 0 1\n0 0 0 0 0 0 0 1\n").find("traj.tum:2: stamp 0 does not increase"), std::string::npos);
  EXPECT_EQ(error_of("0 0 0 0 0 0 0 1.0005\n"), "");  // within 1e-3 of unit norm
}
