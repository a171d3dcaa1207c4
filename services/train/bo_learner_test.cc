#include "services/train/bo_learner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "services/train/testing/tiny_options.h"
#include "services/train/trainer.h"
#include "services/train/trainer_checkpoint.h"

namespace btrl::train {
namespace {

using testing::TinyBoOptions;

const BoLearner& Bo(const Trainer& t) {
  const auto* bo = dynamic_cast<const BoLearner*>(&t.learner());
  BTRL_CHECK(bo != nullptr) << "not a bt-bo trainer";
  return *bo;
}

std::unique_ptr<Trainer> Trained(const TrainOptions& o) {
  auto t = Trainer::Create(o);
  EXPECT_TRUE(t.ok()) << t.status();
  if (!t.ok()) return nullptr;
  Status s = (*t)->TrainAll(nullptr);
  EXPECT_TRUE(s.ok()) << s;
  return std::move(*t);
}

TEST(BoLearnerTest, IsTheLearnerOfBtBoAndEvaluatesEachContextInTurn) {
  const TrainOptions o = TinyBoOptions();
  auto t = Trained(o);
  ASSERT_NE(t, nullptr);
  const BoLearner& bo = Bo(*t);
  ASSERT_EQ(bo.num_contexts(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(bo.optimiser(i).num_observations(), 8) << i;
  EXPECT_EQ(t->env_steps(), 24);  // one transition per episode
  EXPECT_EQ(t->learner().gradient_steps(), 0);
  EXPECT_EQ(t->obs_dim(), 3);     // the context, as bt-sac-episode observes it
  EXPECT_EQ(t->action_dim(), 6);  // all of theta at once
}

TEST(BoLearnerTest, SameSeedsGiveIdenticalThetasAndOtherSeedsDiffer) {
  TrainOptions o = TinyBoOptions();
  auto a = Trained(o), b = Trained(o);
  o.seed = 1;
  auto c = Trained(o);
  ASSERT_TRUE(a && b && c);
  for (int i = 0; i < 3; ++i) {
    const bo::BoCheckpoint ka = Bo(*a).optimiser(i).Checkpoint(), kb = Bo(*b).optimiser(i).Checkpoint();
    EXPECT_EQ(ka.xs, kb.xs) << "context " << i;  // bit-identical thetas
    EXPECT_EQ(ka.ys, kb.ys) << "context " << i;
    EXPECT_NE(ka.xs, Bo(*c).optimiser(i).Checkpoint().xs) << "context " << i;
  }
  ASSERT_EQ(a->curve().size(), b->curve().size());
  for (size_t i = 0; i < a->curve().size(); ++i) EXPECT_EQ(a->curve()[i].mean_return, b->curve()[i].mean_return);
}

TEST(BoLearnerTest, ResumesExactlyFromACheckpointTakenMidRun) {
  const TrainOptions o = TinyBoOptions(/*evaluations_per_context=*/9, /*eval_every=*/6);
  auto straight = Trained(o);
  ASSERT_NE(straight, nullptr);
  auto straight_eval = straight->Evaluate(straight->validation_contexts());
  ASSERT_TRUE(straight_eval.ok());

  // Stop inside a cycle, after the GP phase began for some contexts and not for others.
  auto first = Trainer::Create(o);
  ASSERT_TRUE(first.ok());
  while ((*first)->episodes_done() < 14) ASSERT_TRUE((*first)->TrainEpisode(nullptr).ok());
  checkpoint::TrainerCheckpoint parsed;
  ASSERT_TRUE(parsed.ParseFromString(CaptureCheckpoint(**first).SerializeAsString()));
  EXPECT_TRUE(parsed.learner().has_bo());
  EXPECT_FALSE(parsed.learner().has_sac());
  const int64_t total = (*first)->learner().table().buffer().total_added();
  EXPECT_EQ(total, 14);  // the replay log holds the evaluations
  const std::string rows = ReplayRowBytes(**first, 0, total);
  first->reset();

  auto resumed = Trainer::Create(o);
  ASSERT_TRUE(resumed.ok());
  ASSERT_TRUE(RestoreCheckpoint(parsed, rows, resumed->get()).ok());
  ASSERT_TRUE((*resumed)->TrainAll(nullptr).ok());
  for (int i = 0; i < 3; ++i) {
    const bo::BoCheckpoint a = Bo(*straight).optimiser(i).Checkpoint(), b = Bo(**resumed).optimiser(i).Checkpoint();
    EXPECT_EQ(a.xs, b.xs) << "context " << i;
    EXPECT_EQ(a.ys, b.ys) << "context " << i;
  }
  ASSERT_EQ((*resumed)->curve().size(), straight->curve().size());
  for (size_t i = 0; i < straight->curve().size(); ++i) {
    EXPECT_EQ((*resumed)->curve()[i].mean_return, straight->curve()[i].mean_return) << i;
  }
  auto resumed_eval = (*resumed)->Evaluate((*resumed)->validation_contexts());
  ASSERT_TRUE(resumed_eval.ok());
  for (size_t i = 0; i < straight_eval->contexts.size(); ++i) {
    EXPECT_EQ(resumed_eval->contexts[i].episode_return, straight_eval->contexts[i].episode_return) << i;
  }
}

TEST(BoLearnerTest, ACheckpointOfTheOtherLearnerKindIsRefused) {
  auto bo = Trainer::Create(TinyBoOptions());
  auto sac = Trainer::Create(testing::TinyOptions("bt-sac-episode"));
  ASSERT_TRUE(bo.ok() && sac.ok());
  Status s = (*bo)->learner().Restore((*sac)->learner().Capture(), "");
  EXPECT_EQ(s.code(), StatusCode::kDataLoss);
  EXPECT_NE(s.message().find("SAC learner's"), std::string::npos) << s;
  s = (*sac)->learner().Restore((*bo)->learner().Capture(), "");
  EXPECT_EQ(s.code(), StatusCode::kDataLoss);
  EXPECT_NE(s.message().find("BT-BO learner's"), std::string::npos) << s;
}

TEST(BoLearnerTest, ImprovesOverItsInitialLatinHypercubeOnObstacle2d) {
  // 2 contexts x 30 evaluations, the default 10 initial points: the GP-guided 20 must beat the
  // best of the design in every context (the design alone rarely finds a collision-free path).
  TrainOptions o = TinyBoOptions(/*evaluations_per_context=*/30, /*eval_every=*/20);
  o.num_contexts = 2;
  o.episodes = 60;
  o.bo_initial_points = 10;
  auto t = Trained(o);
  ASSERT_NE(t, nullptr);
  const BoLearner& bo = Bo(*t);
  double best_sum = 0;
  for (int i = 0; i < 2; ++i) {
    auto best = bo.optimiser(i).Best();
    ASSERT_TRUE(best.ok());
    ASSERT_EQ(best->ys.size(), 30u);
    const double design_best = *std::max_element(best->ys.begin(), best->ys.begin() + 10);
    EXPECT_GT(best->best_y, design_best) << "context " << i;
    EXPECT_GT(best->best_evaluation, 10) << "context " << i;
    best_sum += best->best_y;
  }
  // The learning curve is the greedy (best theta) return on the training contexts: in a
  // deterministic world the best observed return itself.
  ASSERT_FALSE(t->curve().empty());
  EXPECT_EQ(t->curve().back().episode, 60);
  EXPECT_NEAR(t->curve().back().mean_return, best_sum / 2, 1e-9);
}

TEST(BoLearnerTest, GreedyActsWithTheNearestTrainingContextsBestTheta) {
  auto t = Trained(TinyBoOptions());
  ASSERT_NE(t, nullptr);
  const BoLearner& bo = Bo(*t);
  const BoGreedyTable& g = bo.greedy_table();
  for (int i = 0; i < 3; ++i) {
    const std::vector<float> obs(t->training_contexts()[i].begin(), t->training_contexts()[i].end());
    EXPECT_EQ(g.Nearest(obs), i);
    std::vector<float> action(6);
    ASSERT_TRUE(t->learner().Greedy(obs, action).ok());
    auto best = bo.optimiser(i).Best();
    ASSERT_TRUE(best.ok());
    EXPECT_EQ(std::vector<double>(action.begin(), action.end()), best->best_x);
  }
  // A validation context: the training context nearest in the normalised context space.
  const tasks::ContextSpace& space = t->task().observed_context_space();
  for (const tasks::Context& v : t->validation_contexts()) {
    int want = -1;
    double want_d = 1e300;
    for (int i = 0; i < 3; ++i) {
      double d = 0;
      for (int k = 0; k < space.size(); ++k) {
        const double u = (static_cast<float>(v[k]) - static_cast<float>(t->training_contexts()[i][k])) /
                         (space.dims()[k].hi - space.dims()[k].lo);
        d += u * u;
      }
      if (d < want_d) want_d = d, want = i;
    }
    const std::vector<float> obs(v.begin(), v.end());
    EXPECT_EQ(g.Nearest(obs), want);
  }
}

TEST(BoLearnerTest, BeforeAnyEvaluationTheGreedyThetaIsTheMiddleOfTheBounds) {
  auto t = Trainer::Create(TinyBoOptions());
  ASSERT_TRUE(t.ok());
  std::vector<float> action(6, 7.0f);
  const std::vector<float> obs{0.2f, 0.1f, 0.4f};
  ASSERT_TRUE((*t)->learner().Greedy(obs, action).ok());
  EXPECT_EQ(action, std::vector<float>(6, 0.0f));
}

TEST(BoLearnerTest, BadTransitionsAreRefusedAndChangeNothing) {
  auto t = Trainer::Create(TinyBoOptions());
  ASSERT_TRUE(t.ok());
  Learner& l = (*t)->learner();
  Rng unused(1);
  rollout::Transition tr;
  tr.obs = {0.2f, 0.1f, 0.4f};
  tr.next_obs = tr.obs;
  tr.action.assign(6, 0.5f);
  tr.reward = 12.5;
  tr.terminal = true;
  rollout::Transition bad = tr;
  bad.index = 1;
  Status s = l.Insert(0, bad);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("one transition per episode"), std::string::npos) << s;
  bad = tr;
  bad.action[2] = 1.5f;
  s = l.Insert(0, bad);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("outside [-1, 1]"), std::string::npos) << s;
  bad = tr;
  bad.reward = std::nan("");
  EXPECT_EQ(l.Insert(0, bad).code(), StatusCode::kInvalidArgument);
  bad = tr;
  bad.action.resize(4);
  EXPECT_EQ(l.Insert(0, bad).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(l.env_steps(), 0);
  EXPECT_EQ(Bo(**t).optimiser(0).num_observations(), 0);
  ASSERT_TRUE(l.Insert(0, tr).ok());
  EXPECT_EQ(l.Insert(0, tr).code(), StatusCode::kAlreadyExists);  // a retried delivery
  EXPECT_EQ(l.env_steps(), 1);
  EXPECT_EQ(Bo(**t).optimiser(0).num_observations(), 1);
  EXPECT_EQ(l.table().duplicates(), 1);
}

TEST(BoLearnerTest, BadBtBoOptionsNameTheRule) {
  TrainOptions o = TinyBoOptions();
  o.context_order = rollout::ContextOrder::kUniform;
  auto t = Trainer::Create(o);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("context order must be cycle"), std::string::npos) << t.status();
  o = TinyBoOptions();
  o.episodes = 25;
  t = Trainer::Create(o);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("episodes (25) must be a multiple of the number of contexts (3)"),
            std::string::npos)
      << t.status();
  o = TinyBoOptions();
  o.max_policy_lag = 2;
  t = Trainer::Create(o);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("max_policy_lag must be 0"), std::string::npos) << t.status();
  o = TinyBoOptions();
  o.bo_initial_points = 1;
  t = Trainer::Create(o);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("initial points must be in 2..1000"), std::string::npos) << t.status();
  // The rules are bt-bo's: a SAC method takes any order and length.
  o = TinyBoOptions();
  o.method = "bt-sac-episode";
  o.context_order = rollout::ContextOrder::kUniform;
  o.episodes = 25;
  o.max_policy_lag = 2;
  EXPECT_TRUE(o.Validate().ok());
}

