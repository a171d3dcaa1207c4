#include "core/rl/sac_learner.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <vector>

#include "core/rl/sac_autograd.h"

namespace btrl::rl {
namespace {

SacOptions SmallOptions(int obs = 4, int act = 2) {
  SacOptions o;
  o.obs_dim = obs;
  o.action_dim = act;
  o.hidden = {32, 32};
  return o;
}

ReplayBuffer RandomBuffer(int obs, int act, int n, uint64_t seed) {
  ReplayBuffer rb(obs, act, 1000);
  Rng rng(seed);
  std::vector<float> o(obs), no(obs), a(act);
  for (int i = 0; i < n; ++i) {
    for (auto& v : o) v = static_cast<float>(rng.Uniform(-1, 1));
    for (auto& v : no) v = static_cast<float>(rng.Uniform(-1, 1));
    for (auto& v : a) v = static_cast<float>(rng.Uniform(-1, 1));
    EXPECT_TRUE(rb.Add(o, a, static_cast<float>(rng.Uniform(-5, 5)), no, i % 4 == 0).ok());
  }
  return rb;
}

TEST(SoftBellmanTargetTest, TerminalTransitionsDoNotBootstrap) {
  // r = 2, scale 0.5, gamma 0.9, q' = (3, 5), alpha 0.2, log pi' = -1.
  EXPECT_FLOAT_EQ(SoftBellmanTarget(2.0f, 1.0f, 3.0f, 5.0f, 0.2f, -1.0f, 0.9f, 0.5f), 1.0f);
}

TEST(SoftBellmanTargetTest, TruncatedTransitionsBootstrapFromTheSmallerCriticPlusEntropy) {
  // 0.5 * 2 + 0.9 * (min(3, 5) - 0.2 * -1) = 1 + 0.9 * 3.2 = 3.88
  EXPECT_FLOAT_EQ(SoftBellmanTarget(2.0f, 0.0f, 3.0f, 5.0f, 0.2f, -1.0f, 0.9f, 0.5f), 3.88f);
  EXPECT_FLOAT_EQ(SoftBellmanTarget(2.0f, 0.0f, 5.0f, 3.0f, 0.2f, -1.0f, 0.9f, 0.5f), 3.88f);
}

TEST(SacOptionsTest, RejectsNonsense) {
  SacOptions o = SmallOptions();
  EXPECT_TRUE(o.Validate().ok());
  o.reward_scale = 0;
  EXPECT_FALSE(o.Validate().ok());
  o = SmallOptions();
  o.obs_dim = 0;
  EXPECT_FALSE(o.Validate().ok());
}

TEST(SacLearnerTest, MatchesTheAutogradReferenceStepForStep) {
  const SacOptions opt = SmallOptions();
  SacLearner learner(opt, 11);
  AutogradSac reference(learner, AutogradSacOptions{});
  ReplayBuffer rb = RandomBuffer(opt.obs_dim, opt.action_dim, 200, 5);
  Rng sample_rng(1), noise_a(2), noise_b(2);
  SacBatch batch;
  for (int step = 0; step < 8; ++step) {
    rb.Sample(64, sample_rng, &batch);
    auto ours = learner.Update(batch, noise_a);
    ASSERT_TRUE(ours.ok()) << ours.status();
    SacUpdateStats ref = reference.Update(batch, noise_b);
    EXPECT_NEAR(ours->critic_loss, ref.critic_loss, 1e-4 * (1 + std::abs(ref.critic_loss)));
    EXPECT_NEAR(ours->actor_loss, ref.actor_loss, 1e-4 * (1 + std::abs(ref.actor_loss)));
    EXPECT_NEAR(ours->ent_coef, ref.ent_coef, 1e-6);
  }
  EXPECT_TRUE(torch::allclose(learner.actor().params(), reference.ActorParams(), 1e-4, 1e-5));
  EXPECT_TRUE(torch::allclose(learner.critic_params(), reference.CriticParams(), 1e-4, 1e-5));
  EXPECT_TRUE(torch::allclose(learner.target_params(), reference.TargetParams(), 1e-4, 1e-5));
  EXPECT_NEAR(learner.log_ent_coef(), reference.log_ent_coef(), 1e-6);
}

TEST(SacLearnerTest, FreezingCriticsForTheActorLossChangesNothing) {
  const SacOptions opt = SmallOptions();
  SacLearner init(opt, 3);
  AutogradSac plain(init, {.freeze_critics_for_actor = false});
  AutogradSac frozen(init, {.freeze_critics_for_actor = true});
  ReplayBuffer rb = RandomBuffer(opt.obs_dim, opt.action_dim, 100, 6);
  Rng s(1), n1(2), n2(2);
  SacBatch batch;
  for (int i = 0; i < 3; ++i) {
    rb.Sample(32, s, &batch);
    plain.Update(batch, n1);
    frozen.Update(batch, n2);
  }
  EXPECT_TRUE(torch::allclose(plain.CriticParams(), frozen.CriticParams(), 1e-6, 1e-7));
  EXPECT_TRUE(torch::allclose(plain.ActorParams(), frozen.ActorParams(), 1e-6, 1e-7));
}

TEST(SacLearnerTest, PolyakUpdateMovesTargetsByTauTowardsTheCritics) {
  SacOptions opt = SmallOptions();
  opt.tau = 0.1;
  SacLearner learner(opt, 4);
  ReplayBuffer rb = RandomBuffer(opt.obs_dim, opt.action_dim, 50, 7);
  const at::Tensor before = learner.target_params().clone();
  SacBatch batch;
  Rng s(1), n(2);
  rb.Sample(16, s, &batch);
  ASSERT_TRUE(learner.Update(batch, n).ok());
  const at::Tensor expected = before * 0.9 + learner.critic_params() * 0.1;
  EXPECT_TRUE(torch::allclose(learner.target_params(), expected, 1e-6, 1e-7));
  EXPECT_FALSE(torch::allclose(learner.target_params(), before, 1e-7, 1e-8));
}

// Sets the actor's log-std bias so the policy is very narrow or very wide.
void SetLogStdBias(SacLearner& l, float v) {
  const int64_t last = l.actor().num_layers() - 1;
  at::Tensor b = l.actor().bias(last);
  b.narrow(0, l.options().action_dim, l.options().action_dim).fill_(v);
  at::Tensor w = l.actor().weight(last);
  w.narrow(1, l.options().action_dim, l.options().action_dim).zero_();
}

TEST(SacLearnerTest, EntropyCoefficientRisesWhenThePolicyIsTooNarrow) {
  SacOptions opt = SmallOptions();
  SacLearner learner(opt, 5);
  SetLogStdBias(learner, -6.0f);  // entropy far below the target -dim(A)
  ReplayBuffer rb = RandomBuffer(opt.obs_dim, opt.action_dim, 50, 8);
  SacBatch batch;
  Rng s(1), n(2);
  rb.Sample(32, s, &batch);
  auto st = learner.Update(batch, n);
  ASSERT_TRUE(st.ok());
  EXPECT_FLOAT_EQ(st->ent_coef, 1.0f);  // the step used alpha before its own update
  // First Adam step: log alpha moves by exactly lr against the gradient's sign.
  EXPECT_NEAR(learner.log_ent_coef(), 3e-4f, 1e-7);
}

TEST(SacLearnerTest, EntropyCoefficientFallsWhenThePolicyIsTooWide) {
  SacOptions opt = SmallOptions();
  SacLearner learner(opt, 5);
  SetLogStdBias(learner, 0.0f);  // std 1: entropy of tanh(N(mu, 1)) is above -dim(A)
  ReplayBuffer rb = RandomBuffer(opt.obs_dim, opt.action_dim, 50, 8);
  SacBatch batch;
  Rng s(1), n(2);
  rb.Sample(32, s, &batch);
  ASSERT_TRUE(learner.Update(batch, n).ok());
  EXPECT_NEAR(learner.log_ent_coef(), -3e-4f, 1e-7);
}

TEST(SacLearnerTest, SameSeedsGiveIdenticalNetworks) {
  const SacOptions opt = SmallOptions();
  SacLearner a(opt, 9), b(opt, 9), c(opt, 10);
  EXPECT_TRUE(at::equal(a.actor().params(), b.actor().params()));
  EXPECT_FALSE(at::equal(a.actor().params(), c.actor().params()));
  EXPECT_TRUE(at::equal(a.critic_params(), a.target_params()));
}

TEST(SacLearnerTest, NonFiniteLossStopsWithTheStepNamed) {
  const SacOptions opt = SmallOptions();
  SacLearner learner(opt, 1);
  ReplayBuffer rb = RandomBuffer(opt.obs_dim, opt.action_dim, 20, 1);
  SacBatch batch;
  Rng s(1), n(2);
  rb.Sample(8, s, &batch);
  ASSERT_TRUE(learner.Update(batch, n).ok());
  learner.critic_params()[5] = std::nanf("");
  auto st = learner.Update(batch, n);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.status().message().find("gradient step 2"), std::string::npos) << st.status();
}

TEST(SacLearnerTest, ActRejectsANonFiniteNetworkOutput) {
  const SacOptions opt = SmallOptions();
  SacLearner learner(opt, 1);
  learner.actor().params()[0] = std::nanf("");
  std::vector<float> obs(opt.obs_dim, 1.0f), act(opt.action_dim, 7.0f);
  Status s = learner.NewPolicy().Act(obs, true, nullptr, act);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("non-finite"), std::string::npos);
  EXPECT_EQ(act[0], 7.0f) << "a failed Act leaves the action untouched";
}

