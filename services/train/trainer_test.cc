#include "services/train/trainer.h"

#include <gtest/gtest.h>

#include <cstring>

#include "core/rl/sac_learner.h"
#include "workers/rollout/episode_runner.h"
#include "services/train/testing/tiny_options.h"

namespace btrl::train {
namespace {

TrainOptions Tiny(const std::string& m) { return testing::TinyOptions(m); }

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
  for (const char* m : {"bt-sac", "sac", "bt-sac-episode"}) {
    const Result a = RunTiny(Tiny(m)), b = RunTiny(Tiny(m));
    ASSERT_EQ(a.curve.size(), 3u) << m;  // episodes 0, 20, 40
    for (size_t i = 0; i < a.curve.size(); ++i) {
      EXPECT_EQ(a.curve[i].mean_return, b.curve[i].mean_return) << m;
    }
    ASSERT_EQ(a.eval.contexts.size(), 4u);
    for (size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(a.eval.contexts[i].episode_return, b.eval.contexts[i].episode_return);
    }
  }
}

TEST(TrainerTest, DifferentSeedsDiffer) {
  TrainOptions o = Tiny("bt-sac");
  const Result a = RunTiny(o);
  o.seed = 1;
  const Result b = RunTiny(o);
  EXPECT_NE(a.curve.back().mean_return, b.curve.back().mean_return);
}

TEST(TrainerTest, MethodsOfOneSeedShareTheTrainingContexts) {
  auto a = Trainer::Create(Tiny("bt-sac"));
  auto b = Trainer::Create(Tiny("sac"));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ((*a)->training_contexts(), (*b)->training_contexts());
  EXPECT_EQ((*a)->validation_contexts().size(), 4u);
}

TEST(TrainerTest, BtSacTakesOneGradientStepPerTransitionAfterWarmUp) {
  TrainOptions o = Tiny("bt-sac");
  o.eval_every = 0;
  auto t = Trainer::Create(o);
  ASSERT_TRUE(t.ok());
  ASSERT_TRUE((*t)->TrainAll(nullptr).ok());
  EXPECT_GT((*t)->env_steps(), 40);  // up to 3 transitions per episode
  EXPECT_EQ((*t)->learner().gradient_steps(), (*t)->env_steps() - o.learning_starts);
  EXPECT_EQ((*t)->obs_dim(), 6);
  EXPECT_EQ((*t)->action_dim(), 2);
}

TEST(TrainerTest, FlatSacWithAnObservedBudgetSeesItAndStaysDeterministic) {
  TrainOptions o = Tiny("sac");
  o.task.flat_budget_observed = true;
  auto t = Trainer::Create(o);
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_EQ((*t)->obs_dim(), 6);  // [h_o, w_o, x_o, x, z, budget left]
  const Result a = RunTiny(o), b = RunTiny(o), plain = RunTiny(Tiny("sac"));
  ASSERT_EQ(a.curve.size(), 3u);
  EXPECT_EQ(a.curve.back().mean_return, b.curve.back().mean_return);
  EXPECT_NE(a.curve.back().mean_return, plain.curve.back().mean_return) << "the option changed nothing";
}

TEST(TrainerTest, BtSacWithAnObservedBudgetSeesItAndStaysDeterministic) {
  TrainOptions o = Tiny("bt-sac");
  o.task.bt_budget_observed = true;
  auto t = Trainer::Create(o);
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_EQ((*t)->obs_dim(), 7);  // [h_o, w_o, x_o, i, x, z, budget left]
  const Result a = RunTiny(o), b = RunTiny(o), plain = RunTiny(Tiny("bt-sac"));
  ASSERT_FALSE(a.curve.empty());
  EXPECT_EQ(a.curve.back().mean_return, b.curve.back().mean_return);
  EXPECT_NE(a.curve.back().mean_return, plain.curve.back().mean_return) << "the option changed nothing";
  TrainOptions pivot = Tiny("bt-sac");
  pivot.task.name = "pivoting-sim";
  pivot.task.bt_budget_observed = true;
  auto refused = Trainer::Create(pivot);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("no way-point budget to observe"), std::string::npos)
      << refused.status();
}

// Records every action request and transition of an episode.
class CountingPolicy : public rollout::Policy {
 public:
  explicit CountingPolicy(std::vector<float> action) : action_(std::move(action)) {}
  Status Act(std::span<const float> obs, std::span<float> action) override {
    observations.emplace_back(obs.begin(), obs.end());
    std::copy(action_.begin(), action_.end(), action.begin());
    return Status::Ok();
  }
  std::vector<std::vector<float>> observations;

 private:
  std::vector<float> action_;
};

class RecordingSink : public rollout::TransitionSink {
 public:
  Status Accept(const rollout::Transition& t) override {
    transitions.push_back(t);
    return Status::Ok();
  }
  std::vector<rollout::Transition> transitions;
};

