// Bullet vehicles: controls act as expected, physical sanity at rest and while coasting, bumps give
// the vertical accelerations a linear pitch-plane model of the same vehicle predicts, no floor
// penetration, determinism, and route following on a flat loop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "tests/support/drive_worlds.hpp"
#include "drive/bullet_vehicle.hpp"
#include "drive/drive.hpp"

namespace raydar {
namespace {

TEST(BulletVehicle, DriveForcePushesAlongBodyXAndPositiveSteerTurnsLeft) {
  const TriangleMesh floor = test::grid_floor(-60, 60, -60, 60, 5.0);
  BulletVehicle car(floor, vehicle_preset("pickup"), Vec3(0, 0, 0), Vec3(1, 0, 0));
  for (int k = 0; k < 800; ++k) car.step({0.0, 2300.0, 0.0});  // 1 m/s² for 2 s
  BodyState s = car.state();
  EXPECT_NEAR(s.v_W.x(), 2.0, 0.05);
  EXPECT_NEAR(s.v_W.y(), 0.0, 1e-6);
  EXPECT_EQ(car.wheels_in_contact(), 4);
  for (int k = 0; k < 400; ++k) car.step({0.2, 0.0, 0.0});
  s = car.state();
  EXPECT_GT(s.omega_W.z(), 0.05);  // yawing left
  EXPECT_GT(s.v_W.y(), 0.1);
}

TEST(BulletVehicle, CoastingOnAFlatFloorDoesNotGainEnergy) {
  const TriangleMesh floor = test::grid_floor(-20, 200, -30, 30, 5.0);
  const VehicleConfig cfg = vehicle_preset("pickup");
  BulletVehicle car(floor, cfg, Vec3(0, 0, 0), Vec3(1, 0, 0));
  for (int k = 0; k < 1600; ++k) car.step({0.05, k < 1200 ? 4600.0 : 0.0, 0.0});
  // Rigid-body energy plus the springs' energy, from the exact step state.
  auto energy = [&](const BodyState& s) {
    const Vec3 w_B = s.q_W_B.conjugate() * s.omega_W;
    return 0.5 * cfg.mass_kg * s.v_W.squaredNorm() + 0.5 * w_B.dot(cfg.inertia_kgm2.cwiseProduct(w_B)) +
           cfg.mass_kg * kGravity * s.p_W.z();
  };
  const double e0 = energy(car.state());
  double e_max = e0;
  for (int k = 0; k < 4000; ++k) {
    car.step({0.05, 0.0, 0.0});
    e_max = std::max(e_max, energy(car.state()));
  }
  const double kinetic0 = 0.5 * cfg.mass_kg * car.state().v_W.squaredNorm();
  EXPECT_GT(kinetic0, 10000.0);  // still rolling at several m/s
  EXPECT_LT(e_max - e0, 1e-3 * kinetic0);
  EXPECT_LE(energy(car.state()), e0);
}

// A straight 80 m route on a finely meshed floor, optionally with one raised-cosine bump across
// the whole width (the mine's bump shape: height h over length 2a).
struct BumpWorld {
  double h = 0.0, a = 1.0, xc = 40.0;
  double z(double x) const { return std::abs(x - xc) < a ? 0.5 * h * (1.0 + std::cos(M_PI * (x - xc) / a)) : 0.0; }
  double dz(double x) const { return std::abs(x - xc) < a ? -0.5 * h * M_PI / a * std::sin(M_PI * (x - xc) / a) : 0.0; }
  World world() const {
    World w;
    w.kind = "box";
    w.mesh = test::grid_floor(-10, 90, -4, 4, 0.05, [this](double x, double) { return z(x); }, 1.0);
    w.materials.push_back(Material{});
    w.route = test::filleted_route({{0, 0}, {80, 0}}, 5.0, 3.0, 2.0, nullptr, 0.5);
    return w;
  }
};

TEST(BulletDrive, FlatFloorGivesNoVerticalAccelerationAndTheBodyNeverTouches) {
  const BumpWorld flat;
  const DriveResult r = drive(flat.world(), vehicle_preset("pickup"), 1);
  double worst = 0.0;
  for (double t = 0.0; t <= r.truth.t_end(); t += 0.005) worst = std::max(worst, std::abs(r.truth.state(t).a_W.z()));
  // Only the squat and dive of the body under the driver's ≤ 1.5 m/s² speed changes (the CoM moves
  // by millimetres); a bump gives tens of times more (next test).
  EXPECT_LT(worst, 0.1);
  EXPECT_EQ(r.stats.body_contact_steps, 0u);
}

// Linear pitch-plane model: heave z and pitch φ (about B's y, nose down positive) on two axles of
// two springs K and dampers C each, road heights u_f, u_r at the axles:
//   m z̈ = Σ F_i,  I_y φ̈ = −Σ x_i F_i,  F_i = 2K (u_i − z + x_i φ) + 2C (u̇_i − ż + x_i φ̇).
double model_peak_heave_accel(const VehicleConfig& c, const BumpWorld& b, const Trajectory& truth, double t0, double t1) {
  const double K = c.suspension.stiffness_npm;
  const double C = c.suspension.damping_ratio * std::sqrt(K / c.mass_kg) * c.mass_kg;
  const double xf = c.wheelbase_m - c.cg_to_rear_axle_m, xr = -c.cg_to_rear_axle_m;
  double z = 0, zd = 0, ph = 0, phd = 0, peak = 0;
  const double h = 1e-4;
  for (double t = t0; t < t1; t += h) {
    const TrajectoryState s = truth.state(t);
    const double xb = s.p_W.x(), vx = s.v_W.x();
    double F[2];
    const double xs[2] = {xf, xr};
    for (int i = 0; i < 2; ++i) {
      const double u = b.z(xb + xs[i]), ud = b.dz(xb + xs[i]) * vx;
      F[i] = 2 * K * (u - z + xs[i] * ph) + 2 * C * (ud - zd + xs[i] * phd);
    }
    const double zdd = (F[0] + F[1]) / c.mass_kg;
    const double phdd = -(xs[0] * F[0] + xs[1] * F[1]) / c.inertia_kgm2.y();
    peak = std::max(peak, std::abs(zdd));
    zd += zdd * h;
    phd += phdd * h;
    z += zd * h;
    ph += phd * h;
  }
  return peak;
}

TEST(BulletDrive, BumpGivesTheVerticalAccelerationItsHeightLengthAndSpeedImply) {
  BumpWorld bump;
  bump.h = 0.10;  // the mine preset's bump_height_m and bump_length_m = 2a
  const VehicleConfig cfg = vehicle_preset("pickup");
  const DriveResult r = drive(bump.world(), cfg, 1);
  // The window from 4 m before the front axle meets the bump to 6 m after the rear axle left it.
  double t0 = -1, t1 = -1;
  for (double t = 0; t <= r.truth.t_end(); t += 0.01) {
    const double x = r.truth.pose(t).p_W.x();
    if (t0 < 0 && x + cfg.wheelbase_m - cfg.cg_to_rear_axle_m > bump.xc - bump.a - 4.0) t0 = t;
    if (t1 < 0 && x - cfg.cg_to_rear_axle_m > bump.xc + bump.a + 6.0) t1 = t;
  }
  ASSERT_GT(t0, 0);
  ASSERT_GT(t1, t0);
  double peak = 0.0;
  for (double t = t0; t < t1; t += 0.0025) peak = std::max(peak, std::abs(r.truth.state(t).a_W.z()));
  const double predicted = model_peak_heave_accel(cfg, bump, r.truth, t0, t1);
  EXPECT_GT(predicted, 1.0);  // a 10 cm bump at ~3 m/s is felt
  EXPECT_NEAR(peak, predicted, 0.2 * predicted) << "Bullet " << peak << " m/s², model " << predicted << " m/s²";
  // The body rides over on its wheels; its box never reaches below the floor.
  EXPECT_EQ(r.stats.body_contact_steps, 0u);
  const double half_l = 0.5 * cfg.body_length_m, half_w = 0.5 * cfg.body_width_m,
               bottom = cfg.cg_height_m - cfg.chassis_clearance_m;
  for (const BodyState& s : r.steps)
    for (int i = 0; i < 4; ++i) {
      const Vec3 c = s.p_W + s.q_W_B * Vec3(i & 1 ? half_l : -half_l, i & 2 ? half_w : -half_w, -bottom);
      ASSERT_GT(c.z() - bump.z(c.x()), 0.0) << "t=" << s.t;
    }
}

TEST(BulletDrive, StandstillAtStartHasZeroVelocityAndPlusGSpecificForceInTheBody) {
  const BumpWorld flat;
  for (const char* preset : {"pickup", "wheel_loader", "trolley"}) {
    const DriveResult r = drive(flat.world(), vehicle_preset(preset), 1);
    EXPECT_LT(r.stats.start_standstill_max_speed_mps, 1e-5) << preset;
    for (double t = 0.0; t < 1.9; t += 0.01) {
      const TrajectoryState st = r.truth.state(t);
      EXPECT_LT(st.v_W.norm(), 1e-5) << preset << " t=" << t;
      const Vec3 f_B = st.q_W_B.conjugate() * (st.a_W - gravity_W());
      EXPECT_NEAR(f_B.z(), kGravity, 1e-4) << preset;
      EXPECT_LT(f_B.head<2>().norm(), 1e-3) << preset;  // level body
    }
  }
}

TEST(BulletDrive, StandstillOnASlopeIsStillAndTheBodyTurnsNot) {
  // The full mine starts on a 1:10 decline. Bullet's tyres have no static friction, so a braked
  // body there used to creep (1.4 mm/s) and turn (−0.039 °/s) through the whole 15 s hold, and the
  // EKFs' static initialisation took that turn for gyro bias. The held start is exactly still.
  constexpr double kGrade = 0.1;
  const auto slope = [](double x, double) { return -kGrade * x; };
  World w;
  w.kind = "box";
  w.mesh = test::grid_floor(-10, 60, -6, 6, 1.0, slope);
  w.materials.push_back(Material{});
  w.route = test::filleted_route({{0, 0}, {50, 0}}, 5.0, 3.0, 5.0, slope, 0.5);
  for (const char* preset : {"pickup", "wheel_loader", "trolley"}) {
    const DriveResult r = drive(w, vehicle_preset(preset), 1);
    EXPECT_EQ(r.stats.start_standstill_max_speed_mps, 0.0) << preset;
    const TrajectoryState s0 = r.truth.state(0.0);
    for (double t = 0.0; t < 4.9; t += 0.01) {
      const TrajectoryState st = r.truth.state(t);
      EXPECT_LT(st.v_W.norm(), 1e-9) << preset << " t=" << t;
      EXPECT_LT(st.omega_B.norm(), 1e-9) << preset << " t=" << t;
      EXPECT_LT((st.p_W - s0.p_W).norm(), 1e-9) << preset << " t=" << t;
    }
    // Pitched down the slope by its grade, and moving off afterwards.
    const Vec3 x_B = s0.q_W_B * Vec3::UnitX();
    EXPECT_NEAR(x_B.z(), -kGrade / std::sqrt(1.0 + kGrade * kGrade), 0.02) << preset;
    EXPECT_GT(r.truth.state(8.0).v_W.norm(), 0.3) << preset;
  }
}

TEST(BulletDrive, SameSeedGivesBitIdenticalTruth) {
  const BumpWorld bump{0.05};
  const World w = bump.world();
  const VehicleConfig cfg = vehicle_preset("pickup");
  const DriveResult a = drive(w, cfg, 3), b = drive(w, cfg, 3);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    ASSERT_EQ(std::memcmp(a.steps[k].p_W.data(), b.steps[k].p_W.data(), sizeof(double) * 3), 0) << k;
    ASSERT_EQ(std::memcmp(a.steps[k].q_W_B.coeffs().data(), b.steps[k].q_W_B.coeffs().data(), sizeof(double) * 4), 0) << k;
  }
  const TrajectoryState sa = a.truth.state(20.0), sb = b.truth.state(20.0);
  EXPECT_EQ(std::memcmp(sa.a_W.data(), sb.a_W.data(), sizeof(double) * 3), 0);
}

// Lateral deviation bounds and speed statistics on a flat 100 × 60 m loop with 12 m corners.
struct LoopCase {
  const char* preset;
  double target_mps, max_lateral_m;
};

class BulletLoop : public ::testing::TestWithParam<LoopCase> {};

TEST_P(BulletLoop, StaysOnTheRouteAndDrivesTheProfile) {
  const LoopCase c = GetParam();
  const Route route = test::filleted_route({{0, 0}, {100, 0}, {100, 60}, {0, 60}, {0, 0}}, 12.0, c.target_mps, 3.0);
  const DriveResult r = drive(test::flat_world(route), vehicle_preset(c.preset), 1);
  EXPECT_LT(r.stats.lateral_max_m, c.max_lateral_m) << c.preset;
  EXPECT_LT(r.stats.lateral_rms_m, 0.4 * c.max_lateral_m) << c.preset;
  EXPECT_NEAR(r.distance_m, route.length_m(), 0.01 * route.length_m());
  const double wander = vehicle_preset(c.preset).driver.speed_variation_frac;  // the trolley's walker
  EXPECT_LT(r.stats.max_speed_mps, c.target_mps * (1.05 + 3.0 * wander));
  EXPECT_GT(r.stats.max_speed_mps, c.target_mps * 0.95);
  EXPECT_EQ(r.stats.body_contact_steps, 0u);
  // Truth fit vs the integrator's velocity differences (docs/VEHICLES.md states these bounds).
  EXPECT_LT(r.stats.velocity_fit_max_mps, 2e-3);
  EXPECT_LT(r.stats.accel_fit_rms_mps2, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Presets, BulletLoop,
                         ::testing::Values(LoopCase{"pickup", 6.0, 0.3}, LoopCase{"wheel_loader", 4.0, 0.3},
                                           LoopCase{"trolley", 1.0, 0.05}),
                         [](const auto& info) { return std::string(info.param.preset); });

}  // namespace
}  // namespace raydar
