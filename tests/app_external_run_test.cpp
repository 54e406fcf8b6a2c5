// app/external_run: an external method's input holds no truth (checked by reading every file and
// every bag message written), its command runs bounded in its own process group, and each way it
// can fail gives a status and an error naming the method, its log and, for a bad TUM, the line.
#include <gtest/gtest.h>
#include <signal.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "app/external_run.hpp"
#include "app/files.hpp"
#include "app/interrupt.hpp"
#include "app/process.hpp"
#include "tests/support/process_state.hpp"
#include "sim/error.hpp"
#include "tests/support/common.hpp"

namespace fs = std::filesystem;
using namespace raydar;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("raydar_external_run_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using ::raydar::testing::has;

ExternalMethod method(const std::string& id, const std::string& command, ExternalMethod::Input input,
                      const fs::path& workdir, double timeout_s = 30.0) {
  ExternalMethod m;
  m.id = id;
  m.command = command;
  m.input = input;
  m.workdir = workdir;
  m.timeout_s = timeout_s;
  return m;
}

// A stream whose scans carry the truth side channel and whose t_meas differ from the stamps.
std::vector<MeasurementEvent> stream_with_truth() {
  std::vector<MeasurementEvent> ev;
  for (int i = 0; i < 40; ++i) {
    MeasurementEvent e;
    e.imu.t_meas = 0.01 * i;
    e.imu.stamp = e.imu.t_meas + 0.0013;
    e.imu.arrival = e.imu.t_meas + 0.002;
    e.imu.accel_mps2 = Vec3(0, 0, 9.80665);
    e.imu.has_orientation = true;
    ev.push_back(e);
    if (i % 10 == 9) {
      MeasurementEvent s;
      s.kind = MeasurementEvent::Kind::radar;
      s.scan.seq = std::uint32_t(i / 10);
      s.scan.t_meas = 0.01 * i;
      s.scan.stamp = s.scan.t_meas + 0.0071;
      s.scan.arrival = s.scan.t_meas + 0.0095;
      for (int k = 0; k < 5; ++k) {
        RadarPoint p;
        p.x = 5.0f + float(k);
        p.range = p.x;
        p.doppler = -1.0f;
        s.scan.points.push_back(p);
        RadarPointTruth t;
        t.range = p.x;
        t.doppler = -1.0f;
        t.vx = 0.5f;
        t.material = 3;
        t.object_id = std::uint32_t(k % 2);
        t.flags = std::uint8_t(k == 0 ? kPointGhost : k == 1 ? kPointClutter : k == 2 ? kPointDynamic : 0);
        s.scan.truth.push_back(t);
      }
      ev.push_back(s);
    }
  }
  return ev;
}

ExternalInputs write_inputs(const std::vector<ExternalMethod>& methods, const fs::path& out) {
  ExternalInputs in(methods, out, Calibration{});
  for (const auto& e : stream_with_truth()) in.add(e);
  in.finish();
  return in;
}

std::set<std::string> files_under(const fs::path& d) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(d))
    if (e.is_regular_file()) out.insert(e.path().lexically_relative(d).string());
  return out;
}

std::vector<std::vector<std::string>> csv_rows(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) row.push_back(c);
    rows.push_back(row);
  }
  return rows;
}

// The PLY header's lines up to end_header.
std::vector<std::string> ply_header(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line) && line != "end_header";) lines.push_back(line);
  return lines;
}

using raydar::testing::process_ended;

// Waits (up to 10 s) for the SIGKILLed process to be ended: delivery is asynchronous.
bool ends_soon(pid_t pid) {
  for (int i = 0; i < 1000 && !process_ended(pid); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return process_ended(pid);
}

pid_t read_pid(const fs::path& p) {
  std::ifstream in(p);
  pid_t pid = 0;
  in >> pid;
  return pid;
}

}  // namespace

