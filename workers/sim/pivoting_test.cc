// pivoting-sim (SPEC.md §2.4) end to end: the Bullet scene, the tree of deploy/trees/pivoting.xml,
// the measured context, rewards, outcomes, the safety limits and the task's fixed box lists.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "core/common/clock.h"
#include "core/tasks/pivoting_rules.h"
#include "workers/rollout/episode_runner.h"
#include "workers/rollout/method.h"
#include "workers/rollout/run_plan.h"
#include "workers/rollout/upper_level.h"
#include "workers/sim/pivoting_world.h"
#include "workers/sim/task.h"

namespace btrl::sim {
namespace {

namespace piv = tasks::pivoting;
using ::testing::HasSubstr;

// The hand-found theta of docs/pivoting.md: up along the box's end face (pressing 2 cm into it),
// then towards the wall and up, then to x_4 at that height.
const std::vector<double> kHandTheta = {0.02, 0.09, 0.10, 0.05, 0.0};
const double kMidBox = piv::kBoxLengths[8];  // 15.5 cm

struct EpisodeRun {
  rollout::EpisodeSummary summary;
  double episode_return = 0;
  double x1 = 0;
  double tilt = 0;
  robot::Vec2 finger, goal;
};

EpisodeRun RunTheta(double box, std::vector<double> theta, PivotingOptions options = {},
             const std::string& tree_text = "") {
  auto task = MakeTask({.name = "pivoting-sim", .tree_text = tree_text});
  EXPECT_TRUE(task.ok()) << task.status();
  PivotingWorld world(options);
  EXPECT_TRUE(world.Reset({box}).ok());
  rollout::FixedThetaSource source((*task)->tree().parameter_space(), std::move(theta));
  auto inst = (*task)->tree().Instantiate({.host = &world, .params = &source, .clock = &world.clock()});
  EXPECT_TRUE(inst.ok()) << inst.status();
  auto summary = rollout::RunEpisode(**inst, world);
  EXPECT_TRUE(summary.ok()) << summary.status();
  return {*summary, world.episode_return(), world.context()[0], world.box_tilt(),
          world.finger(), world.scene().goal()};
}

TEST(PivotingTest, TheHandFoundThetaPivotsTheMidSizeBox) {
  const EpisodeRun r = RunTheta(kMidBox, kHandTheta);
  EXPECT_EQ(r.summary.outcome, tasks::Outcome::kSuccess) << r.summary.reason;
  EXPECT_GE(r.tilt, piv::kSuccessTilt);
  EXPECT_NEAR(r.finger.x, piv::kGoalX, piv::kGoalTolerance);
  EXPECT_GT(r.episode_return, piv::kCompletionReward);
}

TEST(PivotingTest, AClearlyWrongThetaFails) {
  // Backs away and up, then passes over the box to x_4: the box is never touched again.
  const EpisodeRun r = RunTheta(kMidBox, {-0.10, 0.20, 0.0, 0.0, 0.0});
  EXPECT_EQ(r.summary.outcome, tasks::Outcome::kFailure);
  EXPECT_THAT(r.summary.reason, HasSubstr("needs 80.0 deg"));
  EXPECT_LT(r.tilt, piv::kLiftedTilt);
  EXPECT_LT(r.episode_return, piv::kCompletionReward);
}

TEST(PivotingTest, TheSameEpisodeGivesTheSameReturnBitForBit) {
  const EpisodeRun a = RunTheta(kMidBox, kHandTheta);
  const EpisodeRun other = RunTheta(piv::kBoxLengths[15], {0.01, 0.15, 0.08, 0.05, 0.0});
  const EpisodeRun b = RunTheta(kMidBox, kHandTheta);
  EXPECT_EQ(a.episode_return, b.episode_return);
  EXPECT_EQ(a.x1, b.x1);
  EXPECT_EQ(a.summary.steps, b.summary.steps);
  EXPECT_NE(a.episode_return, other.episode_return);
}

TEST(PivotingTest, TheContextIsTheFingersXAtContactMeasuredDuringTheEpisode) {
  PivotingWorld world;
  ASSERT_TRUE(world.Reset({kMidBox}).ok());
  EXPECT_FALSE(world.context_known());
  EXPECT_TRUE(std::isnan(world.context()[0]));
  // x_1 is the box's free end minus the finger radius, less a few mm the finger presses in before
  // the force reaches 3 N; a longer box is met earlier.
  for (double box : {piv::kBoxLengths[0], kMidBox, piv::kBoxLengths[15]}) {
    const EpisodeRun r = RunTheta(box, kHandTheta);
    const double free_end = piv::kWallX - box - piv::kFingerRadius;
    EXPECT_NEAR(r.x1, free_end, 0.005) << "box " << box;
  }
  EXPECT_LT(RunTheta(piv::kBoxLengths[15], kHandTheta).x1, RunTheta(piv::kBoxLengths[0], kHandTheta).x1);
}

TEST(PivotingTest, ABoxThatIsNotInTheDatasetIsRefused) {
  PivotingWorld world;
  Status s = world.Reset({0.150});
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("not in the dataset"));
  EXPECT_EQ(world.Reset({0.30}).code(), StatusCode::kOutOfRange);
}

// The k-th call gets the k-th action; records the observations.
class ScriptedPolicy final : public rollout::Policy {
 public:
  explicit ScriptedPolicy(std::vector<std::vector<float>> a) : a_(std::move(a)) {}
  Status Act(std::span<const float> obs, std::span<float> action) override {
    const std::vector<float>& a = a_[observations.size()];
    observations.emplace_back(obs.begin(), obs.end());
    for (size_t i = 0; i < action.size(); ++i) action[i] = a[i];
    return Status::Ok();
  }
  std::vector<std::vector<float>> observations;

