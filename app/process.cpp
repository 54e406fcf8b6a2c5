#include "app/process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "sim/error.hpp"

extern char** environ;

namespace raydar::process {

pid_t spawn(const std::vector<std::string>& argv, const Output& out) {
  if (argv.empty()) throw UsageError("process::spawn: empty command line");
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  switch (out.kind) {
    case Output::Kind::inherit: break;
    case Output::Kind::discard:
      posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
      posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
      break;
    case Output::Kind::log:
      posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                       0644);
      posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
      posix_spawn_file_actions_addclose(&actions, STDIN_FILENO);
      break;
  }
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, cargv[0], &actions, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw DataError("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

int exit_code(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

int wait(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw DataError("lost child process " + std::to_string(pid) + ": " + std::strerror(errno));
  return exit_code(status);
}

int run(const std::vector<std::string>& argv, const Output& out) {
  pid_t pid = 0;
  try {
    pid = spawn(argv, out);
  } catch (const DataError&) {
    return -1;
  }
  return wait(pid);
}

}  // namespace raydar::process
