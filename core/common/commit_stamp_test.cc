#include "core/common/commit_stamp.h"

#include <gtest/gtest.h>

namespace btrl {
namespace {

TEST(CommitStampTest, AStampedTextGivesBackItsCommitAndTheTextAsLaunched) {
  const std::string launched = "# commit: user-claim\nname: \"quick\"\n";
  const std::string stored = CommitStampLine("0123456789ab-dirty") + launched;
  EXPECT_EQ(stored.substr(0, stored.find('\n')), "# recorded by btrl at commit 0123456789ab-dirty");
  EXPECT_EQ(StampedCommit(stored), "0123456789ab-dirty");
  EXPECT_EQ(WithoutCommitStamp(stored), launched);
}

TEST(CommitStampTest, TextWithoutAStampIsLeftAlone) {
  // Sweeps recorded before the stamp, and a user's own comment lines, are not stamps.
  for (const std::string& text : {std::string("name: \"x\"\n"), std::string("# commit: abc\nname: \"x\"\n"),
                                 std::string(" # recorded by btrl at commit abc\n"), std::string()}) {
    EXPECT_EQ(StampedCommit(text), "") << text;
    EXPECT_EQ(WithoutCommitStamp(text), text) << text;
  }
  EXPECT_EQ(WithoutCommitStamp("# recorded by btrl at commit abc"), "");
  EXPECT_EQ(StampedCommit("# recorded by btrl at commit abc"), "abc");
}

}  // namespace
}  // namespace btrl