 private:
  std::vector<std::vector<float>> a_;
};

// kHandTheta as policy actions in [-1, 1], AN by AN, on the tree's bounds.
std::vector<std::vector<float>> HandActions(const bt::ParameterSpace& space) {
  std::vector<std::vector<float>> out;
  int k = 0;
  for (const bt::ParameterizedAction& an : space.actions()) {
    std::vector<float> a(2, 0.0f);
    for (size_t j = 0; j < an.components.size(); ++j, ++k) {
      a[j] = static_cast<float>(rollout::Scale(kHandTheta[k], an.components[j].lo, an.components[j].hi));
    }
    out.push_back(a);
  }
  return out;
}

TEST(PivotingTest, BtSacObservesTheMeasuredContextAndItsRewardsAddUpToTheReturn) {
  auto task = MakeTask({.name = "pivoting-sim"});
  ASSERT_TRUE(task.ok()) << task.status();
  auto method = rollout::FindMethod("bt-sac");
  ASSERT_TRUE(method.ok());
  auto actor = (*method)->NewActor(**task, {});
  ASSERT_TRUE(actor.ok()) << actor.status();
  EXPECT_EQ((*actor)->obs_dim(), 4);  // [x_1, i, x, z]
  EXPECT_EQ((*actor)->action_dim(), 2);

  struct Sink final : rollout::TransitionSink {
    Status Accept(const rollout::Transition& t) override {
      got.push_back(t);
      return Status::Ok();
    }
    std::vector<rollout::Transition> got;
  } sink;
  ScriptedPolicy policy(HandActions((*task)->tree().parameter_space()));
  auto r = (*actor)->Run({kMidBox}, policy, &sink);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->outcome, tasks::Outcome::kSuccess) << r->reason;
  ASSERT_EQ(sink.got.size(), 3u);
  double sum = 0;
  for (const auto& t : sink.got) sum += t.reward;
  // AN1's motion reward (the approach) is in the first transition: nothing is dropped.
  EXPECT_NEAR(sum, r->episode_return, 1e-12);
  const double x1 = policy.observations[0][0];
  EXPECT_NEAR(x1, piv::kWallX - kMidBox - piv::kFingerRadius, 0.005);
  EXPECT_EQ(policy.observations[1][0], x1);  // the same context at every AN
  EXPECT_EQ(policy.observations[0][1], 1.0f);
  EXPECT_GE(sink.got[0].reward, piv::GoalReward(x1 + 0.003) - 1e-9);
}