TEST(ExternalRun, TheFilesInputHoldsNoTruthInAnyFileOrColumn) {
  const fs::path out = scratch("files");
  const ExternalInputs in = write_inputs({method("m", "true", ExternalMethod::Input::files, out)}, out);
  const fs::path d = in.folder(ExternalMethod::Input::files);
  EXPECT_EQ(files_under(d), (std::set<std::string>{"calibration.yaml", "imu.csv", "radar/scans.csv", "radar/000000.ply",
                                                   "radar/000001.ply", "radar/000002.ply", "radar/000003.ply"}));
  EXPECT_FALSE(fs::exists(out / "external" / "input_bag"));  // no method reads a bag
  // imu.csv and scans.csv: the documented columns, every t_meas the stamp (the true instant is truth).
  const auto imu = csv_rows(d / "imu.csv");
  ASSERT_EQ(imu.size(), 41u);
  EXPECT_EQ(imu[0][0] + "," + imu[0][1], "t_meas,stamp");
  EXPECT_EQ(imu[0].size(), 13u);
  for (std::size_t r = 1; r < imu.size(); ++r) EXPECT_EQ(imu[r][0], imu[r][1]) << "imu.csv row " << r;
  const auto scans = csv_rows(d / "radar" / "scans.csv");
  ASSERT_EQ(scans.size(), 5u);
  EXPECT_EQ(scans[0], (std::vector<std::string>{"seq", "t_meas", "stamp", "arrival", "points"}));
  for (std::size_t r = 1; r < scans.size(); ++r) EXPECT_EQ(scans[r][1], scans[r][2]) << "scans.csv row " << r;
  // Every PLY: exactly the nine point properties, and its t_meas comment the stamp's.
  for (const auto& f : files_under(d / "radar")) {
    if (fs::path(f).extension() != ".ply") continue;
    std::vector<std::string> props;
    std::string t_meas, stamp;
    for (const auto& line : ply_header(d / "radar" / f)) {
      if (line.rfind("property ", 0) == 0) props.push_back(line.substr(line.rfind(' ') + 1));
      if (line.rfind("comment t_meas ", 0) == 0) t_meas = line.substr(15);
      if (line.rfind("comment stamp ", 0) == 0) stamp = line.substr(14);
    }
    EXPECT_EQ(props, (std::vector<std::string>{"x", "y", "z", "doppler", "snr_db", "power", "range", "azimuth", "elevation"}))
        << f;
    EXPECT_FALSE(stamp.empty()) << f;
    EXPECT_EQ(t_meas, stamp) << f;
  }
  // calibration.yaml: the extrinsics and the time origin only (no scenario, so no seed to re-simulate from).
  const YAML::Node cal = YAML::LoadFile((d / "calibration.yaml").string());
  std::set<std::string> keys;
  for (auto it = cal.begin(); it != cal.end(); ++it) keys.insert(it->first.as<std::string>());
  EXPECT_EQ(keys, (std::set<std::string>{"frames", "T_B_radar", "T_B_imu", "time"}));
}

TEST(ExternalRun, TheBagInputHoldsNoTruthTopicOrField) {
  const fs::path out = scratch("bag");
  const ExternalInputs in = write_inputs({method("m", "true", ExternalMethod::Input::bag, out)}, out);
  const fs::path d = in.folder(ExternalMethod::Input::bag);
  EXPECT_EQ(files_under(d), (std::set<std::string>{"calibration.yaml", "dataset.bag"}));
  // Every message of the bag, every field of it, listed by python3-rosbag (an independent reader).
  const std::string script = R"(
import sys, rosbag
def fields(m, prefix):
    out = []
    for s in getattr(m, '__slots__', []):
        v = getattr(m, s)
        out.append(prefix + s)
        if hasattr(v, '__slots__'): out += fields(v, prefix + s + '.')
        elif isinstance(v, list) and v and hasattr(v[0], '__slots__'): out += fields(v[0], prefix + s + '[].')
    return out
seen = set()
for topic, msg, t in rosbag.Bag(sys.argv[1]).read_messages():
    for f in fields(msg, ''): seen.add(topic + ' ' + msg._type + ' ' + f)
    if msg._type == 'sensor_msgs/PointCloud2':
        for pf in msg.fields: seen.add(topic + ' point ' + pf.name)
print('\n'.join(sorted(seen)))
)";
  const auto r = process::capture({"/usr/bin/python3", "-c", script, (d / "dataset.bag").string()});
  ASSERT_EQ(r.exit_code, 0);
  std::set<std::string> topics, points;
  std::stringstream ss(r.out);
  for (std::string line; std::getline(ss, line);) {
    topics.insert(line.substr(0, line.find(' ')));
    if (line.find(" point ") != std::string::npos) points.insert(line.substr(line.rfind(' ') + 1));
    for (const char* word : {"truth", "Odometry", "twist", "material", "object_id", "flags", "ghost"})
      EXPECT_FALSE(has(line, word)) << line;
  }
  EXPECT_EQ(topics, (std::set<std::string>{"/imu/data", "/radar/points", "/tf_static"}));
  EXPECT_EQ(points, (std::set<std::string>{"x", "y", "z", "doppler", "snr_db", "power", "range", "azimuth", "elevation"}));
}

TEST(ExternalRun, ACommandGetsItsPlaceholdersAndItsEstimateIsRead) {
  const fs::path out = scratch("ok");
  const fs::path stage = out / "stage";
  const ExternalMethod m = method(
      "good",
      "sh -c 'test -f \"$1/imu.csv\" && test \"$3\" = 7 && printf \"# h\\n0 1 2 3 0 0 0 1\\n0.5 2 2 3 0 0 0 1\\n\" > \"$2\"' "
      "sh {dataset} {estimate} {seed}",
      ExternalMethod::Input::files, out);
  const ExternalInputs in = write_inputs({m}, stage);
  const auto results = run_external_methods({m}, in, stage, out / "OUT", 7);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].status, "ok") << results[0].error;
  ASSERT_EQ(results[0].estimates.size(), 2u);
  EXPECT_DOUBLE_EQ(results[0].estimates[1].t, 0.5);
  EXPECT_DOUBLE_EQ(results[0].estimates[1].p_W.x(), 2.0);
  EXPECT_TRUE(fs::exists(stage / "logs" / "good.log"));
  EXPECT_NO_THROW(throw_if_any_failed(results));
}

