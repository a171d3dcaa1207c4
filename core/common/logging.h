// Leveled logging to stderr and the BTRL_CHECK family for invariants. A failed check is a bug: it
// prints the file, line, condition and message, then aborts.
//
// Thread safety: each message is formatted in its own buffer and written with one call, so lines
// from different threads do not interleave. The minimum level is process-wide (set it at start-up).
#pragma once

#include <sstream>
#include <string>

namespace btrl {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3, kFatal = 4 };

// Messages below this level are dropped. Default: kInfo; env BTRL_LOG_LEVEL=debug|info|warning|error.
void SetMinLogLevel(LogLevel level);
LogLevel MinLogLevel();

namespace internal {

class LogMessage {
 public:
  LogMessage(const char* file, int line, LogLevel level);
  ~LogMessage();  // writes the line; aborts for kFatal
  std::ostream& stream() { return stream_; }

 private:
  LogLevel level_;
  std::ostringstream stream_;
};

// Swallows the stream expression when a log level is disabled.
struct LogVoidify {
  void operator&(std::ostream&) {}
};

}  // namespace internal
}  // namespace btrl

#define BTRL_LOG_LEVEL_DEBUG ::btrl::LogLevel::kDebug
#define BTRL_LOG_LEVEL_INFO ::btrl::LogLevel::kInfo
#define BTRL_LOG_LEVEL_WARNING ::btrl::LogLevel::kWarning
#define BTRL_LOG_LEVEL_ERROR ::btrl::LogLevel::kError
#define BTRL_LOG_LEVEL_FATAL ::btrl::LogLevel::kFatal

// BTRL_LOG(INFO) << "trained " << n << " episodes";
#define BTRL_LOG(severity)                                                 \
  (BTRL_LOG_LEVEL_##severity < ::btrl::MinLogLevel())                      \
      ? (void)0                                                            \
      : ::btrl::internal::LogVoidify() &                                   \
            ::btrl::internal::LogMessage(__FILE__, __LINE__, BTRL_LOG_LEVEL_##severity).stream()

// BTRL_CHECK(cond) << "why"; aborts with the message when cond is false. Always on (also in Release).
#define BTRL_CHECK(cond)                                                                        \
  (cond) ? (void)0                                                                              \
         : ::btrl::internal::LogVoidify() &                                                     \
               ::btrl::internal::LogMessage(__FILE__, __LINE__, ::btrl::LogLevel::kFatal).stream() \
                   << "Check failed: " #cond " "

#define BTRL_CHECK_EQ(a, b) BTRL_CHECK((a) == (b)) << "(" << (a) << " vs " << (b) << ") "
#define BTRL_CHECK_NE(a, b) BTRL_CHECK((a) != (b)) << "(" << (a) << " vs " << (b) << ") "
#define BTRL_CHECK_LT(a, b) BTRL_CHECK((a) < (b)) << "(" << (a) << " vs " << (b) << ") "
#define BTRL_CHECK_LE(a, b) BTRL_CHECK((a) <= (b)) << "(" << (a) << " vs " << (b) << ") "
#define BTRL_CHECK_GT(a, b) BTRL_CHECK((a) > (b)) << "(" << (a) << " vs " << (b) << ") "
#define BTRL_CHECK_GE(a, b) BTRL_CHECK((a) >= (b)) << "(" << (a) << " vs " << (b) << ") "
