#include <algorithm>
#include "core/bo/bayesian_optimiser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/bo/testing/test_functions.h"

namespace btrl::bo {
namespace {

using testing::BraninDims;
using testing::Hartmann6Dims;
using testing::kBraninMinimum;
using testing::kHartmann6Maximum;
using testing::NegBranin;
using testing::NegHartmann6;

BayesianOptimiser MakeBo(std::vector<BoDimension> dims, uint64_t seed, BoOptions o = {}) {
  StatusOr<BayesianOptimiser> bo = BayesianOptimiser::Create(std::move(dims), o, Rng(seed));
  BTRL_CHECK(bo.ok()) << bo.status();
  return std::move(bo).value();
}

TEST(BayesianOptimiserTest, FindsBraninWithinOnePercentInSixtyEvaluations) {
  BayesianOptimiser bo = MakeBo(BraninDims(), 1);
  const StatusOr<BoResult> r = bo.Maximise(NegBranin, 60);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->ys.size(), 60u);
  EXPECT_LE(-r->best_y, kBraninMinimum * 1.01) << "best x " << r->best_x[0] << ", " << r->best_x[1];
}

// Hartmann-6 has a local optimum 3.6% below the global one that single runs of any seed can stop
// at; the claim checked is that BO finds the global one within 5% on most seeds: the median of
// three seeded runs (seeds fixed, not chosen).
TEST(BayesianOptimiserTest, FindsHartmann6WithinFivePercentInTheDefaultBudget) {
  std::vector<double> best;
  for (uint64_t seed : {1, 2, 3}) {
    BayesianOptimiser other = MakeBo(Hartmann6Dims(), seed);
    const StatusOr<BoResult> r = other.Maximise(NegHartmann6);
    ASSERT_TRUE(r.ok()) << r.status();
    best.push_back(r->best_y);
  }
  std::sort(best.begin(), best.end());
  EXPECT_GE(best[1], 0.95 * kHartmann6Maximum) << "seeds 1-3 reached " << best[0] << ", " << best[1] << ", " << best[2];
  BayesianOptimiser bo = MakeBo(Hartmann6Dims(), 1);
  EXPECT_EQ(bo.options().budget, 200);
  const StatusOr<BoResult> r = bo.Maximise(NegHartmann6);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->ys.size(), 200u);
  const BoStats s = bo.stats();
  EXPECT_EQ(s.evaluations, 200);
  EXPECT_GT(s.gp.appends, 0);  // incremental updates between refits
  EXPECT_LT(s.gp.fits, 200 - 10);
}

TEST(BayesianOptimiserTest, StartsWithATenPointLatinHypercube) {
  BayesianOptimiser bo = MakeBo(BraninDims(), 7);
  std::vector<int> c1(10, 0), c2(10, 0);
  for (int i = 0; i < 10; ++i) {
    const StatusOr<BayesianOptimiser::Point> x = bo.Suggest();
    ASSERT_TRUE(x.ok());
    ++c1[static_cast<int>((x->at(0) + 5) / 15 * 10)];
    ++c2[static_cast<int>(x->at(1) / 15 * 10)];
    ASSERT_TRUE(bo.Observe(*x, NegBranin(*x)).ok());
  }
  for (int s = 0; s < 10; ++s) {
    EXPECT_EQ(c1[s], 1);
    EXPECT_EQ(c2[s], 1);
  }
  EXPECT_EQ(bo.model(), nullptr);
  ASSERT_TRUE(bo.Suggest().ok());
  ASSERT_NE(bo.model(), nullptr);
  EXPECT_EQ(bo.model()->size(), 10);
}

TEST(BayesianOptimiserTest, TheSameSeedGivesBitIdenticalRunsAndAnotherSeedDiffers) {
  BayesianOptimiser a = MakeBo(BraninDims(), 42), b = MakeBo(BraninDims(), 42), c = MakeBo(BraninDims(), 43);
  const StatusOr<BoResult> ra = a.Maximise(NegBranin, 30), rb = b.Maximise(NegBranin, 30),
                           rc = c.Maximise(NegBranin, 30);
  ASSERT_TRUE(ra.ok() && rb.ok() && rc.ok());
  EXPECT_EQ(ra->ys, rb->ys);  // exact equality of doubles
  EXPECT_EQ(a.Checkpoint().xs, b.Checkpoint().xs);
  EXPECT_NE(ra->ys, rc->ys);
}

TEST(BayesianOptimiserTest, SuggestIsIdempotentUntilTheNextObservation) {
  BayesianOptimiser bo = MakeBo(BraninDims(), 5);
  ASSERT_TRUE(bo.Maximise(NegBranin, 14).ok());
  const StatusOr<BayesianOptimiser::Point> x1 = bo.Suggest(), x2 = bo.Suggest();
  ASSERT_TRUE(x1.ok() && x2.ok());
  EXPECT_EQ(*x1, *x2);
}

TEST(BayesianOptimiserTest, ResumesBitIdenticallyFromACheckpoint) {
  BoOptions o;
  o.refit_every_until = 15;  // so the resumed part crosses appends and a scheduled refit
  BayesianOptimiser straight = MakeBo(BraninDims(), 3, o);
  ASSERT_TRUE(straight.Maximise(NegBranin, 30).ok());

  BayesianOptimiser first = MakeBo(BraninDims(), 3, o);
  ASSERT_TRUE(first.Maximise(NegBranin, 18).ok());
  const BoCheckpoint cp = first.Checkpoint();
  EXPECT_EQ(cp.version, BoCheckpoint::kVersion);
  EXPECT_EQ(cp.xs.size(), 18u);
  StatusOr<BayesianOptimiser> resumed = BayesianOptimiser::Restore(BraninDims(), o, cp);
  ASSERT_TRUE(resumed.ok()) << resumed.status();
  const StatusOr<BoResult> r = resumed->Maximise(NegBranin, 30);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->ys, straight.Best()->ys);
}

