#include "core/common/status.h"

#include <gtest/gtest.h>

namespace btrl {
namespace {

StatusOr<int> ParsePositive(int v) {
  if (v <= 0) return InvalidArgumentError("value must be positive, got " + std::to_string(v));
  return v;
}

Status UsesMacros(int v, int* out) {
  BTRL_ASSIGN_OR_RETURN(int x, ParsePositive(v));
  *out = x * 2;
  return Status::Ok();
}

TEST(StatusTest, DefaultIsOkAndPrintsOk) {
  Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.ToString(), "OK");
}

TEST(StatusTest, ErrorCarriesCodeMessageAndContext) {
  Status s = NotFoundError("run 42").WithContext("query runs");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_EQ(s.ToString(), "NOT_FOUND: query runs: run 42");
}

TEST(StatusOrTest, HoldsValueOrError) {
  EXPECT_EQ(*ParsePositive(3), 3);
  auto bad = ParsePositive(-1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
}

TEST(StatusOrTest, AssignOrReturnPropagatesErrors) {
  int out = 0;
  EXPECT_TRUE(UsesMacros(4, &out).ok());
  EXPECT_EQ(out, 8);
  EXPECT_EQ(UsesMacros(0, &out).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(out, 8);
}

TEST(StatusOrDeathTest, ValueOfErrorDies) {
  auto bad = ParsePositive(-1);
  EXPECT_DEATH((void)bad.value(), "value\\(\\) of an error StatusOr");
}

}  // namespace
}  // namespace btrl
