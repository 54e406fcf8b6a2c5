// app/external_method: a scenario's external method entries parsed and checked, the command split
// by its quoting rule and its placeholders substituted as single arguments.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "app/external_method.hpp"
#include "app/process.hpp"
#include "app/scenario.hpp"
#include "sim/error.hpp"
#include "tests/support/common.hpp"

namespace fs = std::filesystem;
using namespace raydar;

namespace {

using ::raydar::testing::kSrc;

// tests/data/tiny.yaml with `methods:` replaced by `methods_yaml`, in a fresh folder.
fs::path tiny_with_methods(const std::string& name, const std::string& methods_yaml) {
  const fs::path d = fs::temp_directory_path() / ("raydar_external_method_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  std::ifstream in(kSrc / "tests" / "data" / "tiny.yaml");
  std::ofstream out(d / "s.yaml");
  for (std::string line; std::getline(in, line);) out << (line.rfind("methods:", 0) == 0 ? methods_yaml : line) << "\n";
  return d / "s.yaml";
}

std::string load_error(const std::string& name, const std::string& methods_yaml) {
  try {
    load_scenario(tiny_with_methods(name, methods_yaml).string(), {});
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

using ::raydar::testing::has;

ExternalMethod method(const std::string& command, bool shell = false) {
  ExternalMethod m;
  m.id = "m";
  m.command = command;
  m.shell = shell;
  return m;
}

}  // namespace

TEST(ExternalMethod, CommandWordsFollowTheQuotingRuleWithoutExpansion) {
  EXPECT_EQ(split_command("  a  b\tc ", "x"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(split_command("'a b' \"c d\" e\\ f", "x"), (std::vector<std::string>{"a b", "c d", "e f"}));
  EXPECT_EQ(split_command("'it\"s' \"say \\\"hi\\\" \\\\ \\n\"", "x"), (std::vector<std::string>{"it\"s", "say \"hi\" \\ \\n"}));
  EXPECT_EQ(split_command("$HOME *.py ~ `ls` a;b", "x"), (std::vector<std::string>{"$HOME", "*.py", "~", "`ls`", "a;b"}));
  EXPECT_EQ(split_command("pre'mid dle'post ''", "x"), (std::vector<std::string>{"premid dlepost", ""}));
}

TEST(ExternalMethod, UnbalancedQuotesAndATrailingBackslashAreUsageErrors) {
  for (const char* bad : {"a 'b", "a \"b", "a b\\"}) {
    try {
      split_command(bad, "method 'm' command");
      FAIL() << bad;
    } catch (const UsageError& e) {
      EXPECT_TRUE(has(e.what(), "method 'm' command")) << e.what();
    }
  }
  EXPECT_THROW(split_command("   ", "x"), UsageError);
}

TEST(ExternalMethod, PlaceholdersBecomePartsOfOneArgumentEachNeverSplit) {
  const std::map<std::string, std::string> v = {{"dataset", "/tmp/a b/c d"}, {"estimate", "/o ut/e.tum"}, {"seed", "7"}};
  EXPECT_EQ(command_argv(method("run --data {dataset} --out={estimate} {{literal}} s{seed}"), v),
            (std::vector<std::string>{"run", "--data", "/tmp/a b/c d", "--out=/o ut/e.tum", "{literal}", "s7"}));
  // A value holding quotes or shell syntax is passed as written.
  EXPECT_EQ(command_argv(method("p {dataset}"), {{"dataset", "x'; rm -rf \"$HOME\""}}),
            (std::vector<std::string>{"p", "x'; rm -rf \"$HOME\""}));
}

TEST(ExternalMethod, WithShellEveryValueIsQuotedSoTheShellSeesOneWord) {
  const std::string hostile = "a b'c$(touch X)";
  const auto argv = command_argv(method("printf '%s|' {dataset} && echo", true), {{"dataset", hostile}});
  ASSERT_EQ(argv.size(), 3u);
  EXPECT_EQ(argv[0], "/bin/sh");
  EXPECT_EQ(argv[1], "-c");
  const auto r = process::capture(argv);
  EXPECT_EQ(r.out, hostile + "|\n");
}

TEST(ExternalMethod, AnUnknownPlaceholderOrALoneBraceNamesTheAllowedOnes) {
  try {
    substitute("x {datset}", {{"dataset", "d"}, {"estimate", "e"}}, "method 'm' command");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_TRUE(has(e.what(), "unknown placeholder '{datset}'")) << e.what();
    EXPECT_TRUE(has(e.what(), "{dataset}, {estimate}")) << e.what();
  }
  EXPECT_THROW(substitute("x }", {}, "c"), UsageError);
  EXPECT_THROW(substitute("x {unterminated", {}, "c"), UsageError);
}

TEST(ExternalMethod, AScenarioListsBuiltInsAndExternalsInItsOrder) {
  const fs::path s = tiny_with_methods(
      "ok", "methods: [ekf, {id: mine-1, command: \"./m.py {dataset} {estimate}\", input: bag, timeout_s: 5, workdir: tools}, imu_doppler]");
  const Scenario sc = load_scenario(s.string(), {});
  EXPECT_EQ(sc.methods, (std::vector<std::string>{"ekf", "imu_doppler"}));
  ASSERT_EQ(sc.external.size(), 1u);
  const ExternalMethod& m = sc.external[0];
  EXPECT_EQ(m.id, "mine-1");
  EXPECT_EQ(m.input, ExternalMethod::Input::bag);
  EXPECT_DOUBLE_EQ(m.timeout_s, 5.0);
  EXPECT_FALSE(m.shell);
  EXPECT_EQ(m.workdir, fs::absolute(s.parent_path() / "tools").lexically_normal());
  // Defaults: files, an hour, the scenario's folder.
  const Scenario d = load_scenario(tiny_with_methods("defaults", "methods: [{id: x, command: run}]").string(), {});
  EXPECT_EQ(d.external.at(0).input, ExternalMethod::Input::files);
  EXPECT_DOUBLE_EQ(d.external.at(0).timeout_s, 3600.0);
  EXPECT_EQ(d.external.at(0).workdir, fs::absolute(fs::temp_directory_path() / "raydar_external_method_defaults"));
}

TEST(ExternalMethod, BadEntriesAreUsageErrorsNamingTheKey) {
  struct Case {
    const char* methods;
    const char* expect;
  };
  const Case cases[] = {
      {"methods: [{id: 'a/b', command: x}]", "methods[0].id: 'a/b' is not a safe name"},
      {"methods: [{id: '-a', command: x}]", "is not a safe name"},
      {"methods: [{id: ekf, command: x}]", "methods[0].id: 'ekf' is a built-in method id"},
      {"methods: [{id: a, command: x}, {id: a, command: y}]", "method 'a' listed twice"},
      {"methods: [ekf, ekf]", "method 'ekf' listed twice"},
      {"methods: [ekff]", "unknown odometry method 'ekff'"},
      {"methods: [{id: a}]", "methods[0].command"},
      {"methods: [{command: x}]", "methods[0].id"},
      {"methods: [{id: a, command: '  '}]", "methods[0].command: empty command"},
      {"methods: [{id: a, command: x, input: csv}]", "methods[0].input"},
      {"methods: [{id: a, command: x, timeout_s: 0}]", "methods[0].timeout_s"},
      {"methods: [{id: a, command: x, shell: maybe}]", "methods[0].shell"},
      {"methods: [{id: a, command: \"x {data}\"}]", "methods[0].command: method 'a' command: unknown placeholder '{data}'"},
      {"methods: [{id: a, command: \"x {bag}\"}]", "unknown placeholder '{bag}'"},  // input: files has no bag
      {"methods: [{id: a, command: \"x 'y\"}]", "methods[0].command: method 'a' command: unbalanced '"},
      {"methods: [{id: a, command: x, tmeout_s: 3}]", "unknown key 'methods[0].tmeout_s'"},
      {"methods: [[a]]", "methods[0]: expected a name or a section"},
  };
  for (const Case& c : cases) {
    const std::string e = load_error("bad", c.methods);
    EXPECT_TRUE(has(e, c.expect)) << c.methods << "\n  gave: " << e;
  }
}

TEST(ExternalMethod, SelectingKeepsNamedBuiltInsAndExternalsAndRefusesOthers) {
  MethodSelection all;
  all.builtin = {"ekf"};
  all.external = {method("x")};
  const MethodSelection s = select_methods(all, {"m", "icp"});
  EXPECT_EQ(s.builtin, (std::vector<std::string>{"icp"}));
  ASSERT_EQ(s.external.size(), 1u);
  EXPECT_EQ(s.external[0].id, "m");
  EXPECT_THROW(select_methods(all, {"nope"}), UsageError);
}

TEST(ExternalMethod, TheOverrideYamlReadsBackAsTheSameEntry) {
  ExternalMethod m = method("python3 \"a b.py\" --out {estimate} 'q'");
  m.id = "py";
  m.input = ExternalMethod::Input::bag;
  m.timeout_s = 12.5;
  m.workdir = "/abs/dir with space";
  const fs::path s = tiny_with_methods("yaml", "methods: [" + external_method_yaml(m) + "]");
  const Scenario sc = load_scenario(s.string(), {});
  ASSERT_EQ(sc.external.size(), 1u);
  EXPECT_EQ(sc.external[0].command, m.command);
  EXPECT_EQ(sc.external[0].input, m.input);
  EXPECT_DOUBLE_EQ(sc.external[0].timeout_s, m.timeout_s);
  EXPECT_EQ(sc.external[0].workdir, m.workdir);
}
