#include "core/bo/expected_improvement.h"

#include <gtest/gtest.h>

#include <cmath>

namespace btrl::bo {
namespace {

TEST(ExpectedImprovementTest, MatchesTheClosedFormAtKnownPoints) {
  // z = 0: EI = sd phi(0).
  EXPECT_NEAR(ExpectedImprovement(1.0, 2.0, 1.0), 2.0 / std::sqrt(2 * M_PI), 1e-15);
  // z = 1: EI = sd (phi(1) + Phi(1)) = 0.5 * (0.2419707245 + 0.8413447461).
  EXPECT_NEAR(ExpectedImprovement(1.5, 0.5, 1.0), 0.5 * (0.24197072451914337 + 0.8413447460685429),
              1e-12);
  // xi shifts the incumbent.
  EXPECT_DOUBLE_EQ(ExpectedImprovement(1.0, 1.0, 0.5, 0.5), ExpectedImprovement(1.0, 1.0, 1.0));
}

TEST(ExpectedImprovementTest, LogEiIsTheLogOfEiWhereEiIsRepresentable) {
  for (double mean : {-3.0, -1.0, 0.0, 0.7, 4.0}) {
    const double ei = ExpectedImprovement(mean, 0.4, 0.5);
    EXPECT_NEAR(LogExpectedImprovement(mean, 0.4, 0.5).value, std::log(ei), 1e-9) << mean;
  }
}

TEST(ExpectedImprovementTest, LogHIsContinuousAcrossTheTailSwitchAndFiniteFarOut) {
  EXPECT_NEAR(LogH(-5.0 + 1e-9), LogH(-5.0 - 1e-9), 1e-7);
  EXPECT_NEAR(DLogH(-5.0 + 1e-9), DLogH(-5.0 - 1e-9), 1e-6);
  // Across the switch to the asymptotic series at z = -1e3: the jump equals the slope times the gap.
  EXPECT_NEAR(LogH(-1e3 + 1e-6) - LogH(-1e3 - 1e-6), 2e-6 * DLogH(-1e3), 1e-8);
  // Asymptotically h(z) ~ phi(z) / z^2, so log h(z) ~ -z^2/2 - log(sqrt(2 pi)) - 2 log|z|.
  for (double z : {-40.0, -300.0, -1e4}) {
    const double asym = -0.5 * z * z - 0.5 * std::log(2 * M_PI) - 2 * std::log(-z);
    EXPECT_TRUE(std::isfinite(LogH(z)));
    EXPECT_NEAR(LogH(z), asym, 5.0 / (z * z)) << z;
    EXPECT_NEAR(DLogH(z), -z, 3.0 / -z) << z;  // Phi/h ~ |z|
  }
  EXPECT_EQ(ExpectedImprovement(-40.0, 1.0, 0.0), 0.0);  // why log EI exists
}

TEST(ExpectedImprovementTest, LogEiDerivativesMatchFiniteDifferences) {
  const double h = 1e-6;
  for (double mean : {-8.0, -2.0, 0.3, 2.0}) {
    for (double sd : {0.2, 1.0}) {
      const LogEiValue v = LogExpectedImprovement(mean, sd, 0.5, 0.01);
      const double dm = (LogExpectedImprovement(mean + h, sd, 0.5, 0.01).value -
                         LogExpectedImprovement(mean - h, sd, 0.5, 0.01).value) / (2 * h);
      const double ds = (LogExpectedImprovement(mean, sd + h, 0.5, 0.01).value -
                         LogExpectedImprovement(mean, sd - h, 0.5, 0.01).value) / (2 * h);
      EXPECT_NEAR(v.d_mean, dm, 1e-5 * std::max(1.0, std::abs(dm))) << mean << " " << sd;
      EXPECT_NEAR(v.d_sd, ds, 1e-5 * std::max(1.0, std::abs(ds))) << mean << " " << sd;
    }
  }
}

}  // namespace
}  // namespace btrl::bo
