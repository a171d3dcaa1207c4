#include "services/common/stale_link.h"

#include <gtest/gtest.h>

namespace btrl::service {
namespace {

using W = StaleLinkWatch;

TEST(StaleLinkWatch, NothingBeforeAnyStatus) {
  W w;
  EXPECT_FALSE(w.Check(0.5).has_value());
  EXPECT_FALSE(w.Check(1000).has_value());  // never heard a sweep: no sweep, nothing to judge
}

TEST(StaleLinkWatch, HeardRegularlyIsFine) {
  W w;
  for (double t = 1; t < 60; t += 0.5) {
    w.Heard(t, true);
    EXPECT_FALSE(w.Check(t + 0.25).has_value()) << t;
  }
}

TEST(StaleLinkWatch, UnheardForThreeSeconds) {
  W w;
  w.Heard(10, true);
  w.Heard(10.5, false);  // the scheduler lists this process as not heard from here on
  w.Heard(11, false);
  EXPECT_FALSE(w.Check(10.5 + W::kUnheardS - 0.01).has_value());
  w.Heard(13.4, false);
  auto why = w.Check(10.5 + W::kUnheardS);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("has not heard this process"), std::string::npos) << *why;
}

TEST(StaleLinkWatch, HeardAgainClearsUnheard) {
  W w;
  w.Heard(10, false);
  w.Heard(12, true);
  w.Heard(13.5, true);
  EXPECT_FALSE(w.Check(13.6).has_value());
}

TEST(StaleLinkWatch, DeafAfterEightSecondsOfSilence) {
  W w;
  w.Heard(5, true);
  EXPECT_FALSE(w.Check(5 + W::kDeafS - 0.01).has_value());
  auto why = w.Check(5 + W::kDeafS);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("no sweep status"), std::string::npos) << *why;
}

TEST(StaleLinkWatch, RetriesAfterRelinkWithBackoffUntilHeard) {
  W w;
  w.Heard(100, true);
  ASSERT_TRUE(w.Check(108).has_value());  // deaf: relink
  w.Relinked();
  // No status since: again after 8, 16, 32, 64 s, then it waits.
  EXPECT_FALSE(w.Check(115.9).has_value());
  auto why = w.Check(116);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("since the DDS participant was re-created"), std::string::npos) << *why;
  EXPECT_FALSE(w.Check(131.9).has_value());
  EXPECT_TRUE(w.Check(132).has_value());
  EXPECT_FALSE(w.Check(163.9).has_value());
  EXPECT_TRUE(w.Check(164).has_value());
  EXPECT_TRUE(w.Check(228).has_value());
  EXPECT_FALSE(w.Check(10000).has_value());  // backoff past 64 s: wait for a status
}

TEST(StaleLinkWatch, AStatusAfterRelinkStopsTheRetries) {
  W w;
  w.Heard(100, true);
  ASSERT_TRUE(w.Check(108).has_value());
  w.Relinked();
  w.Heard(109, true);
  EXPECT_FALSE(w.Check(116).has_value());
  EXPECT_FALSE(w.Check(116.5).has_value());
}

TEST(StaleLinkWatch, SuspectIsReportedOnce) {
  W w;
  w.Heard(100, true);
  w.Suspect("2 action requests in a row got no reply");
  auto why = w.Check(100.1);
  ASSERT_TRUE(why.has_value());
  EXPECT_EQ(*why, "2 action requests in a row got no reply");
  w.Relinked();
  w.Heard(100.5, true);
  EXPECT_FALSE(w.Check(100.6).has_value());
}

}  // namespace
}  // namespace btrl::service
