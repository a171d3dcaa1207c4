#include "services/report/subprocess.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace btrl::report {

StatusOr<int> RunProgram(const std::vector<std::string>& argv, const std::string& cwd,
                         const std::string& log_path) {
  if (argv.empty()) return InvalidArgumentError("RunProgram: no program given");
  const int log = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log < 0) return InternalError("cannot open " + log_path + ": " + std::strerror(errno));
  // A pipe closed on exec tells the parent whether execvp succeeded: it stays silent on success
  // and carries errno on failure, so "not installed" is told apart from "ran and exited 127".
  int ready[2];
  if (::pipe2(ready, O_CLOEXEC) != 0) {
    ::close(log);
    return InternalError(std::string("pipe: ") + std::strerror(errno));
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(log);
    ::close(ready[0]);
    ::close(ready[1]);
    return InternalError(std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    // Only async-signal-safe calls between fork and exec.
    int err = 0;
    if (::chdir(cwd.c_str()) != 0 || ::dup2(log, STDOUT_FILENO) < 0 || ::dup2(log, STDERR_FILENO) < 0) {
      err = errno;
    } else {
      const int devnull = ::open("/dev/null", O_RDONLY);
      if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
      ::execvp(args[0], args.data());
      err = errno;
    }
    (void)!::write(ready[1], &err, sizeof(err));
    ::_exit(127);
  }
  ::close(ready[1]);
  ::close(log);
  int child_errno = 0;
  ssize_t got;
  do {
    got = ::read(ready[0], &child_errno, sizeof(child_errno));
  } while (got < 0 && errno == EINTR);
  ::close(ready[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return InternalError(std::string("waitpid: ") + std::strerror(errno));
  }
  if (got == static_cast<ssize_t>(sizeof(child_errno))) {
    return NotFoundError("cannot run '" + argv[0] + "' in " + cwd + ": " + std::strerror(child_errno));
  }
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

}  // namespace btrl::report