// The episode-based policy at K = 12 has 24 action components; nothing may cap the dimension.
TEST(SacLearnerTest, ActsAndUpdatesWithWideActionSpaces) {
  SacOptions opt = SmallOptions(3, 24);
  SacLearner learner(opt, 5);
  ReplayBuffer rb(3, 24, 100);
  Rng r(4);
  std::vector<float> obs(3, 0.5f), a(24);
  SacPolicy policy = learner.NewPolicy();
  for (int t = 0; t < 20; ++t) {
    ASSERT_TRUE(policy.Act(obs, false, &r, a).ok());
    for (float v : a) ASSERT_TRUE(v > -1.0f && v < 1.0f);
    ASSERT_TRUE(rb.Add(obs, a, 1.0f, obs, true).ok());
  }
  SacBatch batch;
  rb.Sample(8, r, &batch);
  ASSERT_TRUE(learner.Update(batch, r).ok());
  learner.SyncPolicy(&policy);
  EXPECT_EQ(policy.version(), 1);
}

TEST(SacPolicyTest, SnapshotRoundTripsAndRefusesOtherShapes) {
  const SacOptions opt = SmallOptions();
  SacLearner learner(opt, 3);
  const SacPolicy p = learner.NewPolicy();
  PolicySnapshot s = p.Snapshot();
  SacPolicy q(opt.obs_dim, opt.action_dim, opt.hidden);
  ASSERT_TRUE(q.Load(s).ok());
  std::vector<float> obs(opt.obs_dim, 0.3f), a1(opt.action_dim), a2(opt.action_dim);
  ASSERT_TRUE(p.Act(obs, true, nullptr, a1).ok());
  ASSERT_TRUE(q.Act(obs, true, nullptr, a2).ok());
  EXPECT_EQ(a1, a2);
  s.actor.pop_back();
  EXPECT_FALSE(q.Load(s).ok());
  s = p.Snapshot();
  s.obs_dim += 1;
  EXPECT_FALSE(q.Load(s).ok());
  s = p.Snapshot();
  s.actor[0] = std::nanf("");
  EXPECT_FALSE(q.Load(s).ok());
}