TEST(PivotingTest, RunsTrainOnTheNamedBoxSetInTurnAndEvaluateOnAllSixteen) {
  auto task = MakeTask({.name = "pivoting-sim", .training_set = "pi_es"});
  ASSERT_TRUE(task.ok()) << task.status();
  auto plan = rollout::MakeRunPlan(**task, 7, 4, 20, rollout::kValidationSeed,
                                   rollout::ContextOrder::kCycle);
  ASSERT_TRUE(plan.ok()) << plan.status();
  ASSERT_EQ(plan->training.size(), 4u);
  EXPECT_EQ(plan->training[0][0], 0.122);
  EXPECT_EQ(plan->training[3][0], 0.130);
  EXPECT_EQ(plan->validation.size(), 16u);
  EXPECT_EQ(plan->ContextIndexForEpisode(5), 1);
  auto wrong = rollout::MakeRunPlan(**task, 7, 20, 20, rollout::kValidationSeed,
                                    rollout::ContextOrder::kCycle);
  EXPECT_THAT(wrong.status().message(), HasSubstr("set pi_es of 4 contexts"));
  EXPECT_THAT(MakeTask({.name = "pivoting-sim", .training_set = "pi_x"}).status().message(),
              HasSubstr("known: pi_i, pi_es, pi_el"));
  EXPECT_FALSE(MakeTask({.name = "obstacle2d", .training_set = "pi_i"}).ok());
}

// A tree whose third motion targets z = 0.525, above the workspace (z <= 0.40).
const char* kOutOfWorkspaceTree = R"xml(<root BTCPP_format="4"><BehaviorTree ID="MainTree">
  <Sequence>
    <ReactiveFallback><ContactForceAbove threshold="3.0"/><MoveAlongX dx="0.30"/></ReactiveFallback>
    <MoveRelative dx="-0.05" dz="0.10"/>
    <MoveRelative dx="0.0" dz="0.40"/>
  </Sequence></BehaviorTree></root>)xml";

TEST(PivotingSafetyTest, AGoalOutsideTheWorkspaceStopsTheMotionAndFailsWithTheReason) {
  const EpisodeRun r = RunTheta(kMidBox, {}, {}, kOutOfWorkspaceTree);
  EXPECT_EQ(r.summary.outcome, tasks::Outcome::kSafetyStop);
  EXPECT_THAT(r.summary.reason, HasSubstr("safety: goal"));
  EXPECT_THAT(r.summary.reason, HasSubstr("outside the workspace"));
  // Stopped: the controller holds where the finger was, not the refused goal.
  EXPECT_LT(robot::Norm(r.goal - r.finger), 0.002);
  EXPECT_NEAR(r.goal.z, piv::kStartZ + 0.10, 0.002);  // the refused motion never started
}

TEST(PivotingSafetyTest, AForceSpikeStopsTheMotionAndFailsWithTheReason) {
  PivotingOptions o;
  o.limits.max_force = 8.0;  // pressing the box while lifting it exceeds this
  const EpisodeRun r = RunTheta(kMidBox, {0.10, 0.0, 0.0, 0.0, 0.0}, o);
  EXPECT_EQ(r.summary.outcome, tasks::Outcome::kSafetyStop);
  EXPECT_THAT(r.summary.reason, HasSubstr("exceeds the limit 8.00 N"));
  EXPECT_LT(robot::Norm(r.goal - r.finger), 0.002);
}

TEST(PivotingSafetyTest, AStaleStateStopsTheMotionAndFailsWithTheReason) {
  PivotingOptions o;
  o.limits.max_state_age_micros = -1;  // every state is too old
  const EpisodeRun r = RunTheta(kMidBox, kHandTheta, o);
  EXPECT_EQ(r.summary.outcome, tasks::Outcome::kSafetyStop);
  EXPECT_THAT(r.summary.reason, HasSubstr("stale"));
  EXPECT_LT(r.summary.steps, 100);  // stopped within the first ticks
}

