// `btrl up`: the embedded single-host service. Starts the scheduler, a learner (one slot per core)
// and workers as supervised child processes on one DDS domain (shared memory + loopback only),
// restarts a child that dies, and stops them all cleanly on Ctrl-C / SIGTERM. Each child logs to
// <log-dir>/<name>.log.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

#include "core/common/logging.h"
#include "services/cli/commands.h"
#include "services/cli/service_flags.h"
#include "services/common/process.h"
#include "services/pki/pki_directory.h"

namespace btrl::cli {
namespace {

struct Child {
  std::string name;
  std::vector<std::string> args;  // after the program
  pid_t pid = -1;
  int restarts = 0;
  double started = 0;
};

std::string SelfPath() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("btrl") : p.string();
}

pid_t Spawn(const std::string& self, const Child& c, const std::string& log_dir) {
  const std::string log = log_dir + "/" + c.name + ".log";
  pid_t pid = fork();
  if (pid != 0) return pid;
  // Child: its own process group, so a Ctrl-C at the terminal reaches `up` only, which then stops
  // the children in order.
  setpgid(0, 0);
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
  }
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(self.c_str()));
  for (const std::string& a : c.args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(self.c_str(), argv.data());
  std::fprintf(stderr, "btrl up: cannot exec %s: %s\n", self.c_str(), std::strerror(errno));
  _exit(127);
}

// Issues `name` in the PKI at `dir` unless it already holds a valid identity of that name.
Status EnsureIdentity(const std::string& dir, const std::string& name, pki::Role role) {
  BTRL_ASSIGN_OR_RETURN(auto entries, pki::ListIdentities(dir));
  for (const pki::IssuedEntry& e : entries) {
    if (e.name == name && !e.revoked) return Status::Ok();
  }
  pki::IssueOptions o;
  o.role = role;
  return pki::IssueIdentity(dir, name, o).status();
}

}  // namespace