// A one-step bandit: reward -(a - 0.5)^2 summed over both action dims, every transition terminal.
// SAC must find the optimum; the entropy term pulls a little towards 0, so allow a margin.
TEST(SacLearnerTest, LearnsAOneStepBandit) {
  SacOptions opt = SmallOptions(1, 2);
  opt.learning_rate = 3e-3;
  opt.init_ent_coef = 0.01;
  SacLearner learner(opt, 2);
  ReplayBuffer rb(1, 2, 10000);
  Rng act_rng(1), sample_rng(2), noise(3);
  std::vector<float> obs{1.0f}, a(2);
  SacBatch batch;
  SacPolicy policy = learner.NewPolicy();
  for (int t = 0; t < 1500; ++t) {
    if (t < 100) {
      for (auto& v : a) v = static_cast<float>(act_rng.Uniform(-1, 1));
    } else {
      learner.SyncPolicy(&policy);
      ASSERT_TRUE(policy.Act(obs, false, &act_rng, a).ok());
    }
    const float r = -10.0f * ((a[0] - 0.5f) * (a[0] - 0.5f) + (a[1] + 0.3f) * (a[1] + 0.3f));
    ASSERT_TRUE(rb.Add(obs, a, r, obs, true).ok());
    if (t >= 100) {
      rb.Sample(64, sample_rng, &batch);
      ASSERT_TRUE(learner.Update(batch, noise).ok());
    }
  }
  learner.SyncPolicy(&policy);
  ASSERT_TRUE(policy.Act(obs, true, nullptr, a).ok());
  EXPECT_NEAR(a[0], 0.5f, 0.1f);
  EXPECT_NEAR(a[1], -0.3f, 0.1f);
}

}  // namespace
}  // namespace btrl::rl
