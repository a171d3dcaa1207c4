// Status and StatusOr<T>: the result of an operation that can fail for a reason the caller should
// handle (bad input, a missing file, a database error). A broken invariant is not a Status: it is a
// bug and dies through BTRL_CHECK (logging.h).
//
// Thread safety: values; a const Status may be read from many threads.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <variant>

#include "core/common/logging.h"

namespace btrl {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,   // the caller's input is malformed or out of range
  kNotFound,          // a named thing (file, run id, node ID) does not exist
  kAlreadyExists,
  kFailedPrecondition,  // the system is not in a state that allows the operation
  kOutOfRange,
  kDataLoss,          // stored data is corrupt or truncated
  kUnavailable,       // a transient condition; retrying may succeed
  kCancelled,         // stopped on request
  kInternal,          // a library below us failed (LibTorch, SQLite, DDS) for a reason we report
  kUnimplemented,
};

const char* StatusCodeName(StatusCode code);

class Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  // "INVALID_ARGUMENT: message", or "OK".
  std::string ToString() const;

  // Returns a copy whose message is "context: message" (no-op for OK), so callers can say where an
  // error surfaced without losing what it was.
  Status WithContext(const std::string& context) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

std::ostream& operator<<(std::ostream& os, const Status& s);

inline Status InvalidArgumentError(std::string m) { return {StatusCode::kInvalidArgument, std::move(m)}; }
inline Status NotFoundError(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status AlreadyExistsError(std::string m) { return {StatusCode::kAlreadyExists, std::move(m)}; }
inline Status FailedPreconditionError(std::string m) { return {StatusCode::kFailedPrecondition, std::move(m)}; }
inline Status OutOfRangeError(std::string m) { return {StatusCode::kOutOfRange, std::move(m)}; }
inline Status DataLossError(std::string m) { return {StatusCode::kDataLoss, std::move(m)}; }
inline Status UnavailableError(std::string m) { return {StatusCode::kUnavailable, std::move(m)}; }
inline Status CancelledError(std::string m) { return {StatusCode::kCancelled, std::move(m)}; }
inline Status InternalError(std::string m) { return {StatusCode::kInternal, std::move(m)}; }
inline Status UnimplementedError(std::string m) { return {StatusCode::kUnimplemented, std::move(m)}; }

// Either a T or a non-OK Status. Accessing the value of an error StatusOr is a bug (dies).
template <typename T>
class StatusOr {
 public:
  StatusOr(const Status& status) : status_(status) {  // NOLINT: implicit by design
    BTRL_CHECK(!status_.ok()) << "StatusOr constructed from an OK status without a value";
  }
  StatusOr(Status&& status) : status_(std::move(status)) {  // NOLINT
    BTRL_CHECK(!status_.ok()) << "StatusOr constructed from an OK status without a value";
  }
  StatusOr(const T& value) : value_(value) {}        // NOLINT
  StatusOr(T&& value) : value_(std::move(value)) {}  // NOLINT
  template <typename U, typename = std::enable_if_t<std::is_convertible_v<U&&, T> &&
                                                    !std::is_same_v<std::decay_t<U>, Status> &&
                                                    !std::is_same_v<std::decay_t<U>, StatusOr<T>>>>
  StatusOr(U&& value) : value_(T(std::forward<U>(value))) {}  // NOLINT

  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }

  const T& value() const& { CheckOk(); return *value_; }
  T& value() & { CheckOk(); return *value_; }
  T&& value() && { CheckOk(); return std::move(*value_); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  void CheckOk() const { BTRL_CHECK(ok()) << "value() of an error StatusOr: " << status_; }
  Status status_;
  std::optional<T> value_;
};

}  // namespace btrl

#define BTRL_STATUS_CONCAT_INNER(a, b) a##b
#define BTRL_STATUS_CONCAT(a, b) BTRL_STATUS_CONCAT_INNER(a, b)

// Returns the status from the enclosing function if `expr` is not OK.
#define BTRL_RETURN_IF_ERROR(expr)                  \
  do {                                              \
    ::btrl::Status btrl_status_tmp_ = (expr);       \
    if (!btrl_status_tmp_.ok()) return btrl_status_tmp_; \
  } while (0)

// `BTRL_ASSIGN_OR_RETURN(auto x, MakeX());` declares x from a StatusOr or returns its error.
#define BTRL_ASSIGN_OR_RETURN(lhs, expr) \
  BTRL_ASSIGN_OR_RETURN_IMPL(BTRL_STATUS_CONCAT(btrl_statusor_, __LINE__), lhs, expr)
#define BTRL_ASSIGN_OR_RETURN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                               \
  if (!tmp.ok()) return tmp.status();              \
  lhs = std::move(tmp).value()
