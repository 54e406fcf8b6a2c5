#include <gtest/gtest.h>

#include "sim/config.hpp"

using namespace raydar;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}
const char* kDoc =
    "name: test\n"
    "seed: 3\n"
    "world:\n"
    "  kind: mine\n"
    "  width_m: 6.5\n"
    "methods: [ekf, icp]\n";
}  // namespace

TEST(Config, TypedReadsWithDefaults) {
  Config c = Config::from_string(kDoc, "s.yaml");
  ConfigNode r = c.root();
  EXPECT_EQ(r.get<std::string>("name", ""), "test");
  EXPECT_EQ(r.get<std::uint64_t>("seed", 0), 3u);
  ConfigNode w = r.section("world");
  EXPECT_DOUBLE_EQ(w.get_in("width_m", 6.0, 1.0, 50.0), 6.5);
  EXPECT_DOUBLE_EQ(w.get_in("height_m", 5.0, 1.0, 50.0), 5.0);
  EXPECT_EQ(w.get<std::string>("kind", ""), "mine");
  EXPECT_EQ(r.get<std::vector<std::string>>("methods", {}).size(), 2u);
  EXPECT_NO_THROW(c.check_unused());
}

TEST(Config, WrongTypeNamesFileLineAndKey) {
  Config c = Config::from_string("world:\n  width_m: wide\n", "s.yaml");
  const std::string e = error_of([&] { c.root().section("world").get<double>("width_m", 1.0); });
  EXPECT_NE(e.find("s.yaml:2: world.width_m: expected a number, got 'wide'"), std::string::npos) << e;
}

TEST(Config, OutOfRangeNamesTheAllowedRange) {
  Config c = Config::from_string("world:\n  width_m: -1\n", "s.yaml");
  const std::string e = error_of([&] { c.root().section("world").get_in("width_m", 6.0, 1.0, 50.0); });
  EXPECT_NE(e.find("s.yaml:2: world.width_m: must be in [1, 50], got -1"), std::string::npos) << e;
}

TEST(Config, UnknownKeysAreReportedWithTheirLines) {
  Config c = Config::from_string(kDoc, "s.yaml");
  c.root().get<std::string>("name", "");
  c.root().get<std::uint64_t>("seed", 0);
  c.root().get<std::vector<std::string>>("methods", {});
  c.root().section("world").get<std::string>("kind", "");
  const std::string e = error_of([&] { c.check_unused(); });
  EXPECT_NE(e.find("s.yaml:5: unknown key 'world.width_m'"), std::string::npos) << e;
}

TEST(Config, SetOverridesAnyKeyAndIsNamedInErrors) {
  Config c = Config::from_string(kDoc, "s.yaml", {"world.width_m=8", "radar.doppler_sigma_mps=oops"});
  EXPECT_DOUBLE_EQ(c.root().section("world").get<double>("width_m", 0), 8.0);
  const std::string e = error_of([&] { c.root().section("radar").get<double>("doppler_sigma_mps", 0); });
  EXPECT_NE(e.find("--set radar.doppler_sigma_mps=oops: radar.doppler_sigma_mps: expected a number"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { c.set("novalue"); }).find("expected key.path=value"), std::string::npos);
  EXPECT_NE(error_of([&] { c.set("name.x=1"); }).find("'name' is not a section"), std::string::npos);
}

TEST(Config, SetParsesYamlValuesSuchAsLists) {
  Config c = Config::from_string(kDoc, "s.yaml", {"methods=[imu_doppler]"});
  const auto m = c.root().get<std::vector<std::string>>("methods", {});
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0], "imu_doppler");
}

TEST(Config, YamlListGivesEachElementAsTextThatSetReadsBack) {
  Config c = Config::from_string("v: [0.1, fast, [icp, ndt], {a: 1}, \"[ekf]\", ~]\nw: 0.1\n", "s.yaml");
  const auto v = c.root().get_yaml_list("v");
  EXPECT_EQ(v, (std::vector<std::string>{"0.1", "fast", "[icp, ndt]", "{a: 1}", "[ekf]", "~"}));
  EXPECT_TRUE(c.root().get_yaml_list("absent").empty());
  EXPECT_NE(error_of([&] { c.root().get_yaml_list("w"); }).find("s.yaml:2: w: expected a list of values"),
            std::string::npos);
  // A list or map element, passed on as an override, is the same value again.
  Config d = Config::from_string("x: 0\n", "t.yaml", {"x=" + v[2], "y=" + v[3]});
  EXPECT_EQ(d.root().get<std::vector<std::string>>("x", {}), (std::vector<std::string>{"icp", "ndt"}));
  EXPECT_EQ(d.root().section("y").get<int>("a", 0), 1);
}

TEST(Config, EnumListsAllowedValues) {
  Config c = Config::from_string("world: {kind: moon}\n", "s.yaml");
  const std::string e = error_of([&] { c.root().section("world").get_enum("kind", "mine", {"mine", "forest", "carpark"}); });
  EXPECT_NE(e.find("'moon' is not allowed (allowed: mine, forest, carpark)"), std::string::npos) << e;
}

