#include "services/cli/flags.h"

#include <gtest/gtest.h>

namespace btrl::cli {
namespace {

TEST(FlagsTest, ParsesBothSpellingsAndBareBooleans) {
  std::string task = "obstacle2d";
  int n = 20;
  double lr = 3e-4;
  bool csv = false;
  Flags f("train");
  f.String("task", &task, "");
  f.Int("contexts", &n, "");
  f.Double("lr", &lr, "");
  f.Bool("csv", &csv, "");
  ASSERT_TRUE(f.Parse({"--task", "obstacle2d-forbidden", "--contexts=5", "--csv", "--lr", "1e-3"}).ok());
  EXPECT_EQ(task, "obstacle2d-forbidden");
  EXPECT_EQ(n, 5);
  EXPECT_TRUE(csv);
  EXPECT_DOUBLE_EQ(lr, 1e-3);
  EXPECT_TRUE(f.Given("contexts"));
}

TEST(FlagsTest, RejectsUnknownFlagsAndBadValuesNamingTheFlag) {
  int n = 0;
  Flags f("train");
  f.Int("contexts", &n, "");
  Status s = f.Parse({"--contxts", "5"});
  EXPECT_NE(s.message().find("unknown flag --contxts"), std::string::npos) << s;
  Flags g("train");
  g.Int("contexts", &n, "");
  s = g.Parse({"--contexts", "five"});
  EXPECT_NE(s.message().find("--contexts: expected an integer, got 'five'"), std::string::npos) << s;
  Flags h("train");
  h.Int("contexts", &n, "");
  EXPECT_FALSE(h.Parse({"--contexts"}).ok());
}

TEST(ParseDoubleListTest, SplitsOnCommasAndRejectsNonNumbers) {
  auto v = ParseDoubleList("0.2,0.1,0.4", "--context");
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v->size(), 3u);
  EXPECT_FALSE(ParseDoubleList("0.2,x", "--context").ok());
  EXPECT_FALSE(ParseDoubleList("nan", "--theta").ok());
}

TEST(ParseIdListTest, TakesPositiveIdsAndNamesTheBadOne) {
  auto v = ParseIdList("3,1,12", "--sweep", "a sweep id");
  ASSERT_TRUE(v.ok()) << v.status();
  EXPECT_EQ(*v, (std::vector<int64_t>{3, 1, 12}));
  for (const char* bad : {"1,x", "0", "-2", "1,", ",1", "", "1.5"}) {
    auto r = ParseIdList(bad, "--sweep", "a sweep id");
    EXPECT_FALSE(r.ok()) << bad;
  }
  EXPECT_EQ(ParseIdList("1,x", "--sweep", "a sweep id").status().message(), "--sweep: 'x' is not a sweep id");
}

}  // namespace
}  // namespace btrl::cli
