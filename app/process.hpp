// Child processes (plot scripts, sweep runs): start with a PATH lookup, wait, read the exit code.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace raydar::process {

// Where the child's stdout and stderr go: inherited from us, discarded, or both into one log file
// (then its stdin is closed too).
struct Output {
  enum class Kind { inherit, discard, log } kind = Kind::inherit;
  std::filesystem::path log_path;
  static Output inherit() { return {}; }
  static Output discard() { return {Kind::discard, {}}; }
  static Output log(std::filesystem::path p) { return {Kind::log, std::move(p)}; }
};

// Starts argv[0] (looked up on PATH) with `argv`. DataError naming the program when it cannot start.
pid_t spawn(const std::vector<std::string>& argv, const Output& out = {});

// The exit code of a waitpid status: the code for a normal exit, 128 + signal for a killed child.
int exit_code(int status);

// Waits for `pid` and returns its exit_code. DataError if the child is lost.
int wait(pid_t pid);

// spawn + wait; -1 when the program cannot be started.
int run(const std::vector<std::string>& argv, const Output& out = {});

}  // namespace raydar::process
