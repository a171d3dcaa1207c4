// Process helpers every service uses: a stop flag that signal handlers may set (STYLE.md rule 6),
// monotonic time, random incarnation ids and host names.
//
// Thread safety: StopFlag is async-signal-safe (an atomic flag); the rest are pure or thread-safe.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

namespace btrl::service {

// Installs SIGINT/SIGTERM handlers that set *flag (once per process; later calls replace the flag).
void StopOnSignals(std::atomic<bool>* flag);

double MonotonicSeconds();
uint64_t WallNanos();
// A random 64-bit id (never 0) for a process incarnation.
uint64_t NewIncarnation();
std::string HostName();

}  // namespace btrl::service