TEST(BayesianOptimiserTest, RejectsABadCheckpoint) {
  BayesianOptimiser bo = MakeBo(BraninDims(), 3);
  ASSERT_TRUE(bo.Maximise(NegBranin, 3).ok());
  BoCheckpoint cp = bo.Checkpoint();
  cp.version = 99;
  EXPECT_EQ(BayesianOptimiser::Restore(BraninDims(), {}, cp).status().code(), StatusCode::kInvalidArgument);
  cp = bo.Checkpoint();
  cp.ys[1] = std::nan("");
  const Status s = BayesianOptimiser::Restore(BraninDims(), {}, cp).status();
  EXPECT_NE(s.message().find("evaluation 2"), std::string::npos) << s;
  cp = bo.Checkpoint();
  cp.ys.pop_back();
  EXPECT_FALSE(BayesianOptimiser::Restore(BraninDims(), {}, cp).ok());
}

TEST(BayesianOptimiserTest, ANonFiniteObjectiveValueIsAnErrorNamingTheEvaluation) {
  BayesianOptimiser bo = MakeBo(BraninDims(), 2);
  int calls = 0;
  const StatusOr<BoResult> r = bo.Maximise(
      [&calls](const std::vector<double>& x) {
        return ++calls == 13 ? std::numeric_limits<double>::quiet_NaN() : NegBranin(x);
      },
      20);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("evaluation 13"), std::string::npos) << r.status();
  EXPECT_NE(r.status().message().find("nan"), std::string::npos) << r.status();
  EXPECT_EQ(bo.num_observations(), 12);  // the bad value was not recorded

  const Status inf = bo.Observe({0.0, 0.0}, std::numeric_limits<double>::infinity());
  EXPECT_EQ(inf.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(bo.num_observations(), 12);
}

TEST(BayesianOptimiserTest, RejectsPointsOfTheWrongSizeOrOutsideTheBox) {
  BayesianOptimiser bo = MakeBo(BraninDims(), 2);
  EXPECT_EQ(bo.Observe({0.0}, 1.0).code(), StatusCode::kInvalidArgument);
  const Status out = bo.Observe({11.0, 3.0}, 1.0);
  EXPECT_EQ(out.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(out.message().find("x1 = 11"), std::string::npos) << out;
  EXPECT_EQ(bo.Observe({0.0, std::nan("")}, 1.0).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(bo.num_observations(), 0);
  EXPECT_EQ(bo.Best().status().code(), StatusCode::kFailedPrecondition);
}

TEST(BayesianOptimiserTest, RejectsBadBoundsAndOptions) {
  EXPECT_FALSE(BayesianOptimiser::Create({}, {}, Rng(1)).ok());
  EXPECT_FALSE(BayesianOptimiser::Create({{"a", 1.0, 1.0}}, {}, Rng(1)).ok());
  EXPECT_FALSE(BayesianOptimiser::Create({{"a", 0.0, INFINITY}}, {}, Rng(1)).ok());
  BoOptions o;
  o.initial_points = 1;
  EXPECT_FALSE(BayesianOptimiser::Create(BraninDims(), o, Rng(1)).ok());
  o = {};
  o.gp.min_noise_variance = 0;
  const Status noise = BayesianOptimiser::Create(BraninDims(), o, Rng(1)).status();
  EXPECT_EQ(noise.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(noise.message().find("noise variance"), std::string::npos) << noise;
  o = {};
  o.gp.length_scale_prior.rate = -1;
  EXPECT_FALSE(BayesianOptimiser::Create(BraninDims(), o, Rng(1)).ok());
}

TEST(BayesianOptimiserTest, RepeatedlyObservedPointsDoNotBreakTheModel) {
  BayesianOptimiser bo = MakeBo(BraninDims(), 6);
  for (int i = 0; i < 12; ++i) {
    const std::vector<double> x = {i % 2 ? 1.0 : -2.0, 4.0};
    ASSERT_TRUE(bo.Observe(x, NegBranin(x)).ok());
  }
  const StatusOr<BoResult> r = bo.Maximise(NegBranin, 20);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(bo.stats().gp.jitter_events, 0);  // the noise floor suffices
}

TEST(BayesianOptimiserTest, JitterIsReportedWhenTheNoiseFloorIsRemoved) {
  BoOptions o;
  o.gp.min_noise_variance = 1e-300;  // effectively noiseless: duplicates are singular
  o.gp.max_noise_variance = 1e-300;
  BayesianOptimiser bo = MakeBo(BraninDims(), 6, o);
  for (int i = 0; i < 12; ++i) {
    const std::vector<double> x = {i % 3 - 1.0, 4.0 + (i % 3)};
    ASSERT_TRUE(bo.Observe(x, NegBranin(x)).ok());
  }
  const StatusOr<BayesianOptimiser::Point> x = bo.Suggest();
  ASSERT_TRUE(x.ok()) << x.status();
  const BoStats s = bo.stats();
  EXPECT_GE(s.gp.jitter_events, 1);
  EXPECT_GT(s.gp.max_jitter, 0.0);
  EXPECT_GT(s.jitter, 0.0);
}

}  // namespace
}  // namespace btrl::bo
