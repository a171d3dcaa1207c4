#include "services/train/trainer.h"

#include <gtest/gtest.h>

#include "core/rl/sac_learner.h"
#include "services/train/testing/tiny_options.h"

namespace btrl::train {
namespace {

TrainOptions Tiny(Method m) { return testing::TinyOptions(m); }

struct Result {
  std::vector<CurvePoint> curve;
  Evaluation eval;
};

Result RunTiny(const TrainOptions& o) {
  auto t = Trainer::Create(o);
  EXPECT_TRUE(t.ok()) << t.status();
  EXPECT_TRUE((*t)->TrainAll(nullptr).ok());
  auto e = (*t)->Evaluate((*t)->validation_contexts());
  EXPECT_TRUE(e.ok()) << e.status();
  return {(*t)->curve(), *e};
}

TEST(TrainerTest, SameSeedGivesIdenticalCurvesAndEvaluations) {
  for (Method m : {Method::kBtSac, Method::kSac, Method::kBtSacEpisode}) {
    const Result a = RunTiny(Tiny(m)), b = RunTiny(Tiny(m));
    ASSERT_EQ(a.curve.size(), 3u) << MethodName(m);  // episodes 0, 20, 40
    for (size_t i = 0; i < a.curve.size(); ++i) {
      EXPECT_EQ(a.curve[i].mean_return, b.curve[i].mean_return) << MethodName(m);
    }
    ASSERT_EQ(a.eval.contexts.size(), 4u);
    for (size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(a.eval.contexts[i].episode_return, b.eval.contexts[i].episode_return);
    }
  }
}

TEST(TrainerTest, DifferentSeedsDiffer) {
  TrainOptions o = Tiny(Method::kBtSac);
  const Result a = RunTiny(o);
  o.seed = 1;
  const Result b = RunTiny(o);
  EXPECT_NE(a.curve.back().mean_return, b.curve.back().mean_return);
}

TEST(TrainerTest, MethodsOfOneSeedShareTheTrainingContexts) {
  auto a = Trainer::Create(Tiny(Method::kBtSac));
  auto b = Trainer::Create(Tiny(Method::kSac));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ((*a)->training_contexts(), (*b)->training_contexts());
  EXPECT_EQ((*a)->validation_contexts().size(), 4u);
}

TEST(TrainerTest, BtSacTakesOneGradientStepPerTransitionAfterWarmUp) {
  TrainOptions o = Tiny(Method::kBtSac);
  o.eval_every = 0;
  auto t = Trainer::Create(o);
  ASSERT_TRUE(t.ok());
  ASSERT_TRUE((*t)->TrainAll(nullptr).ok());
  EXPECT_GT((*t)->env_steps(), 40);  // up to 3 transitions per episode
  EXPECT_EQ((*t)->learner().num_updates(), (*t)->env_steps() - o.learning_starts);
  EXPECT_EQ((*t)->obs_dim(), 6);
  EXPECT_EQ((*t)->action_dim(), 2);
}

TEST(TrainerTest, EpisodeBasedPolicyChoosesAllParametersAtOnce) {
  auto t = Trainer::Create(Tiny(Method::kBtSacEpisode));
  ASSERT_TRUE(t.ok());
  EXPECT_EQ((*t)->obs_dim(), 3);
  EXPECT_EQ((*t)->action_dim(), 6);
}

TEST(TrainerTest, BadOptionsAreRejectedWithTheFieldNamed) {
  TrainOptions o = Tiny(Method::kBtSac);
  o.num_contexts = 0;
  auto t = Trainer::Create(o);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("contexts"), std::string::npos);
  o = Tiny(Method::kBtSac);
  o.task.name = "maze";
  t = Trainer::Create(o);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("unknown task 'maze'"), std::string::npos);
  EXPECT_NE(ParseMethod("ppo").status().message().find("known: bt-sac"), std::string::npos);
}

TEST(TrainerTest, ANonFiniteNetworkStopsTrainingWithTheStepNamed) {
  TrainOptions o = Tiny(Method::kBtSac);
  o.eval_every = 0;
  auto t = Trainer::Create(o);
  ASSERT_TRUE(t.ok());
  for (int i = 0; i < 15; ++i) ASSERT_TRUE((*t)->TrainEpisode(nullptr).ok());
  (*t)->learner().actor().params()[3] = std::nanf("");
  Status s;
  for (int i = 0; i < 5 && s.ok(); ++i) s = (*t)->TrainEpisode(nullptr);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("non-finite"), std::string::npos) << s;
  EXPECT_NE(s.message().find("training episode"), std::string::npos) << s;
}

}  // namespace
}  // namespace btrl::train