TEST(ExternalRun, EveryFailureGivesAStatusAndAnErrorNamingTheMethodAndItsLog) {
  const fs::path out = scratch("fail");
  const fs::path stage = out / "stage", shown = out / "OUT";
  using I = ExternalMethod::Input;
  const std::vector<ExternalMethod> ms = {
      method("exits3", "sh -c 'echo boom; exit 3'", I::files, out),
      method("silent", "true", I::files, out),
      method("badtum", "sh -c 'printf \"0 0 0 0 0 0 0 1\\n1 x 0 0 0 0 0 1\\n\" > \"$0\"' {estimate}", I::files, out),
      method("empty", "sh -c 'echo \"# nothing\" > \"$0\"' {estimate}", I::files, out),
      method("missing", "./no-such-program", I::files, out),
      method("slow", "sleep 60", I::files, out, 0.2),
  };
  const ExternalInputs in = write_inputs(ms, stage);
  const auto rs = run_external_methods(ms, in, stage, shown, 1);
  ASSERT_EQ(rs.size(), ms.size());
  const std::vector<std::string> status = {"failed", "no_estimate", "bad_estimate", "no_estimate", "not_started", "timed_out"};
  for (std::size_t i = 0; i < rs.size(); ++i) {
    EXPECT_EQ(rs[i].status, status[i]) << ms[i].id << ": " << rs[i].error;
    EXPECT_TRUE(rs[i].estimates.empty());
    EXPECT_TRUE(has(rs[i].error, "external method '" + ms[i].id + "'")) << rs[i].error;
    EXPECT_TRUE(has(rs[i].error, (shown / "logs" / (ms[i].id + ".log")).string())) << rs[i].error;
    EXPECT_FALSE(has(rs[i].error, stage.string())) << rs[i].error;  // the output's name, not the staging folder's
    EXPECT_TRUE(fs::exists(stage / "logs" / (ms[i].id + ".log"))) << ms[i].id;
  }
  EXPECT_TRUE(has(rs[0].error, "exit code 3"));
  EXPECT_EQ(read_file(stage / "logs" / "exits3.log"), "boom\n");
  EXPECT_TRUE(has(rs[1].error, (shown / "external" / "silent.tum").string() + " does not exist"));
  EXPECT_TRUE(has(rs[2].error, (shown / "external" / "badtum.tum").string() + ":2: column 2 is not a finite number"))
      << rs[2].error;
  EXPECT_TRUE(has(rs[3].error, "without poses"));
  EXPECT_TRUE(has(rs[4].error, "no-such-program"));
  EXPECT_TRUE(has(rs[5].error, "timed out after timeout_s = 0.2 s"));
  try {
    throw_if_any_failed(rs);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_TRUE(has(e.what(), "6 external methods gave no estimate"));
    for (const auto& m : ms) EXPECT_TRUE(has(e.what(), "'" + m.id + "'")) << e.what();
  }
}

TEST(ExternalRun, ATimeoutEndsEveryProcessTheCommandStarted) {
  const fs::path d = scratch("group");
  // The command leaves a background child behind its shell; both must end.
  const auto b = process::run_bounded({"sh", "-c", "sleep 60 & echo $! > child.pid; echo $$ > leader.pid; wait"}, d,
                                      d / "log", 0.5);
  EXPECT_TRUE(b.timed_out);
  const pid_t leader = read_pid(d / "leader.pid"), child = read_pid(d / "child.pid");
  ASSERT_GT(leader, 0);
  ASSERT_GT(child, 0);
  EXPECT_TRUE(process_ended(leader));  // reaped by run_bounded
  EXPECT_TRUE(ends_soon(child));
}

TEST(ExternalRun, AProcessLeftRunningByACommandThatExitedIsEnded) {
  const fs::path d = scratch("leftover");
  const auto b = process::run_bounded({"sh", "-c", "sleep 60 & echo $! > child.pid; exit 0"}, d, d / "log", 30);
  EXPECT_FALSE(b.timed_out);
  EXPECT_EQ(b.exit_code, 0);
  EXPECT_TRUE(ends_soon(read_pid(d / "child.pid")));
}

TEST(ExternalRun, SigintWhileACommandRunsEndsItsGroupAndThrowsInterrupted) {
  const fs::path d = scratch("sigint");
  bool interrupted = false;
  {
    const InterruptScope scope;
    std::thread ctrl_c([&] {
      for (int i = 0; i < 1000 && !fs::exists(d / "started"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      ::kill(::getpid(), SIGINT);
    });
    try {
      process::run_bounded({"sh", "-c", "echo $$ > leader.pid; touch started; exec sleep 60"}, d, d / "log", 60);
    } catch (const Interrupted& e) {
      interrupted = e.signal == SIGINT;
    }
    ctrl_c.join();
  }
  // The signal stays recorded after its scope (the CLI reads it for the exit code); a new outermost
  // scope starts without it, so the next test in this executable is not interrupted.
  { const InterruptScope clear; }
  EXPECT_TRUE(interrupted);
  EXPECT_TRUE(process_ended(read_pid(d / "leader.pid")));
}
