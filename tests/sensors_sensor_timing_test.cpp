// The one sensor-timing model of radar and IMU: the parser (keys, defaults, limits, errors that
// name the key and what is allowed) and the stamp/arrival it gives.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sensors/imu_config.hpp"
#include "sensors/radar_config.hpp"
#include "sensors/sensor_timing.hpp"
#include "sim/config.hpp"
#include "sim/error.hpp"
#include "sim/rng.hpp"

namespace raydar {
namespace {

SensorTiming parse_timing(const std::string& yaml, const SensorTiming& defaults = {}) {
  const Config cfg = Config::from_string(yaml, "timing.yaml");
  const SensorTiming t = parse_sensor_timing(cfg.root().section("radar"), defaults);
  cfg.check_unused();  // the parser reads exactly its three keys
  return t;
}

// The message of the UsageError f throws ("" if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

std::string parse_error(const std::string& yaml) {
  return error_of([&] { parse_timing(yaml); });
}

std::string validate_error(const SensorTiming& t, const char* sensor) {
  return error_of([&] { validate(t, sensor); });
}

TEST(SensorTimingParse, AbsentKeysKeepTheDefaults) {
  const SensorTiming d{.stamp_offset_s = -0.25, .stamp_jitter_sigma_s = 0.5, .latency_s = 2.0};
  const SensorTiming t = parse_timing("radar: {}\n", d);
  EXPECT_EQ(t.stamp_offset_s, -0.25);
  EXPECT_EQ(t.stamp_jitter_sigma_s, 0.5);
  EXPECT_EQ(t.latency_s, 2.0);
}

TEST(SensorTimingParse, ReadsTheThreeKeys) {
  const SensorTiming t = parse_timing("radar:\n  stamp_offset_s: -0.017\n  stamp_jitter_sigma_s: 0.002\n  latency_s: 0.123\n");
  EXPECT_EQ(t.stamp_offset_s, -0.017);
  EXPECT_EQ(t.stamp_jitter_sigma_s, 0.002);
  EXPECT_EQ(t.latency_s, 0.123);
}

TEST(SensorTimingParse, LimitsAreInclusive) {
  const SensorTiming t = parse_timing("radar:\n  stamp_offset_s: -10\n  stamp_jitter_sigma_s: 1\n  latency_s: 10\n");
  EXPECT_EQ(t.stamp_offset_s, -kMaxStampOffsetS);
  EXPECT_EQ(t.stamp_jitter_sigma_s, kMaxStampJitterSigmaS);
  EXPECT_EQ(t.latency_s, kMaxLatencyS);
  EXPECT_EQ(parse_timing("radar: {stamp_offset_s: 10}\n").stamp_offset_s, 10.0);
}

TEST(SensorTimingParse, ErrorNamesFileLineKeyAndTheAllowedInterval) {
  const std::string e = parse_error("radar:\n  latency_s: 10.5\n");
  EXPECT_NE(e.find("timing.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("radar.latency_s"), std::string::npos) << e;
  EXPECT_NE(e.find("must be in [0, 10]"), std::string::npos) << e;
  EXPECT_NE(e.find("got 10.5"), std::string::npos) << e;

  const std::string o = parse_error("radar:\n  stamp_offset_s: -11\n");
  EXPECT_NE(o.find("radar.stamp_offset_s"), std::string::npos) << o;
  EXPECT_NE(o.find("[-10, 10]"), std::string::npos) << o;

  const std::string j = parse_error("radar:\n  stamp_jitter_sigma_s: -0.001\n");
  EXPECT_NE(j.find("radar.stamp_jitter_sigma_s"), std::string::npos) << j;
  EXPECT_NE(j.find("[0, 1]"), std::string::npos) << j;

  EXPECT_NE(parse_error("radar: {latency_s: fast}\n").find("radar.latency_s"), std::string::npos);
}

TEST(SensorTimingParse, NanIsRefusedAtItsKey) {
  const std::string e = parse_error("radar:\n  stamp_offset_s: .nan\n");
  EXPECT_NE(e.find("timing.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("radar.stamp_offset_s"), std::string::npos) << e;
}

TEST(SensorTimingParse, RadarAndImuSectionsUseTheSameLimits) {
  const Config radar = Config::from_string("radar:\n  latency_s: 11\n", "s.yaml");
  const Config imu = Config::from_string("imu:\n  latency_s: 11\n", "s.yaml");
  const std::string r = error_of([&] { parse_radar_config(radar.root().section_with_preset("radar", "radar")); });
  const std::string i = error_of([&] { parse_imu_config(imu.root().section_with_preset("imu", "imu")); });
  EXPECT_NE(r.find("radar.latency_s: must be in [0, 10]"), std::string::npos) << r;
  EXPECT_NE(i.find("imu.latency_s: must be in [0, 10]"), std::string::npos) << i;
}

TEST(SensorTimingParse, ShippedPresetsKeepTheirValues) {
  const SensorTiming h = radar_preset("hugin_a3").timing;
  EXPECT_EQ(h.latency_s, 0.1);
  EXPECT_EQ(h.stamp_offset_s, 0.0);
  EXPECT_EQ(h.stamp_jitter_sigma_s, 0.001);
  const SensorTiming e = radar_preset("oculii_eagle").timing;
  EXPECT_EQ(e.latency_s, 0.05);
  EXPECT_EQ(e.stamp_jitter_sigma_s, 0.001);
  const Config cfg = Config::from_string("imu: {preset: consumer_mems}\n", "s.yaml");
  const SensorTiming m = parse_imu_config(cfg.root().section_with_preset("imu", "imu")).timing;
  EXPECT_EQ(m.stamp_offset_s, 0.0);
  EXPECT_EQ(m.stamp_jitter_sigma_s, 0.0005);
  EXPECT_EQ(m.latency_s, 0.005);
}

TEST(SensorTimingValidate, CodeBuiltTimingOutsideTheLimitsNamesSensorAndKey) {
  EXPECT_EQ(validate_error(SensorTiming{}, "imu"), "");
  const std::string e = validate_error(SensorTiming{.latency_s = 100.0}, "imu");
  EXPECT_EQ(e.rfind("imu config: latency_s must be in [0, 10] s", 0), 0u) << e;
  const std::string j = validate_error(SensorTiming{.stamp_jitter_sigma_s = NAN}, "radar");
  EXPECT_NE(j.find("radar config: stamp_jitter_sigma_s"), std::string::npos) << j;
  const std::string o = validate_error(SensorTiming{.stamp_offset_s = INFINITY}, "radar");
  EXPECT_NE(o.find("stamp_offset_s"), std::string::npos) << o;

  RadarConfig r;
  r.timing.stamp_offset_s = -10.5;
  EXPECT_THROW(r.validate(), UsageError);
  ImuConfig i;
  i.timing.stamp_jitter_sigma_s = -1e-3;
  EXPECT_THROW(validate(i), UsageError);
}

TEST(SensorTimes, StampAndArrivalAreTmeasPlusOffsetAndPlusLatencyWithoutADraw) {
  const SensorTiming t{.stamp_offset_s = -0.017, .stamp_jitter_sigma_s = 0.0, .latency_s = 0.123};
  Rng rng(7);
  Rng untouched = rng;
  const SensorTimes s = stamp_times(t, 1.25, rng);
  EXPECT_EQ(s.stamp, 1.25 + -0.017);
  EXPECT_EQ(s.arrival, 1.25 + 0.123);
  EXPECT_EQ(rng.next_u64(), untouched.next_u64());  // no jitter, no draw
}

TEST(SensorTimes, JitterIsOneScaledNormalDrawFromTheGivenStream) {
  const SensorTiming t{.stamp_offset_s = 0.01, .stamp_jitter_sigma_s = 0.002, .latency_s = 0.05};
  Rng rng(11);
  Rng expected = rng;
  for (int k = 0; k < 5; ++k) {
    const double t_meas = 0.5 + k / 16.0;
    const SensorTimes s = stamp_times(t, t_meas, rng);
    EXPECT_EQ(s.stamp, t_meas + 0.01 + 0.002 * expected.normal());  // the jitter is added last
    EXPECT_EQ(s.arrival, t_meas + 0.05);                           // arrival carries no jitter
  }
  EXPECT_EQ(rng.next_u64(), expected.next_u64());  // exactly one normal per call
}

TEST(SensorTimes, JitterHasTheConfiguredSigma) {
  const SensorTiming t{.stamp_offset_s = 0.0, .stamp_jitter_sigma_s = 0.003, .latency_s = 0.0};
  Rng rng(5);
  double s = 0.0, s2 = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double e = stamp_times(t, 2.0, rng).stamp - 2.0;
    s += e;
    s2 += e * e;
  }
  const double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(sd, 0.003, 0.003 * 0.03);
  EXPECT_NEAR(mean, 0.0, 4 * 0.003 / std::sqrt(n));
}

}  // namespace
}  // namespace raydar