TEST(TrainerTest, EpisodeBasedPolicyChoosesAllParametersAtOnce) {
  auto t = Trainer::Create(Tiny("bt-sac-episode"));
  ASSERT_TRUE(t.ok());
  EXPECT_EQ((*t)->obs_dim(), 3);
  EXPECT_EQ((*t)->action_dim(), 6);
  // theta = [0.3, 0.25, 0.3, 0, 0.2, -0.25] (a path over a low obstacle), as actions in [-1, 1].
  const std::vector<double> theta{0.3, 0.25, 0.3, 0.0, 0.2, -0.25};
  std::vector<float> action;
  for (double v : theta) action.push_back(static_cast<float>(rollout::Scale(v, -0.5, 0.5)));
  const tasks::Context c{0.2, 0.1, 0.4};
  auto method = rollout::FindMethod("bt-sac-episode");
  ASSERT_TRUE(method.ok());
  auto actor = (*method)->NewActor((*t)->task(), {});
  ASSERT_TRUE(actor.ok());
  CountingPolicy policy(action);
  RecordingSink sink;
  auto r = (*actor)->Run(c, policy, &sink);
  ASSERT_TRUE(r.ok()) << r.status();
  // One decision per episode, observing only the context; one terminal transition carrying the
  // whole return.
  ASSERT_EQ(policy.observations.size(), 1u);
  EXPECT_EQ(policy.observations[0], (std::vector<float>{0.2f, 0.1f, 0.4f}));
  ASSERT_EQ(sink.transitions.size(), 1u);
  EXPECT_TRUE(sink.transitions[0].terminal);
  EXPECT_DOUBLE_EQ(sink.transitions[0].reward, r->episode_return);
  EXPECT_EQ(sink.transitions[0].action, action);
  // Every AN ran with its part of that one action: the episode equals a fixed-theta rollout.
  auto world = (*t)->task().NewWorld();
  ASSERT_TRUE(world->Reset(c).ok());
  std::vector<double> applied;  // what the ANs get: the float actions rescaled to their bounds
  for (float a : action) applied.push_back(rollout::Unscale(a, -0.5, 0.5));
  rollout::FixedThetaSource fixed((*t)->task().tree().parameter_space(), applied);
  auto inst = (*t)->task().tree().Instantiate({.host = world.get(), .params = &fixed, .clock = &world->clock()});
  ASSERT_TRUE(inst.ok());
  auto s = rollout::RunEpisode(**inst, *world);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(world->episode_return(), r->episode_return, 1e-9);
  EXPECT_EQ(s->steps, r->steps);
}

TEST(TrainerTest, CycleOrderTakesTheTrainingContextsInTurn) {
  TrainOptions o = Tiny("bt-sac");
  o.context_order = rollout::ContextOrder::kCycle;
  o.eval_every = 0;
  auto t = Trainer::Create(o);
  ASSERT_TRUE(t.ok());
  struct Contexts : TrainerObserver {
    void OnEpisode(const EpisodeRecord& e) override { seen.push_back(e.context_index); }
    std::vector<int> seen;
  } obs;
  for (int i = 0; i < 7; ++i) ASSERT_TRUE((*t)->TrainEpisode(&obs).ok());
  EXPECT_EQ(obs.seen, (std::vector<int>{0, 1, 2, 0, 1, 2, 0}));
  // Uniform draws depend on (seed, episode) only: the same for every run of the seed.
  rollout::RunPlan a = (*t)->plan(), b = (*t)->plan();
  a.order = b.order = rollout::ContextOrder::kUniform;
  for (int e = 0; e < 50; ++e) EXPECT_EQ(a.ContextIndexForEpisode(e), b.ContextIndexForEpisode(e));
}

TEST(TrainerTest, BadOptionsAreRejectedWithTheFieldNamed) {
  TrainOptions o = Tiny("bt-sac");
  o.num_contexts = 0;
  auto t = Trainer::Create(o);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("contexts"), std::string::npos);
  o = Tiny("bt-sac");
  o.task.name = "maze";
  t = Trainer::Create(o);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("unknown task 'maze'"), std::string::npos);
  o = Tiny("ppo");
  t = Trainer::Create(o);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("known: bt-sac"), std::string::npos) << t.status();
}

TEST(TrainerTest, ANonFiniteNetworkStopsTrainingWithTheStepNamed) {
  TrainOptions o = Tiny("bt-sac");
  o.eval_every = 0;
  auto t = Trainer::Create(o);
  ASSERT_TRUE(t.ok());
  for (int i = 0; i < 15; ++i) ASSERT_TRUE((*t)->TrainEpisode(nullptr).ok());
  // Poison the critics: the next gradient step's loss is not finite.
  auto state = (*t)->learner().Capture();
  std::string critics = state.sac().critics();
  const float nan = std::nanf("");
  std::memcpy(critics.data() + 12, &nan, sizeof(nan));
  state.mutable_sac()->set_critics(critics);
  const int64_t total = (*t)->learner().table().buffer().total_added();
  ASSERT_TRUE((*t)->learner().Restore(state, (*t)->learner().ReplayRows(0, total)).ok());
  Status s;
  for (int i = 0; i < 5 && s.ok(); ++i) s = (*t)->TrainEpisode(nullptr);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("non-finite"), std::string::npos) << s;
  EXPECT_NE(s.message().find("training episode"), std::string::npos) << s;
}

}  // namespace
}  // namespace btrl::train
