// IMU configuration: presets, overrides, and errors that name the key and what is allowed.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

#include "sensors/imu.hpp"
#include "sensors/imu_config.hpp"
#include "sim/config.hpp"

namespace raydar {
namespace {


ImuConfig parse_imu(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  const Config cfg = Config::from_string(yaml, "scenario.yaml", overrides);
  ImuConfig c = parse_imu_config(cfg.root().section_with_preset("imu", "imu"));
  cfg.check_unused();  // every key of the section was read
  return c;
}

std::string error_of(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    parse_imu(yaml, overrides);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(ImuPresets, XsensPresetCarriesTheDatasheetNumbers) {
  const ImuConfig c = parse_imu("imu: {preset: xsens_mti30}");
  EXPECT_EQ(c.preset, "xsens_mti30");
  EXPECT_DOUBLE_EQ(c.rate_hz, 400.0);
  EXPECT_NEAR(c.gyro.noise_density, 0.03 * kDeg, 1e-7);   // 0.03 °/s/√Hz
  EXPECT_NEAR(c.accel.noise_density, 60e-6 * kGravity, 1e-7);  // 60 µg/√Hz
  EXPECT_NEAR(c.gyro.range, 450 * kDeg, 1e-3);
  EXPECT_EQ(c.ahrs.mode, AhrsMode::kEmulated);
  EXPECT_EQ(c.ahrs.heading_origin, HeadingOrigin::kStart);
  EXPECT_NEAR(c.ahrs.emulated.heading_drift_rps, 3.0 * kDeg / 3600.0, 1e-15);
  EXPECT_NEAR(c.ahrs.emulated.heading_arw_rad_rts, 1.8 * kDeg / 60.0, 1e-15);  // 1.8 °/√h
  EXPECT_NEAR(c.ahrs.emulated.tilt_sigma_rad, 0.2 * kDeg, 1e-15);
}

TEST(ImuPresets, IdealPresetHasNoErrorTerm) {
  const ImuConfig c = parse_imu("imu: {preset: ideal}");
  for (const ImuTriadErrors* t : {&c.gyro, &c.accel}) {
    EXPECT_EQ(t->noise_density, 0.0);
    EXPECT_EQ(t->random_walk, 0.0);
    EXPECT_EQ(t->bias_gm_sigma, 0.0);
    EXPECT_EQ(t->turn_on_bias_sigma, 0.0);
    EXPECT_EQ(t->turn_on_bias, Vec3::Zero());
    EXPECT_EQ(t->scale_factor_sigma_ppm, 0.0);
    EXPECT_EQ(t->misalignment_sigma_rad, 0.0);
    EXPECT_EQ(t->quantisation, 0.0);
    EXPECT_EQ(t->range, 0.0);
  }
  EXPECT_EQ(c.gyro_g_sensitivity_sigma_rps_per_mps2, 0.0);
  EXPECT_EQ(c.timing.latency_s, 0.0);
  EXPECT_EQ(c.ahrs.heading_origin, HeadingOrigin::kWorld);
}

TEST(ImuPresets, EveryPresetParsesAndDefinesTheSameKeys) {
  const auto names = preset_names("imu");
  const std::set<std::string> have(names.begin(), names.end());
  for (const char* n : {"xsens_mti30", "vectornav_vn100", "ideal", "consumer_mems"}) EXPECT_TRUE(have.count(n)) << n;
  // The key tree of each preset: a user may override any key on any preset.
  auto key_tree = [](std::string_view text) {
    std::set<std::string> keys;
    std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& n, const std::string& p) {
      for (auto it = n.begin(); it != n.end(); ++it) {
        const std::string k = p + it->first.as<std::string>();
        keys.insert(k);
        if (it->second.IsMap()) walk(it->second, k + ".");
      }
    };
    walk(YAML::Load(std::string(text)), "");
    return keys;
  };
  const auto ref = key_tree(*preset_text("imu", "xsens_mti30"));
  EXPECT_GT(ref.size(), 40u);
  for (const auto& n : names) {
    EXPECT_EQ(key_tree(*preset_text("imu", n)), ref) << n;
    const ImuConfig c = parse_imu("imu: {preset: " + n + "}");
    EXPECT_NO_THROW(ImuSimulator(c, Iso3::Identity(), 1)) << n;
  }
}

TEST(ImuPresets, OverridesReplacePresetValues) {
  const ImuConfig c = parse_imu("imu:\n  preset: xsens_mti30\n  ahrs: {mode: filter}\n",
                            {"imu.gyro.noise_density_rps_rthz=1e-3", "imu.accel.turn_on_bias_mps2=[0.1, 0.2, 0.3]",
                             "imu.ahrs.emulated.tilt_sigma_deg=1.5", "imu.rate_hz=200"});
  EXPECT_EQ(c.gyro.noise_density, 1e-3);
  EXPECT_EQ(c.accel.turn_on_bias, Vec3(0.1, 0.2, 0.3));
  EXPECT_NEAR(c.ahrs.emulated.tilt_sigma_rad, 1.5 * kDeg, 1e-15);
  EXPECT_EQ(c.rate_hz, 200.0);
  EXPECT_EQ(c.ahrs.mode, AhrsMode::kFilter);
  EXPECT_NEAR(c.accel.noise_density, 5.884e-4, 1e-12);  // untouched keys keep the preset's value
}

TEST(ImuConfigErrors, NameTheKeyAndWhatIsAllowed) {
  const std::string base = "imu: {preset: xsens_mti30}";
  std::string e = error_of(base, {"imu.gyro.noise_density_rps_rthz=-1"});
  EXPECT_NE(e.find("imu.gyro.noise_density_rps_rthz"), std::string::npos) << e;
  EXPECT_NE(e.find("must be in [0"), std::string::npos) << e;

  e = error_of(base, {"imu.ahrs.mode=kalman"});
  EXPECT_NE(e.find("imu.ahrs.mode"), std::string::npos) << e;
  EXPECT_NE(e.find("none, emulated, filter"), std::string::npos) << e;

  e = error_of(base, {"imu.gyro.noise_densty_rps_rthz=1e-3"});
  EXPECT_NE(e.find("noise_densty_rps_rthz"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;

  e = error_of(base, {"imu.rate_hz=fast"});
  EXPECT_NE(e.find("imu.rate_hz"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a number"), std::string::npos) << e;

  e = error_of(base, {"imu.accel.turn_on_bias_mps2=[0.1, 0.2]"});
  EXPECT_NE(e.find("imu.accel.turn_on_bias_mps2"), std::string::npos) << e;
  EXPECT_NE(e.find("3 numbers"), std::string::npos) << e;

  e = error_of(base, {"imu.rate_hz=0"});
  EXPECT_NE(e.find("imu.rate_hz"), std::string::npos) << e;

  e = error_of(base, {"imu.gyro.bias_gm_time_s=0"});
  EXPECT_NE(e.find("imu.gyro.bias_gm_time_s"), std::string::npos) << e;

  e = error_of(base, {"imu.ahrs.emulated.tilt_accel_gain=1.5"});
  EXPECT_NE(e.find("imu.ahrs.emulated.tilt_accel_gain"), std::string::npos) << e;

  e = error_of(base, {"imu.ahrs.filter.init_kp_per_s=500"});
  EXPECT_NE(e.find("imu.ahrs.filter.init_kp_per_s"), std::string::npos) << e;
  EXPECT_NE(e.find("too high for rate_hz"), std::string::npos) << e;

  e = error_of("imu: {preset: xsens_mti31}");
  EXPECT_NE(e.find("xsens_mti30"), std::string::npos) << e;  // lists the allowed presets
}

TEST(ImuConfigErrors, ValidateRejectsBadConfigsBuiltInCode) {
  ImuConfig c;
  c.gyro.noise_density = -1.0;
  EXPECT_THROW(validate(c), UsageError);
  c = ImuConfig{};
  c.rate_hz = std::nan("");
  EXPECT_THROW(validate(c), UsageError);
  c = ImuConfig{};
  c.ahrs.emulated.tilt_accel_gain = 2.0;
  EXPECT_THROW(ImuSimulator(c, Iso3::Identity(), 1), UsageError);
  c = ImuConfig{};
  EXPECT_NO_THROW(validate(c));
}

}  // namespace
}  // namespace raydar