int UpCommand(const std::vector<std::string>& args) {
  std::string db = "btrl.db", log_dir;
  int slots = 0, workers = 0, runs_per_slot = 1, train_window = 1;
  dds::DdsOptions d;
  Flags f("up");
  f.String("db", &db, "the results database");
  f.Int("slots", &slots, "learner slots (runs trained at once; 0: one per core)");
  f.Int("runs-per-slot", &runs_per_slot, "runs placed per slot: one trains while another's worker simulates");
  f.Int("train-window", &train_window,
        "training episodes of a run out at once (1 or 2: the next is leased while one runs; measured slower as a "
        "sweep on 2 cores)");
  f.Int("workers", &workers, "simulation workers (0: slots x runs-per-slot x train-window + 1)");
  f.String("log-dir", &log_dir, "per-process logs (default <db>.logs)");
  bool no_local_channel = false;
  f.Bool("no-local-channel", &no_local_channel,
         "action requests and replies over DDS only (default: between the learner and the workers over Unix sockets)");
  AddDdsFlags(f, &d);
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (!f.positional().empty()) return Fail("up", "unexpected argument '" + f.positional()[0] + "'", 2);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (slots <= 0) slots = cores;
  if (runs_per_slot < 1 || runs_per_slot > 16) return Fail("up", "--runs-per-slot must be in 1..16", 2);
  if (train_window < 1 || train_window > 2) return Fail("up", "--train-window must be 1 or 2", 2);
  // Every run keeps one worker per episode of its window busy, and one more runs evaluations.
  if (workers <= 0) workers = slots * runs_per_slot * train_window + 1;
  if (slots > 64 || workers > 256) return Fail("up", "at most 64 slots and 256 workers on one host", 2);
  if (log_dir.empty()) log_dir = db + ".logs";
  std::error_code ec;
  std::filesystem::create_directories(log_dir, ec);
  if (ec) return Fail("up", "--log-dir " + log_dir + ": " + ec.message(), 2);

  const std::vector<std::string> dds_args = {"--domain", std::to_string(d.domain_id), "--dds-profile",
                                             d.participant_profile};
  // With DDS-Security each child runs as its own identity of the sweep's PKI, issued here with
  // its role's permissions when the directory lacks it.
  d = dds::WithDiscoveryFromEnvironment(dds::WithSecurityFromEnvironment(d));
  auto with_dds = [&](std::vector<std::string> a, const std::string& identity) {
    a.insert(a.end(), dds_args.begin(), dds_args.end());
    if (!d.profiles_file.empty()) {
      a.push_back("--dds-profiles-file");
      a.push_back(d.profiles_file);
    }
    if (!d.security_dir.empty()) a.insert(a.end(), {"--dds-security", d.security_dir, "--dds-identity", identity});
    if (!d.discovery_servers.empty()) {
      a.insert(a.end(), {"--dds-discovery-server", d.discovery_servers, "--dds-discovery-timeout",
                         std::to_string(d.discovery_timeout_s)});
    }
    return a;
  };
  std::vector<std::pair<std::string, pki::Role>> identities = {{"scheduler", pki::Role::kScheduler},
                                                               {"learner", pki::Role::kLearner},
                                                               {"operator", pki::Role::kScheduler}};  // `btrl sweep`
  for (int i = 0; i < workers; ++i) identities.push_back({"worker-" + std::to_string(i), pki::Role::kWorker});
  if (!d.security_dir.empty()) {
    for (const auto& [name, role] : identities) {
      if (Status s = EnsureIdentity(d.security_dir, name, role); !s.ok()) return Fail("up", s.message(), 2);
    }
  }
  std::vector<Child> children;
  children.push_back({"scheduler", with_dds({"scheduler", "--db", db, "--runs-per-slot", std::to_string(runs_per_slot),
                                                      "--train-window", std::to_string(train_window)},
                                            "scheduler")});
  std::vector<std::string> learner = {"learner", "--slots", std::to_string(slots), "--id", service::HostName() + "/learner"};
  if (no_local_channel) learner.push_back("--no-local-channel");
  children.push_back({"learner", with_dds(learner, "learner")});
  for (int i = 0; i < workers; ++i) {
    std::vector<std::string> worker = {"worker", "--id", service::HostName() + "/worker-" + std::to_string(i)};
    if (no_local_channel) worker.push_back("--no-local-channel");
    children.push_back({"worker-" + std::to_string(i), with_dds(worker, "worker-" + std::to_string(i))});
  }
  static std::atomic<bool> stop{false};
  service::StopOnSignals(&stop);
  const std::string self = SelfPath();
  for (Child& c : children) {
    c.pid = Spawn(self, c, log_dir);
    c.started = service::MonotonicSeconds();
  }
  std::fprintf(stderr, "btrl up: scheduler, learner (%d slots) and %d workers on DDS domain %d; results in %s, logs in %s\n",
               slots, workers, d.domain_id, db.c_str(), log_dir.c_str());
  int exit_code = 0;
  while (!stop.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    int status = 0;
    pid_t pid;
    while ((pid = waitpid(-1, &status, WNOHANG)) > 0) {
      for (Child& c : children) {
        if (c.pid != pid) continue;
        c.pid = -1;
        if (stop.load()) break;
        const double now = service::MonotonicSeconds();
        if (now - c.started > 60) c.restarts = 0;
        if (++c.restarts > 10) {
          std::fprintf(stderr, "btrl up: %s keeps dying (10 restarts within a minute); see %s/%s.log\n",
                       c.name.c_str(), log_dir.c_str(), c.name.c_str());
          stop.store(true);
          exit_code = 1;
          break;
        }
        std::fprintf(stderr, "btrl up: %s (pid %d) %s %d; restarting\n", c.name.c_str(), pid,
                     WIFSIGNALED(status) ? "was killed by signal" : "exited with",
                     WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status));
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        c.pid = Spawn(self, c, log_dir);
        c.started = now;
      }
    }
  }
  // Workers first, then the learner, then the scheduler (it writes the last status).
  for (auto it = children.rbegin(); it != children.rend(); ++it) {
    if (it->pid > 0) kill(it->pid, SIGTERM);
  }
  const double deadline = service::MonotonicSeconds() + 10;
  for (Child& c : children) {
    while (c.pid > 0) {
      int status = 0;
      const pid_t r = waitpid(c.pid, &status, WNOHANG);
      if (r == c.pid || r < 0) {
        c.pid = -1;
        break;
      }
      if (service::MonotonicSeconds() > deadline) {
        kill(c.pid, SIGKILL);
        waitpid(c.pid, &status, 0);
        c.pid = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  std::fprintf(stderr, "btrl up: stopped\n");
  return exit_code;
}

}  // namespace btrl::cli
