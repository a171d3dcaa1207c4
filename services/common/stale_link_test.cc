#include "services/common/stale_link.h"

#include <gtest/gtest.h>

namespace btrl::service {
namespace {

using W = StaleLinkWatch;

TEST(StaleLinkWatch, NothingWithoutAParticipantThatReadsTheStatus) {
  W w;
  EXPECT_FALSE(w.Check(0.5).has_value());
  EXPECT_FALSE(w.Check(1000).has_value());  // no participant said yet
  w.Relinked(0);                              // one that cannot read the sweep status
  EXPECT_FALSE(w.Check(5000).has_value());
}

TEST(StaleLinkWatch, SilentSinceMadeRetriesWithBackoffForGood) {
  W w;
  w.Relinked(100);  // the first participant; no scheduler answers
  EXPECT_FALSE(w.Check(100 + W::kDeafS - 0.01).has_value());
  auto why = w.Check(100 + W::kDeafS);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("since the DDS participant was made"), std::string::npos) << *why;
  // The owner re-creates it at each sign: again after 16, 32, 64 s, then every 64 s.
  double t = 108;
  for (double wait : {16.0, 32.0, 64.0, 64.0, 64.0}) {
    w.Relinked(t);
    EXPECT_FALSE(w.Check(t + wait - 0.01).has_value()) << t << " + " << wait;
    EXPECT_TRUE(w.Check(t + wait).has_value()) << t << " + " << wait;
    t += wait;
  }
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

TEST(StaleLinkWatch, AfterADeafRelinkSilenceWaitsFromTheStart) {
  W w;
  w.Relinked(90);
  w.Heard(100, true);
  ASSERT_TRUE(w.Check(108).has_value());  // deaf: relink
  w.Relinked(108);
  EXPECT_FALSE(w.Check(115.9).has_value());
  auto why = w.Check(116);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("since the DDS participant was made"), std::string::npos) << *why;
  w.Relinked(116);
  EXPECT_FALSE(w.Check(131.9).has_value());
  EXPECT_TRUE(w.Check(132).has_value());
}

TEST(StaleLinkWatch, AStatusAfterRelinkStopsTheRetries) {
  W w;
  w.Relinked(90);
  w.Heard(100, true);
  ASSERT_TRUE(w.Check(108).has_value());
  w.Relinked(108);
  w.Heard(109, true);
  EXPECT_FALSE(w.Check(116).has_value());
  EXPECT_FALSE(w.Check(116.5).has_value());
  for (double t = 109.5; t < 400; t += 0.5) {
    w.Heard(t, true);
    ASSERT_FALSE(w.Check(t + 0.25).has_value()) << t;
  }
}

TEST(StaleLinkWatch, SuspectIsReportedOnce) {
  W w;
  w.Heard(100, true);
  w.Suspect("2 action requests in a row got no reply");
  auto why = w.Check(100.1);
  ASSERT_TRUE(why.has_value());
  EXPECT_EQ(*why, "2 action requests in a row got no reply");
  w.Relinked(100.2);
  w.Heard(100.5, true);
  EXPECT_FALSE(w.Check(100.6).has_value());
}

}  // namespace
}  // namespace btrl::service