TEST(ValidationTrainingSetTest, TrainsOnExactlyTheValidationContexts) {
  for (const char* m : {"bt-sac", "sac", "bt-bo"}) {
    TrainOptions o = std::string(m) == "bt-bo" ? TinyBoOptions() : testing::TinyOptions(m);
    o.task.training_set = kValidationTrainingSet;
    o.num_contexts = o.num_validation = 4;
    if (std::string(m) == "bt-bo") o.episodes = 8;
    auto t = Trainer::Create(o);
    ASSERT_TRUE(t.ok()) << m << ": " << t.status();
    EXPECT_EQ((*t)->training_contexts(), (*t)->validation_contexts()) << m;
    EXPECT_EQ((*t)->training_contexts().size(), 4u) << m;
    // The same validation contexts as a run that samples its training contexts.
    TrainOptions sampled = o;
    sampled.task.training_set.clear();
    auto s = Trainer::Create(sampled);
    ASSERT_TRUE(s.ok());
    EXPECT_EQ((*s)->validation_contexts(), (*t)->validation_contexts()) << m;
    EXPECT_NE((*s)->training_contexts(), (*t)->training_contexts()) << m;
  }
}

TEST(ValidationTrainingSetTest, NeedsAsManyContextsAsValidationContextsAndASamplingTask) {
  TrainOptions o = testing::TinyOptions("bt-sac");
  o.task.training_set = kValidationTrainingSet;
  o.num_contexts = 3;
  o.num_validation = 4;
  auto t = Trainer::Create(o);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("the number of contexts must be 4, got 3"), std::string::npos) << t.status();
  o.task.name = "pivoting-sim";
  o.num_contexts = 4;
  t = Trainer::Create(o);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("trains on named sets of its own"), std::string::npos) << t.status();
}

}  // namespace
}  // namespace btrl::train
