#include "services/common/process.h"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>

namespace btrl::service {
namespace {
std::atomic<bool>* g_stop = nullptr;
void OnSignal(int) {
  if (g_stop != nullptr) g_stop->store(true);
}
}  // namespace

void StopOnSignals(std::atomic<bool>* flag) {
  g_stop = flag;
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

double MonotonicSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

uint64_t WallNanos() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

uint64_t NewIncarnation() {
  // Not a seed of any result: only tells process starts apart.
  std::random_device rd;
  uint64_t v = (static_cast<uint64_t>(rd()) << 32) ^ rd() ^ static_cast<uint64_t>(getpid()) ^ WallNanos();
  return v == 0 ? 1 : v;
}

std::string HostName() {
  char host[256] = {0};
  if (gethostname(host, sizeof(host) - 1) != 0 || host[0] == '\0') return "localhost";
  return host;
}

}  // namespace btrl::service
