#include "storage/testing/capture.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace btrl::storage::testing {

CapturedRun RunCapturing(const std::function<int()>& fn) {
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  CapturedRun r;
  r.code = fn();
  std::fflush(stdout);
  std::fflush(stderr);
  r.out = ::testing::internal::GetCapturedStdout();
  r.err = ::testing::internal::GetCapturedStderr();
  return r;
}

}  // namespace btrl::storage::testing
