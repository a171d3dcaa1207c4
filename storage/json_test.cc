#include "storage/internal/json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace btrl::storage::internal {
namespace {

TEST(NumberListJsonTest, WritesShortestRoundTripDecimals) {
  auto j = NumberListJson({0.2, 0.1, 0.4, 1e-7, -3.0}, "context");
  ASSERT_TRUE(j.ok()) << j.status();
  EXPECT_EQ(*j, "[0.2,0.1,0.4,1e-07,-3]");
}

TEST(NumberListJsonTest, RoundTripsBitExactly) {
  const std::vector<double> v = {0.1 + 0.2, 1.0 / 3.0, 123456.789e10, 5e-324, -0.0};
  auto j = NumberListJson(v, "x");
  ASSERT_TRUE(j.ok());
  auto back = ParseNumberListJson(*j);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), v.size());
  for (size_t i = 0; i < v.size(); ++i) EXPECT_EQ(std::signbit((*back)[i]), std::signbit(v[i]));
  for (size_t i = 0; i < v.size(); ++i) EXPECT_EQ((*back)[i], v[i]) << i;
}

TEST(NumberListJsonTest, RefusesNonFiniteNamingTheElement) {
  auto j = NumberListJson({1.0, std::numeric_limits<double>::quiet_NaN()}, "context 3");
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.status().message(), "context 3[1] is not a finite number");
}

TEST(NumberListJsonTest, ParsesBlanksAndEmptyAndRejectsGarbage) {
  EXPECT_EQ(*ParseNumberListJson(" [ 1 , 2.5 ] "), (std::vector<double>{1, 2.5}));
  EXPECT_TRUE(ParseNumberListJson("[]")->empty());
  for (const char* bad : {"", "[", "[1,]", "[1 2]", "1,2", "[1]x", "[\"a\"]"}) {
    EXPECT_EQ(ParseNumberListJson(bad).status().code(), StatusCode::kDataLoss) << bad;
  }
}

TEST(JsonStringTest, EscapesQuotesBackslashesAndControlCharacters) {
  std::string out;
  AppendJsonString(&out, "a\"b\\c\nd\x01");
  EXPECT_EQ(out, "\"a\\\"b\\\\c\\nd\\u0001\"");
}

}  // namespace
}  // namespace btrl::storage::internal