TEST(Config, UnknownPresetListsTheKnownOnes) {
  Config c = Config::from_string("radar: {preset: nosuch}\n", "s.yaml");
  const std::string e = error_of([&] { c.root().section_with_preset("radar", "radar"); });
  EXPECT_NE(e.find("s.yaml:1: radar.preset: unknown radar preset 'nosuch'"), std::string::npos) << e;
}

TEST(Config, SyntaxErrorNamesTheLine) {
  const std::string e = error_of([&] { Config::from_string("a: 1\nb: [1, 2\n", "s.yaml"); });
  EXPECT_NE(e.find("s.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

TEST(Config, KeysThatAreNotPlainNamesAreRejectedWithTheirLine) {
  // Found by libFuzzer: a tagged empty key used to escape as yaml-cpp's "bad conversion" with no file.
  EXPECT_NE(error_of([] { Config::from_string("name: t\nodometry: {!!mapekf: {a: 1}}\n", "s.yaml"); })
                .find("s.yaml:2: odometry: a key must be a plain name"),
            std::string::npos);
  EXPECT_NE(error_of([] { Config::from_string("world:\n  [a, b]: 1\n", "s.yaml"); }).find("s.yaml:2: world: a key"),
            std::string::npos);
  EXPECT_NE(error_of([] { Config::from_string("? {x: 1}\n: 2\n", "s.yaml"); }).find("<top level>: a key"), std::string::npos);
  EXPECT_NO_THROW(Config::from_string("\"name\": t\n'seed': 3\n", "s.yaml"));  // quoted keys are plain names
}

TEST(Config, AKeyWrittenTwiceIsAnErrorNotTheFirstValue) {
  const std::string e = error_of([] { Config::from_string("name: a\nworld:\n  kind: mine\n  kind: box\n", "s.yaml"); });
  EXPECT_NE(e.find("s.yaml:4: world.kind: key written twice"), std::string::npos) << e;
}

TEST(Config, SetValuesAreCheckedLikeTheFile) {
  Config c = Config::from_string("name: a\n", "s.yaml");
  const std::string e = error_of([&] { c.set("world={!!x: 1}"); });
  EXPECT_NE(e.find("--set world={!!x: 1}"), std::string::npos) << e;
  EXPECT_NE(e.find("a key must be a plain name"), std::string::npos) << e;
}

TEST(Config, AliasBombsAndDeepNestingFailWithTheFileNamed) {
  // Nine levels of nine-fold aliases: 9^9 nodes if expanded.
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    const std::string p = "*a" + std::to_string(i - 1);
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + p;
    for (int j = 1; j < 9; ++j) bomb += ", " + p;
    bomb += "]\n";
  }
  EXPECT_NE(error_of([&] { Config::from_string(bomb, "bomb.yaml"); }).find("bomb.yaml: more than a million YAML nodes"),
            std::string::npos);
  std::string deep = "a: ";
  for (int i = 0; i < 80; ++i) deep += "[";
  for (int i = 0; i < 80; ++i) deep += "]";
  EXPECT_NE(error_of([&] { Config::from_string(deep + "\n", "deep.yaml"); }).find("nested deeper than 64 levels"),
            std::string::npos);
}

// Issue #18 item 13: seeds written as 1e300 or 2^64 ran as seed 0. A seed is read as a
// std::uint64_t: anything but a whole number from 0 to 2^64 - 1 is an error naming file, line and key.
TEST(Config, SeedsOutsideUint64AreErrorsNotZero) {
  for (const std::string bad : {"1e300", "18446744073709551616", "1e19", "-1", "3.5", "1.0e3", ".inf", "nan"}) {
    Config c = Config::from_string("name: t\nseed: " + bad + "\n", "s.yaml");
    const std::string e = error_of([&] { c.root().get<std::uint64_t>("seed", 1); });
    EXPECT_EQ(e, "s.yaml:2: seed: expected a non-negative integer, got '" + bad + "'") << bad;
  }
  Config c = Config::from_string("seed: 18446744073709551615\nother: 0\n", "s.yaml");
  EXPECT_EQ(c.root().get<std::uint64_t>("seed", 1), 18446744073709551615u);
  EXPECT_EQ(c.root().get<std::uint64_t>("other", 1), 0u);
}

TEST(Config, AScenarioPathThatIsNotARegularFileIsRefusedByType) {
  // A FIFO used to block the loader forever; a directory read as an empty scenario.
  const std::string dir = ::testing::TempDir();
  EXPECT_NE(error_of([&] { Config::load_file(dir); }).find(": cannot read scenario file: is a directory, not a file"),
            std::string::npos);
  EXPECT_NE(error_of([] { Config::load_file("/nonexistent/s.yaml"); }).find("/nonexistent/s.yaml: cannot read scenario file: does not exist"),
            std::string::npos);
}
