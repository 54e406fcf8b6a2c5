// app/files: an output folder or file appears whole or not at all; --force replaces only what
// raydar wrote; a target that is not a regular file is refused, never replaced; the temporaries a
// killed raydar left are removed at the next start, those of a running one never.
#include "app/files.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "app/cli/verbs.hpp"
#include "sim/error.hpp"
#include "tests/support/cli_run.hpp"

namespace raydar {
namespace {

namespace fs = std::filesystem;

// A fresh empty folder under the test temp dir.
fs::path fresh(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("files_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void touch(const fs::path& p, const std::string& text = "x") { std::ofstream(p) << text; }

// The hidden temporaries StagingDir and write_file_atomic make: ".NAME.tmp-PID@HOST", ".NAME.old-PID@HOST".
std::size_t hidden_entries(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().front() == '.';
  return n;
}

// Runs the body with the current folder set to `dir`, restoring it afterwards.
template <class F>
void in_folder(const fs::path& dir, F body) {
  const fs::path before = fs::current_path();
  fs::current_path(dir);
  try {
    body();
  } catch (...) {
    fs::current_path(before);
    throw;
  }
  fs::current_path(before);
}

using ::raydar::testing::raydar_cli;

TEST(StagingDir, CommitRenamesTheTemporarySiblingIntoPlace) {
  const fs::path root = fresh("commit"), out = root / "out";
  {
    StagingDir s(out, false);
    EXPECT_EQ(s.path().parent_path(), root);
    EXPECT_FALSE(fs::exists(out)) << "OUT appears only on commit";
    touch(s.path() / "metrics.json", "{}");
    s.commit();
  }
  EXPECT_TRUE(fs::is_regular_file(out / "metrics.json"));
  EXPECT_EQ(hidden_entries(root), 0u);
}

TEST(StagingDir, WithoutCommitNothingIsLeft) {
  const fs::path root = fresh("rollback"), out = root / "out";
  try {
    StagingDir s(out, false);
    touch(s.path() / "half.csv");
    throw DataError("interrupted");
  } catch (const DataError&) {
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(hidden_entries(root), 0u);
}

TEST(StagingDir, AnExistingOutputNeedsForceAndIsThenReplacedWhole) {
  const fs::path root = fresh("replace"), out = root / "out";
  fs::create_directories(out);
  touch(out / "metrics.json", "old");
  touch(out / "stale.png");
  EXPECT_THROW(StagingDir(out, false), UsageError);
  {
    StagingDir s(out, true);
    touch(s.path() / "metrics.json", "new");
    s.commit();
  }
  EXPECT_EQ(read_file(out / "metrics.json"), "new");
  EXPECT_FALSE(fs::exists(out / "stale.png"));
  EXPECT_EQ(hidden_entries(root), 0u);
}

TEST(StagingDir, TrailingSlashNamesTheFolderItself) {
  const fs::path root = fresh("slash");
  {
    StagingDir s(root.string() + "/out/", false);
    EXPECT_EQ(s.path().parent_path(), root);
    s.commit();
  }
  EXPECT_TRUE(fs::is_directory(root / "out"));
}

TEST(StagingDir, ForceNeverReplacesTheCurrentFolderOrOneAboveIt) {
  const fs::path root = fresh("cwd"), inner = root / "a" / "b";
  fs::create_directories(inner);
  touch(inner / "metrics.json");  // even a raydar output is not replaced while we stand in it
  in_folder(inner, [&] {
    EXPECT_THROW(StagingDir(".", true), UsageError);
    EXPECT_THROW(StagingDir("..", true), UsageError);
    EXPECT_THROW(StagingDir(root, true), UsageError);
  });
  EXPECT_TRUE(fs::exists(inner / "metrics.json"));
  EXPECT_EQ(hidden_entries(root), 0u);
  EXPECT_EQ(hidden_entries(root / "a"), 0u);
}

TEST(StagingDir, ForceNeverReplacesAFileOrAFolderWithForeignContent) {
  const fs::path root = fresh("foreign");
  touch(root / "notes.txt");
  fs::create_directories(root / "photos");
  touch(root / "photos" / "cat.jpg");
  EXPECT_THROW(StagingDir(root / "notes.txt", true), UsageError);
  EXPECT_THROW(StagingDir(root / "photos", true), UsageError);
  EXPECT_TRUE(fs::is_regular_file(root / "notes.txt"));
  EXPECT_TRUE(fs::is_regular_file(root / "photos" / "cat.jpg"));
  fs::create_directories(root / "empty");
  EXPECT_NO_THROW(StagingDir(root / "empty", true));
}

TEST(WorldVerb, DotWithForceDeletesNothingAndNamesOut) {
  const fs::path root = fresh("world_dot");
  touch(root / "keep.txt");
  std::ofstream(root / "s.yaml") << "name: dot\nseed: 1\nworld: { kind: box, length_m: 12 }\n";
  in_folder(root, [&] {
    EXPECT_EQ(raydar_cli({"world", "s.yaml", "-o", ".", "--force", "--no-preview"}).rc, 2);
    EXPECT_EQ(raydar_cli({"drive", "s.yaml", "-o", ".", "--force", "--no-plot"}).rc, 2);
  });
  EXPECT_TRUE(fs::is_regular_file(root / "keep.txt"));
  EXPECT_TRUE(fs::is_regular_file(root / "s.yaml"));
  EXPECT_EQ(hidden_entries(root), 0u);
}

TEST(WriteFileAtomic, WritesAndReplacesARegularFile) {
  const fs::path root = fresh("write");
  write_file_atomic(root / "a.json", "first\n");
  EXPECT_EQ(read_file(root / "a.json"), "first\n");
  write_file_atomic(root / "a.json", "second\n");
  EXPECT_EQ(read_file(root / "a.json"), "second\n");
  EXPECT_EQ(hidden_entries(root), 0u);
}

TEST(WriteFileAtomic, RefusesAFolderOrFifoTargetAndLeavesItAlone) {
  const fs::path root = fresh("special");
  fs::create_directories(root / "dir");
  ASSERT_EQ(::mkfifo((root / "fifo").c_str(), 0600), 0);
  EXPECT_THROW(write_file_atomic(root / "dir", "x"), DataError);
  EXPECT_THROW(write_file_atomic(root / "fifo", "x"), DataError);
  EXPECT_TRUE(fs::is_directory(root / "dir"));
  EXPECT_TRUE(fs::is_fifo(root / "fifo"));
  EXPECT_EQ(hidden_entries(root), 0u);
  // The eval verb goes through it: exit 1, the folder stays a folder.
  std::ofstream(root / "t.tum") << "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n";
  const std::string tum = (root / "t.tum").string();
  EXPECT_EQ(raydar_cli({"eval", tum, tum, "--json", (root / "dir").string()}).rc, 1);
  EXPECT_TRUE(fs::is_directory(root / "dir"));
  EXPECT_EQ(hidden_entries(root), 0u);
}

TEST(WriteFileAtomic, AFailedWriteKeepsTheOldFileAndLeavesNoTemporary) {
  const fs::path root = fresh("fail");
  write_file_atomic(root / "a.csv", "old");
  // A file-size limit makes write() fail with EFBIG part-way, as a full disk would.
  rlimit before{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &before), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = before;
  small.rlim_cur = 1000;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  try {
    write_file_atomic(root / "a.csv", std::string(100000, 'y'));
  } catch (const DataError&) {
    threw = true;
  }
  ::setrlimit(RLIMIT_FSIZE, &before);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_TRUE(threw);
  EXPECT_EQ(read_file(root / "a.csv"), "old");
  EXPECT_EQ(hidden_entries(root), 0u);
  // No folder to write in: an error naming the file, nothing created.
  EXPECT_THROW(write_file_atomic(root / "missing" / "a.csv", "x"), DataError);
  EXPECT_FALSE(fs::exists(root / "missing"));
}

// The id of a process that has ended: a child that exited and was reaped.
pid_t ended_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

std::string host() {
  char buf[256] = {};
  ::gethostname(buf, sizeof buf - 1);
  return buf;
}

// The hidden sibling of `name` with `tag` owned by process `pid` on `on_host`.
std::string hidden(const std::string& name, const char* tag, pid_t pid, const std::string& on_host = host()) {
  return "." + name + tag + std::to_string(pid) + "@" + on_host;
}

TEST(StagingDir, RemovesAndNamesTheSiblingsOfEndedRaydarProcessesAndKeepsAllOthers) {
  const fs::path root = fresh("stale");
  const pid_t dead = ended_pid(), live = ::getppid();
  const std::vector<std::string> removed = {hidden("out", ".tmp-", dead), hidden("out", ".old-", dead)};
  const std::vector<std::string> kept = {
      hidden("out", ".tmp-", live),                  // a raydar still running: its work in progress
      hidden("out", ".tmp-", dead, "other-" + host()),  // made on another machine: its process cannot be checked here
      hidden("outer", ".tmp-", dead),                // a sibling of another output
      ".out.tmp-" + std::to_string(dead),            // not raydar's pattern (no host)
      ".out.tmp-12ab@" + host(), ".out.tmp-@" + host()};
  for (const auto& n : removed) {
    fs::create_directories(root / n / "radar");
    touch(root / n / "dataset.bag.partial");
  }
  for (const auto& n : kept) fs::create_directories(root / n);
  ::testing::internal::CaptureStderr();
  {
    StagingDir s(root / "out", false);
    s.commit();
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  for (const auto& n : removed) {
    EXPECT_FALSE(fs::exists(root / n)) << n;
    EXPECT_NE(err.find((root / n).string()), std::string::npos) << err;
  }
  for (const auto& n : kept) EXPECT_TRUE(fs::is_directory(root / n)) << n;
  EXPECT_NE(err.find("left by raydar process " + std::to_string(dead) + " which has ended"), std::string::npos) << err;
  EXPECT_TRUE(fs::is_directory(root / "out"));
}

// A sweep's runs/ folder on resume: temporaries of every run whose raydar has ended go, those of a
// run another sweep on the same OUT is still writing stay (the sweep removed every ".tmp-" entry).
TEST(RemoveStaleTemporaries, RemovesEveryOutputsTemporaryOfAnEndedProcessAndKeepsLiveOnes) {
  const fs::path root = fresh("stale_folder");
  const pid_t dead = ended_pid(), live = ::getppid();
  const std::vector<std::string> removed = {hidden("run_0000_s1", ".tmp-", dead), hidden("run_0001_s1", ".old-", dead),
                                            hidden("a.tmp-x", ".tmp-", dead)};
  const std::vector<std::string> kept = {hidden("run_0002_s1", ".tmp-", live), hidden("run_0003_s1", ".tmp-", dead, "other-" + host()),
                                         "run_0004_s1", ".tmp-" + std::to_string(dead) + "@" + host(),
                                         ".run_0005_s1.tmp-" + std::to_string(dead)};
  for (const auto& n : removed) fs::create_directories(root / n / "radar");
  for (const auto& n : kept) fs::create_directories(root / n);
  ::testing::internal::CaptureStderr();
  remove_stale_temporaries(root);
  const std::string err = ::testing::internal::GetCapturedStderr();
  for (const auto& n : removed) {
    EXPECT_FALSE(fs::exists(root / n)) << n;
    EXPECT_NE(err.find((root / n).string()), std::string::npos) << err;
  }
  for (const auto& n : kept) EXPECT_TRUE(fs::is_directory(root / n)) << n;
}

// A run killed with its sweep is re-parented and stays a zombie until its new parent reaps it (a
// container's init may never): kill(pid, 0) still succeeds, yet it has ended and its work is stale.
TEST(RemoveStaleTemporaries, AZombieProcessHasEndedAndItsTemporaryGoes) {
  const fs::path root = fresh("stale_zombie");
  const pid_t zombie = ::fork();
  if (zombie == 0) ::_exit(0);
  ASSERT_GT(zombie, 0);
  siginfo_t info{};
  ASSERT_EQ(::waitid(P_PID, zombie, &info, WEXITED | WNOWAIT), 0);  // exited, not reaped: a zombie
  ASSERT_EQ(::kill(zombie, 0), 0);
  const std::string n = hidden("run_0000_s1", ".tmp-", zombie);
  fs::create_directories(root / n / "radar");
  ::testing::internal::CaptureStderr();
  remove_stale_temporaries(root);
  const std::string err = ::testing::internal::GetCapturedStderr();
  ::waitpid(zombie, nullptr, 0);
  EXPECT_FALSE(fs::exists(root / n)) << err;
  EXPECT_NE(err.find("left by raydar process " + std::to_string(zombie) + " which has ended"), std::string::npos) << err;
}

TEST(WriteFileAtomic, RemovesTheTemporaryOfAnEndedRaydarProcessAndKeepsALiveOne) {
  const fs::path root = fresh("stale_file");
  const std::string dead = hidden("a.json", ".tmp-", ended_pid()), live = hidden("a.json", ".tmp-", ::getppid());
  touch(root / dead);
  touch(root / live);
  ::testing::internal::CaptureStderr();
  write_file_atomic(root / "a.json", "x");
  EXPECT_NE(::testing::internal::GetCapturedStderr().find(dead), std::string::npos);
  EXPECT_FALSE(fs::exists(root / dead));
  EXPECT_TRUE(fs::exists(root / live));
  EXPECT_EQ(read_file(root / "a.json"), "x");
}

TEST(ReadFile, NamesAMissingFile) {
  try {
    read_file("/nonexistent/raydar.txt");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/raydar.txt"), std::string::npos);
  }
}

}  // namespace
}  // namespace raydar