// A robot that cannot see the box: the Bullet scene behind the hardware interface, its tilt
// withheld, the operator's judgements scripted.
struct BlindRobot {
  PivotingScene scene;
  ManualClock clock;
  int drop_after_polls = -1;  // the operator says "dropped" on this poll (-1: never)
  int polls = 0;
  std::optional<bool> judgement;
  int judged = 0;
  bool with_operator = true;

  PivotingHardware Hardware() {
    PivotingHardware hw;
    hw.robot = &scene;
    hw.clock = &clock;
    hw.prepare = [this](double length) {
      scene.Reset(length, piv::BoxMass(length), {piv::kStartX, piv::kStartZ});
      clock.SetMicros(scene.micros());
      return Status::Ok();
    };
    hw.box_tilt = [] { return std::optional<double>(); };
    hw.sleep_until = [this](int64_t deadline) {
      while (scene.micros() < deadline) scene.Step();
      clock.SetMicros(scene.micros());
    };
    if (with_operator) {
      hw.operator_drop = [this] { return ++polls == drop_after_polls; };
      hw.operator_judge = [this] {
        ++judged;
        return judgement;
      };
    }
    return hw;
  }
  rollout::EpisodeSummary Run(const std::vector<double>& theta, double* episode_return = nullptr) {
    auto task = MakeTask({.name = "pivoting-hw"});
    EXPECT_TRUE(task.ok()) << task.status();
    PivotingWorld world(PivotingOptions{}, Hardware());
    EXPECT_TRUE(world.Reset({kMidBox}).ok());
    rollout::FixedThetaSource source((*task)->tree().parameter_space(), theta);
    auto inst = (*task)->tree().Instantiate({.host = &world, .params = &source, .clock = &world.clock()});
    EXPECT_TRUE(inst.ok()) << inst.status();
    auto summary = rollout::RunEpisode(**inst, world);
    EXPECT_TRUE(summary.ok()) << summary.status();
    if (episode_return != nullptr) *episode_return = world.episode_return();
    return *summary;
  }
};

TEST(PivotingOperatorTest, WithoutATiltTheOperatorsYesIsASuccessWithTheCompletionReward) {
  BlindRobot r;
  r.judgement = true;
  double ret = 0;
  const rollout::EpisodeSummary s = r.Run(kHandTheta, &ret);
  EXPECT_EQ(s.outcome, tasks::Outcome::kSuccess) << s.reason;
  EXPECT_EQ(r.judged, 1);
  EXPECT_GT(ret, piv::kCompletionReward);
}

TEST(PivotingOperatorTest, TheOperatorsNoOrNoAnswerIsAFailureNamingIt) {
  BlindRobot no;
  no.judgement = false;
  const rollout::EpisodeSummary s = no.Run(kHandTheta);
  EXPECT_EQ(s.outcome, tasks::Outcome::kFailure);
  EXPECT_THAT(s.reason, HasSubstr("the operator judged the box not standing"));
  BlindRobot none;  // the worker stops while it waits
  EXPECT_THAT(none.Run(kHandTheta).reason, HasSubstr("the operator did not judge the box"));
  BlindRobot blind;  // no operator hooks: as before
  blind.with_operator = false;
  EXPECT_THAT(blind.Run(kHandTheta).reason, HasSubstr("success cannot be judged"));
}

TEST(PivotingOperatorTest, TheOperatorSayingDroppedFailsTheTreeAsADropAndIsNotAskedToJudge) {
  BlindRobot r;
  r.drop_after_polls = 100;  // one second into the episode
  r.judgement = true;
  const rollout::EpisodeSummary s = r.Run(kHandTheta);
  EXPECT_EQ(s.outcome, tasks::Outcome::kFailure);
  EXPECT_THAT(s.reason, HasSubstr("the box dropped (the operator said so)"));
  EXPECT_EQ(r.judged, 0);
  EXPECT_LT(s.steps, 2000);
}

}  // namespace
}  // namespace btrl::sim
